#include "lineloc/app/synth_sequence.h"

#include "lineloc/app/png_output.h"
#include "lineloc/core/io.h"
#include "lineloc/core/simulation/simulation.h"
#include "lineloc/core/tracking/synthetic_scene.h"

#include "synth_imager.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <random>
#include <sstream>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t kFirstStampNs = 1000000000;  // 1 s: EuRoC stamps are never 0

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Smooth exposure changes: two slow sinusoids (an auto-exposure hunting between bright and dark
// views), phases from the seed.
class ExposureCurve {
 public:
  ExposureCurve(double swing, std::mt19937* rng) : swing_(swing) {
    std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
    phase_[0] = angle(*rng);
    phase_[1] = angle(*rng);
  }
  double Gain(double t) const {
    constexpr double kMean = 0.8;  // the scenes' lights at gain 1 are a little bright
    return kMean * (1.0 + swing_ * (0.6 * std::sin(0.45 * t + phase_[0]) +
                                    0.4 * std::sin(1.4 * t + phase_[1])));
  }

 private:
  double swing_;
  double phase_[2];
};

std::string EurocGroundTruthCsv(const core::Trajectory& map_from_body) {
  std::string out =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\n";
  char row[320];
  for (size_t k = 0; k < map_from_body.size(); ++k) {
    const core::StampedPose& p = map_from_body.poses[k];
    const Eigen::Vector3d v =
        k + 1 < map_from_body.size()
            ? Eigen::Vector3d((map_from_body.poses[k + 1].pose.translation - p.pose.translation) /
                              (map_from_body.poses[k + 1].time_s - p.time_s))
            : Eigen::Vector3d::Zero();
    std::snprintf(
        row, sizeof(row), "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,0,0,0,0,0,0\n",
        static_cast<long long>(std::llround(p.time_s * 1e9)), p.pose.translation.x(),
        p.pose.translation.y(), p.pose.translation.z(), p.pose.rotation.w(), p.pose.rotation.x(),
        p.pose.rotation.y(), p.pose.rotation.z(), v.x(), v.y(), v.z());
    out += row;
  }
  return out;
}

// The options as synth.yaml's `key: value` lines, one string per key (SynthFolderMatches compares
// them with a folder's synth.yaml).
std::vector<std::string> OptionLines(const SynthOptions& o) {
  char text[640];
  std::snprintf(text, sizeof(text),
                "scene: %s\nseed: %d\nframes: %d\nrate_hz: %g\nsupersample: %d\nread_noise: %g\n"
                "shot_noise: %g\nexposure_swing: %g\nmotion_blur_s: %g\nscan_step_deg: %g\n"
                "range_sigma_m: %g\nmotion_blur_samples: %d\ntexture_size: %d\n",
                o.scene.c_str(), o.seed, o.frames, o.rate_hz, o.supersample, o.read_noise,
                o.shot_noise, o.exposure_swing, o.motion_blur_s, o.scan_step_deg, o.range_sigma_m,
                o.motion_blur_samples, o.texture_size);
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

std::string DescriptionYaml(const SynthOptions& o, const core::SynthScene& scene,
                            const SynthSummary& s) {
  std::string yaml = "# lineloc synth: a rendered synthetic sequence (docs/synth.md)\n";
  for (const std::string& line : OptionLines(o)) yaml += line + "\n";
  char text[640];
  std::snprintf(text, sizeof(text),
                "quads: %zu\nmaterials: %zu\ntrue_edges: %d\nscan_points: %zu\n"
                "scanner_stations: %zu\npath_length_m: %.3f\nprior_ate_m: %.4f\n"
                "frames_in: groundtruth.tum is the body (IMU) in the map\n",
                scene.quads.size(), scene.materials.size(), s.true_edges, s.scan_points,
                scene.scanner_stations.size(), s.path_length_m, s.prior_ate_m);
  return yaml + text;
}

// The camera poses inside frame k's exposure (one without motion blur).
std::vector<core::Rigid3d> ExposurePoses(const core::SynthFlight& flight, double t,
                                         const SynthOptions& o) {
  if (o.motion_blur_s <= 0.0 || o.motion_blur_samples <= 1) return {flight.MapFromCam(t)};
  std::vector<core::Rigid3d> poses;
  for (int i = 0; i < o.motion_blur_samples; ++i) {
    const double f = (i + 0.5) / o.motion_blur_samples - 0.5;
    poses.push_back(flight.MapFromCam(t + f * o.motion_blur_s));
  }
  return poses;
}

core::Status RenderFrames(const fs::path& cam0, const core::SynthScene& scene,
                          const core::SynthFlight& flight, const core::CameraCalibration& calib,
                          const SynthOptions& o, core::Trajectory* map_from_body,
                          SynthSummary* summary) {
  std::unique_ptr<synth_internal::SynthImager> imager;
  LINELOC_RETURN_IF_ERROR(synth_internal::SynthImager::Create(scene, calib.camera, o, &imager));
  std::mt19937 rng(static_cast<std::uint32_t>(o.seed) * 2654435761u + 5u);
  const ExposureCurve exposure(o.exposure_swing, &rng);
  const core::Rigid3d cam_from_body = calib.body_from_cam.Inverse();
  std::string csv = "#timestamp [ns],filename\n";
  // PNG compression runs on a second thread while the next frame renders; at most one pending.
  std::future<std::string> pending;
  auto finish_pending = [&pending, summary]() -> core::Status {
    if (!pending.valid()) return core::Status::Ok();
    const auto wait_start = Clock::now();
    const std::string error = pending.get();
    summary->write_s += Since(wait_start);
    return error.empty() ? core::Status::Ok() : core::Status::Unavailable(error);
  };
  for (int k = 0; k < o.frames; ++k) {
    const std::int64_t stamp = kFirstStampNs + std::llround(k * 1e9 / o.rate_hz);
    const double t = k / o.rate_hz;
    render::Image image = imager->Render(ExposurePoses(flight, t, o), exposure.Gain(t), &rng);
    LINELOC_RETURN_IF_ERROR(finish_pending());
    const std::string name = std::to_string(stamp) + ".png";
    pending =
        std::async(std::launch::async, [path = cam0 / "data" / name, image = std::move(image)] {
          const core::Status status = WritePngAtomic(path, image);
          return status.ok() ? std::string() : status.message();
        });
    csv += std::to_string(stamp) + "," + name + "\n";
    map_from_body->poses.push_back({stamp * 1e-9, flight.MapFromCam(t) * cam_from_body});
  }
  LINELOC_RETURN_IF_ERROR(finish_pending());
  return core::WriteFileAtomic(cam0 / "data.csv", csv);
}

double PriorAte(const core::Trajectory& prior, const core::Trajectory& truth) {
  double sum = 0.0;
  for (size_t k = 0; k < truth.size(); ++k) {
    sum += (prior.poses[k].pose.translation - truth.poses[k].pose.translation).squaredNorm();
  }
  return truth.empty() ? 0.0 : std::sqrt(sum / truth.size());
}

}  // namespace

void SynthOptions::VisitFields(core::FieldVisitor* v) {
  v->Field("scene", &scene, "office | room | corridor");
  v->Field("frames", &frames, "number of camera frames");
  v->Field("seed", &seed, "random seed: clutter, flight, exposure, noise, scan, prior");
  v->Field("rate_hz", &rate_hz, "camera rate, Hz");
  v->Field("supersample", &supersample, "render at this many times the resolution (anti-alias)");
  v->Field("read_noise", &read_noise, "sensor noise sigma, grey levels");
  v->Field("shot_noise", &shot_noise, "plus this times sqrt(grey level)");
  v->Field("exposure_swing", &exposure_swing, "exposure varies smoothly by +- this fraction");
  v->Field("motion_blur_s", &motion_blur_s, "exposure time for motion blur, s; 0: sharp");
  v->Field("motion_blur_samples", &motion_blur_samples, "sub-frames averaged for motion blur");
  v->Field("scan_step_deg", &scan_step_deg, "LiDAR angular step, degrees; 0: no scan");
  v->Field("range_sigma_m", &range_sigma_m, "LiDAR range noise sigma, metres");
  v->Field("texture_size", &texture_size, "texels per material texture side");
}

bool SynthOptions::IsValid(std::string* error) const {
  core::SynthSceneKind kind;
  const core::Status scene_status = core::ParseSynthScene(scene, &kind);
  const char* bad = nullptr;
  if (!scene_status.ok()) {
    *error = scene_status.message();
    return false;
  }
  if (frames < 1 || frames > 100000) bad = "frames must be in [1, 100000]";
  if (rate_hz <= 0 || rate_hz > 1000) bad = "rate_hz must be in (0, 1000]";
  if (supersample < 1 || supersample > 4) bad = "supersample must be in [1, 4]";
  if (read_noise < 0 || shot_noise < 0) bad = "read_noise and shot_noise must be >= 0";
  if (exposure_swing < 0 || exposure_swing >= 1) bad = "exposure_swing must be in [0, 1)";
  if (motion_blur_s < 0 || motion_blur_s > 0.05) bad = "motion_blur_s must be in [0, 0.05]";
  if (motion_blur_samples < 1 || motion_blur_samples > 16) bad = "motion_blur_samples: [1, 16]";
  if (scan_step_deg != 0 && (scan_step_deg < 0.05 || scan_step_deg > 5)) {
    bad = "scan_step_deg must be 0 (no scan) or in [0.05, 5]";
  }
  if (range_sigma_m < 0 || range_sigma_m > 0.1) bad = "range_sigma_m must be in [0, 0.1]";
  if (texture_size < 16 || texture_size > 1024) bad = "texture_size must be in [16, 1024]";
  if (bad) *error = bad;
  return bad == nullptr;
}

core::CameraCalibration SynthCalibration() {
  core::CameraCalibration calibration;
  calibration.camera = core::MakeSyntheticCamera();
  calibration.camera.distortion = core::DistortionModel::kRadTan;
  calibration.camera.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  calibration.body_from_cam = core::MakeSyntheticBodyFromCam();
  return calibration;
}

core::Status WriteSynthSequence(const fs::path& dir, const SynthOptions& o, SynthSummary* summary) {
  const auto start = Clock::now();
  std::string error;
  if (!o.IsValid(&error)) return core::Status::InvalidArgument("synth options: " + error);
  core::SynthSceneKind kind;
  LINELOC_RETURN_IF_ERROR(core::ParseSynthScene(o.scene, &kind));
  *summary = SynthSummary();
  const core::SynthScene scene = core::MakeSynthScene(kind, static_cast<std::uint32_t>(o.seed));
  const core::SynthFlight flight(scene.flight, static_cast<std::uint32_t>(o.seed));
  const core::CameraCalibration calibration = SynthCalibration();
  const fs::path mav0 = dir / "mav0", cam0 = mav0 / "cam0";
  std::error_code ec;
  fs::create_directories(cam0 / "data", ec);
  fs::create_directories(mav0 / "state_groundtruth_estimate0", ec);
  if (ec) return core::Status::Unavailable(dir.string() + ": cannot create: " + ec.message());
  LINELOC_RETURN_IF_ERROR(core::WriteKalibrCamera(cam0 / "sensor.yaml", calibration));

  const auto render_start = Clock::now();
  core::Trajectory groundtruth;
  groundtruth.target_frame = "map";
  groundtruth.source_frame = "body";
  LINELOC_RETURN_IF_ERROR(RenderFrames(cam0, scene, flight, calibration, o, &groundtruth, summary));
  summary->render_s = Since(render_start) - summary->write_s;
  summary->frames = o.frames;
  summary->path_length_m = groundtruth.PathLength();

  core::SimulationOptions simulation;
  simulation.seed = o.seed;
  const core::Trajectory prior = core::SimulatePrior(groundtruth, simulation);
  summary->prior_ate_m = PriorAte(prior, groundtruth);
  LINELOC_RETURN_IF_ERROR(core::WriteTumTrajectory(dir / "groundtruth.tum", groundtruth));
  LINELOC_RETURN_IF_ERROR(core::WriteTumTrajectory(dir / "prior.tum", prior));
  LINELOC_RETURN_IF_ERROR(core::WriteFileAtomic(mav0 / "state_groundtruth_estimate0" / "data.csv",
                                                EurocGroundTruthCsv(groundtruth)));
  LINELOC_RETURN_IF_ERROR(core::WriteLineMap(dir / "true_lines.txt", scene.true_edges));
  summary->true_edges = static_cast<int>(scene.true_edges.size());
  if (o.scan_step_deg > 0) {
    const auto scan_start = Clock::now();
    core::SynthScanOptions scan;
    scan.step_deg = o.scan_step_deg;
    scan.range_sigma_m = o.range_sigma_m;
    scan.seed = static_cast<std::uint32_t>(o.seed) + 101u;
    const core::PointCloud cloud = core::ScanSynthScene(scene, scan);
    summary->scan_points = cloud.size();
    summary->scan_s = Since(scan_start);
    LINELOC_RETURN_IF_ERROR(core::WritePointCloud(dir / "scan.ply", cloud));
    LINELOC_RETURN_IF_ERROR(core::WriteViewpoints(dir / "scan_viewpoints.txt", cloud.viewpoints));
    LINELOC_RETURN_IF_ERROR(
        core::WriteLineMap(dir / "scanned_lines.txt", core::ScannedEdges(scene, scan)));
  }
  LINELOC_RETURN_IF_ERROR(
      core::WriteFileAtomic(dir / "synth.yaml", DescriptionYaml(o, scene, *summary)));
  summary->total_s = Since(start);
  return core::Status::Ok();
}

bool SynthFolderMatches(const fs::path& dir, const SynthOptions& options) {
  std::string text;
  if (!core::ReadFileToString(dir / "synth.yaml", &text).ok()) return false;
  std::map<std::string, std::string> written;  // key -> its line
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    const size_t colon = line.find(':');
    if (colon != std::string::npos && line[0] != '#') written[line.substr(0, colon)] = line;
  }
  // A key synth.yaml lacks (written before it was recorded) was at its default.
  const std::vector<std::string> wanted = OptionLines(options), defaults = OptionLines({});
  for (size_t i = 0; i < wanted.size(); ++i) {
    const auto it = written.find(wanted[i].substr(0, wanted[i].find(':')));
    if ((it == written.end() ? defaults[i] : it->second) != wanted[i]) return false;
  }
  return true;
}

}  // namespace lineloc::app
