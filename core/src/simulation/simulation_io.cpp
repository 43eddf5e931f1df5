// Writes a simulated sequence in the layout core LoadDataset reads (dataset.h).
#include "lineloc/core/io.h"
#include "lineloc/core/output.h"
#include "lineloc/core/simulation/simulation.h"

#include <cstdio>

namespace lineloc::core {
namespace {

namespace fs = std::filesystem;

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

std::string InputsYaml(const SimulationSources& sources, const Rigid3d& map_from_gt_world) {
  const Eigen::Vector3d& t = map_from_gt_world.translation;
  const Eigen::Quaterniond& q = map_from_gt_world.rotation;
  char pose[256];
  std::snprintf(pose, sizeof(pose), "{t: [%.9g, %.9g, %.9g], q_xyzw: [%.9g, %.9g, %.9g, %.9g]}",
                t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return "inputs:\n  groundtruth: " + Quoted(sources.groundtruth) +
         "\n  map: " + Quoted(sources.map) + "\n  camera: " + Quoted(sources.camera) +
         "\n  bias: " + Quoted(sources.bias.empty() ? "identity" : sources.bias) +
         "\n  map_from_gt_world: " + pose + "  # body in map = map_from_gt_world * ground truth\n";
}

std::string StatisticsYaml(const SimulationStatistics& s) {
  char buffer[1024];
  std::snprintf(
      buffer, sizeof(buffer),
      "statistics:\n  frames: %d\n  mean_visible_lines: %.2f\n  mean_observed_lines: %.2f\n"
      "  mean_segments: %.2f\n  clutter_fraction: %.4f\n  frames_below_8_segments: %d\n"
      "  prior_ate_rmse_m: %.4f  # unaligned\n  prior_final_error_m: %.4f\n"
      "  prior_final_yaw_error_deg: %.3f\n  path_length_m: %.2f\n",
      s.frames, s.mean_visible_lines, s.mean_observed_lines, s.mean_segments, s.clutter_fraction,
      s.frames_below_8_segments, s.prior_ate_rmse_m, s.prior_final_error_m,
      s.prior_final_yaw_error_deg, s.path_length_m);
  return buffer;
}

Status WriteFrames(const fs::path& dir, const std::vector<SimulatedFrame>& frames) {
  std::string list = "# timestamp_ns,lines_file (undistorted pixels, x1 y1 x2 y2 per line)\n";
  for (const SimulatedFrame& frame : frames) {
    const std::string name = std::to_string(frame.timestamp_ns) + ".txt";
    list += std::to_string(frame.timestamp_ns) + "," + name + "\n";
    std::vector<Segment2d> lines;
    std::string truth = "# kind map_line_id, one row per row of ../lines/" + name + "\n";
    for (const SimulatedObservation& o : frame.observations) {
      lines.push_back(o.segment);
      truth += std::string(ObservationKindName(o.kind)) + " " + std::to_string(o.map_id) + "\n";
    }
    LINELOC_RETURN_IF_ERROR(WriteLines2d(dir / "lines" / name, lines));
    LINELOC_RETURN_IF_ERROR(WriteFileAtomic(dir / "lines_truth" / name, truth));
  }
  return WriteFileAtomic(dir / "frames.csv", list);
}

}  // namespace

namespace {

Status WriteSimulationFiles(const fs::path& dir, const Simulation& simulation,
                            const SimulationOptions& options, const SimulationSources& sources,
                            const Rigid3d& map_from_gt_world) {
  std::error_code ec;
  for (const fs::path& sub : {dir, dir / "lines", dir / "lines_truth"}) {
    fs::create_directories(sub, ec);
    if (ec)
      return Status::Unavailable(sub.string() + ": cannot create the folder: " + ec.message());
  }
  LINELOC_RETURN_IF_ERROR(WriteKalibrCamera(dir / "camera.yaml", simulation.calibration));
  LINELOC_RETURN_IF_ERROR(WriteFrames(dir, simulation.frames));
  LINELOC_RETURN_IF_ERROR(WriteTumTrajectory(dir / "groundtruth.tum", simulation.groundtruth));
  LINELOC_RETURN_IF_ERROR(WriteTumTrajectory(dir / "prior.tum", simulation.prior));
  if (!simulation.pnp_pairs.pairs.empty()) {
    LINELOC_RETURN_IF_ERROR(WritePointPairs(dir / "pnp_pairs.json", simulation.pnp_pairs));
  }
  SimulationOptions copy = options;
  std::string yaml =
      "# lineloc simulate (protocol A, bench/README.md): 2D line observations and a VIO prior "
      "simulated on a\n"
      "# real line map and ground truth. Occlusion is NOT modelled (no surfaces): every map line\n"
      "# whose clipped projection is long enough can be observed, even behind a wall.\n"
      "format: lineloc-simulation-1\noccluded_lines_modelled: false\n" +
      InputsYaml(sources, map_from_gt_world);
  std::string options_yaml =
      DumpSections({MakeSection("simulation", "Noise models and seed.", &copy)});
  yaml += options_yaml.substr(options_yaml.find('\n') + 1) + StatisticsYaml(simulation.statistics);
  return WriteFileAtomic(dir / "simulation.yaml", yaml);
}

}  // namespace

// Built in a temporary folder and renamed into place: a killed run never leaves a mix of two
// seeds in `dir` (which track would accept). Only an earlier simulation (simulation.yaml) or an
// empty folder is replaced.
Status WriteSimulation(const fs::path& dir, const Simulation& simulation,
                       const SimulationOptions& options, const SimulationSources& sources,
                       const Rigid3d& map_from_gt_world) {
  return ReplaceFolder(dir, "simulation.yaml", [&](const fs::path& tmp) {
    return WriteSimulationFiles(tmp, simulation, options, sources, map_from_gt_world);
  });
}

}  // namespace lineloc::core
