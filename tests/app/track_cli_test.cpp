// `lineloc track` end to end on a synthetic sequence written in the simulated layout, and its
// bad inputs: missing frames, a prior that does not cover the sequence, an empty map.
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"
#include "lineloc/core/tracking/synthetic_scene.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using lineloc::testing::CommandRun;

CommandRun Track(const std::string& args) { return lineloc::testing::RunLineloc("track " + args); }

int CountLines(const fs::path& path) {
  std::ifstream in(path);
  int count = 0;
  std::string line;
  while (std::getline(in, line)) count += !line.empty() && line[0] != '#';
  return count;
}

// DIR/{camera.yaml, frames.csv, lines/<ts>.txt, groundtruth.tum, prior.tum} and DIR/map.txt.
struct SimulatedFolder {
  fs::path dir;
  fs::path map_path;
  core::Trajectory groundtruth;

  SimulatedFolder(const std::string& name, const core::LineMap& map, int frames) {
    dir = lineloc::testing::TempDir(name);
    map_path = dir / "map.txt";
    EXPECT_TRUE(core::WriteLineMap(map_path, map).ok());
    core::CameraCalibration calibration;
    calibration.camera = core::MakeSyntheticCamera();
    calibration.body_from_cam = core::MakeSyntheticBodyFromCam();
    EXPECT_TRUE(core::WriteKalibrCamera(dir / "camera.yaml", calibration).ok());
    const Eigen::Vector3d center = map.Bounds().center();
    groundtruth = core::MakeSyntheticTrajectory(
        frames, {center.x(), center.y(), map.Bounds().min().z() + 1.4}, 0.5, 1000.0);
    core::SyntheticSequenceOptions options;
    options.drift_m = 0.002;
    options.drift_yaw_rad = 0.0005;
    const std::vector<core::FrameInput> inputs = core::MakeSyntheticFrames(
        map, calibration.camera, calibration.body_from_cam, groundtruth, options);
    fs::create_directories(dir / "lines");
    std::ostringstream csv;
    core::Trajectory prior;
    for (const core::FrameInput& input : inputs) {
      const long long stamp = static_cast<long long>(std::llround(input.time_s * 1e9));
      csv << stamp << "," << stamp << ".txt\n";
      EXPECT_TRUE(
          core::WriteLines2d(dir / "lines" / (std::to_string(stamp) + ".txt"), input.lines).ok());
      prior.poses.push_back({input.time_s, *input.prior_map_from_body});
    }
    lineloc::testing::WriteFile(dir, "frames.csv", csv.str());
    EXPECT_TRUE(core::WriteTumTrajectory(dir / "groundtruth.tum", groundtruth).ok());
    EXPECT_TRUE(core::WriteTumTrajectory(dir / "prior.tum", prior).ok());
  }
  std::string Args() const { return "--dataset " + dir.string() + " --map " + map_path.string(); }
};

TEST(TrackCli, TracksASyntheticSequenceAndWritesTrajectoryAndStats) {
  const SimulatedFolder folder("track_cli_ok", core::MakeSyntheticRoomMap(3, 12), 40);
  const fs::path out = folder.dir / "traj.tum", stats = folder.dir / "stats.csv";
  const CommandRun run =
      Track(folder.Args() + " --init gt --out " + out.string() + " --stats " + stats.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("tracked 40 frames"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fallbacks 0"), std::string::npos) << run.output;
  core::Trajectory tracked;
  ASSERT_TRUE(core::ReadTumTrajectory(out, &tracked).ok());
  EXPECT_EQ(tracked.target_frame, "map");
  EXPECT_EQ(tracked.source_frame, "body");
  ASSERT_EQ(tracked.size(), 40u);
  for (size_t k = 0; k < tracked.size(); ++k) {
    EXPECT_LT(core::TranslationDistance(tracked.poses[k].pose, folder.groundtruth.poses[k].pose),
              0.03);
  }
  EXPECT_EQ(CountLines(stats), 41);
  std::ifstream in(stats);
  std::string header;
  std::getline(in, header);
  for (const char* column : {"pairs_before_refinement", "pairs_after_refinement", "cost_px2",
                             "fallback_detail", "confidence", "recovery", "time_ms"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
}

TEST(TrackCli, InitialPoseFromATumFileAndMaxFrames) {
  const SimulatedFolder folder("track_cli_tum", core::MakeSyntheticRoomMap(4, 12), 20);
  const CommandRun run = Track(
      folder.Args() + " --max-frames 8 --init tum:" + (folder.dir / "groundtruth.tum").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("tracked 8 frames"), std::string::npos) << run.output;
  const CommandRun no_prior = Track(folder.Args() + " --max-frames 8 --prior none");
  EXPECT_EQ(no_prior.exit_code, 0) << no_prior.output;
  EXPECT_NE(no_prior.output.find("prior: none, constant velocity"), std::string::npos)
      << no_prior.output;
}

TEST(TrackCli, MissingFrameIsBadInput) {
  const SimulatedFolder folder("track_cli_missing", core::MakeSyntheticRoomMap(3, 12), 10);
  std::string missing;
  for (const auto& entry : fs::directory_iterator(folder.dir / "lines")) {
    missing = entry.path().filename().string();
    fs::remove(entry.path());
    break;
  }
  const CommandRun run = Track(folder.Args());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(missing), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("does not exist"), std::string::npos) << run.output;
}

TEST(TrackCli, PriorThatDoesNotCoverTheSequenceIsBadInput) {
  const SimulatedFolder folder("track_cli_prior", core::MakeSyntheticRoomMap(3, 12), 20);
  core::Trajectory prior;
  ASSERT_TRUE(core::ReadTumTrajectory(folder.dir / "prior.tum", &prior).ok());
  prior.poses.resize(10);
  const fs::path short_prior = folder.dir / "short_prior.tum";
  ASSERT_TRUE(core::WriteTumTrajectory(short_prior, prior).ok());
  const CommandRun run = Track(folder.Args() + " --prior " + short_prior.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("short_prior.tum: the prior covers"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("frame 10"), std::string::npos) << run.output;
}

TEST(TrackCli, EmptyMapAndBadOptionsAreBadInput) {
  const SimulatedFolder folder("track_cli_empty", core::MakeSyntheticRoomMap(3, 12), 5);
  const fs::path empty = lineloc::testing::WriteFile(folder.dir, "empty_map.txt", "");
  CommandRun run = Track("--dataset " + folder.dir.string() + " --map " + empty.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("empty_map.txt"), std::string::npos) << run.output;
  run = Track(folder.Args() + " --init guess");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("expected gt, pnp:FILE or tum:FILE"), std::string::npos) << run.output;
  run = Track(folder.Args() + " --init pnp:" + (folder.dir / "no_pairs.txt").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("no_pairs.txt"), std::string::npos) << run.output;
  const fs::path config =
      lineloc::testing::WriteFile(folder.dir, "bad.yaml", "matcher:\n  max_pairs: 0\n");
  run = Track(folder.Args() + " --config " + config.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("max_pairs"), std::string::npos) << run.output;
}

TEST(TrackCli, RealMapWithASyntheticTrajectory) {
  LINELOC_REQUIRE_DATA();
  core::LineMap map;
  ASSERT_TRUE(
      core::ReadLineMap(lineloc::testing::DataDir() / "euroc/V1_room/line_3d.txt", &map).ok());
  const SimulatedFolder folder("track_cli_real", map, 30);
  const CommandRun run = Track(folder.Args() + " --solver reference --max-frames 12");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("tracked 12 frames (reference solver"), std::string::npos)
      << run.output;
  // The RMSE printed must be small, not just printed (it was 0.024 m; a broken solver is metres).
  const size_t at = run.output.find("translation RMSE");
  ASSERT_NE(at, std::string::npos) << run.output;
  const size_t colon = run.output.find("): ", at);
  ASSERT_NE(colon, std::string::npos) << run.output;
  const double rmse_m = std::atof(run.output.c_str() + colon + 3);
  EXPECT_GT(rmse_m, 0.0) << run.output;
  EXPECT_LT(rmse_m, 0.05) << run.output;
}

TEST(TrackCli, DetectsLinesOnRealEurocImages) {
  LINELOC_REQUIRE_DATA();
  const fs::path data = lineloc::testing::DataDir();
  const fs::path dir = lineloc::testing::TempDir("track_cli_detect");
  // The MAV sits still in these frames: a static VIO prior (identity relative motion).
  std::ostringstream prior;
  prior << "# body in vio: timestamp(s) tx ty tz qx qy qz qw\n";
  std::ifstream frames(data / "euroc_v101_micro/mav0/cam0/data.csv");
  std::string line;
  while (std::getline(frames, line)) {
    if (line.empty() || line[0] == '#') continue;
    prior << std::fixed << std::stoll(line.substr(0, line.find(','))) * 1e-9 << " 0 0 0 0 0 0 1\n";
  }
  const fs::path prior_path = lineloc::testing::WriteFile(dir, "static.tum", prior.str());
  const std::string common = "--dataset " + (data / "euroc_v101_micro").string() + " --map " +
                             (data / "euroc/V1_room/line_3d.txt").string();
  const CommandRun run = Track(common + " --detect --max-frames 10 --prior " + prior_path.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("tracked 10 frames"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fallbacks 0"), std::string::npos) << run.output;
  const CommandRun both = Track(common + " --detect --lines " + dir.string());
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_NE(both.output.find("either --lines DIR or --detect"), std::string::npos) << both.output;
  const CommandRun none = Track(common);
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("--lines DIR"), std::string::npos) << none.output;
}

// A frame whose lines file is corrupt (frame 25 of 40): frames 0..24 were tracked and written as
// they went, so X.partial holds them (the name says incomplete); X itself is not written.
TEST(TrackCli, StreamsRowsAndKeepsThemWhenARunStopsEarly) {
  const SimulatedFolder folder("track_cli_stream", core::MakeSyntheticRoomMap(3, 12), 40);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder.dir / "lines")) files.push_back(entry);
  std::sort(files.begin(), files.end());
  lineloc::testing::WriteFile(folder.dir / "lines", files[25].filename().string(), "1 2 x 4\n");
  const fs::path out = folder.dir / "traj.tum", stats = folder.dir / "stats.csv";
  const CommandRun run =
      Track(folder.Args() + " --init gt --out " + out.string() + " --stats " + stats.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(files[25].filename().string() + ":1:"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("traj.tum.partial"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(CountLines(fs::path(out.string() + ".partial")), 25);
  EXPECT_EQ(CountLines(fs::path(stats.string() + ".partial")), 26);  // header + 25 rows
  core::Trajectory partial;
  ASSERT_TRUE(core::ReadTumTrajectory(out.string() + ".partial", &partial).ok());
  EXPECT_LT(core::TranslationDistance(partial.poses.back().pose, folder.groundtruth.poses[24].pose),
            0.03);
  // A complete run renames them into place and leaves no .partial behind.
  lineloc::testing::WriteFile(folder.dir / "lines", files[25].filename().string(), "");
  const CommandRun ok =
      Track(folder.Args() + " --init gt --out " + out.string() + " --stats " + stats.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(CountLines(out), 40);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  EXPECT_FALSE(fs::exists(stats.string() + ".partial"));
}

// The GUI on the same inputs: a bad frame or a corrupt --pairs file is printed on stderr with
// the file and line, and the GUI exits 2 (it was exit 0 with nothing on stderr).
TEST(GuiCli, InputErrorsArePrintedAndExitTwo) {
  const SimulatedFolder folder("gui_cli_errors", core::MakeSyntheticRoomMap(3, 12), 6);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder.dir / "lines")) files.push_back(entry);
  std::sort(files.begin(), files.end());
  const std::string gui = "gui --backend osmesa --frames 2 " + folder.Args();
  const CommandRun good = lineloc::testing::RunLineloc(gui + " --frame 3");
  EXPECT_EQ(good.exit_code, 0) << good.output;
  lineloc::testing::WriteFile(folder.dir / "lines", files[2].filename().string(), "1 2 3\n");
  const CommandRun bad_frame = lineloc::testing::RunLineloc(gui + " --frame 3");
  EXPECT_EQ(bad_frame.exit_code, 2) << bad_frame.output;
  EXPECT_NE(bad_frame.output.find("lineloc: error: "), std::string::npos) << bad_frame.output;
  EXPECT_NE(bad_frame.output.find(files[2].filename().string() + ":1:"), std::string::npos)
      << bad_frame.output;
  const fs::path pairs = lineloc::testing::WriteFile(folder.dir, "pairs.json", "{\"pairs\": [1,");
  const CommandRun bad_pairs =
      lineloc::testing::RunLineloc(gui + " --frame 1 --pairs " + pairs.string());
  EXPECT_EQ(bad_pairs.exit_code, 2) << bad_pairs.output;
  EXPECT_NE(bad_pairs.output.find("lineloc: error: " + pairs.string()), std::string::npos)
      << bad_pairs.output;
}

TEST(TrackCli, DetectNeedsImages) {
  const SimulatedFolder folder("track_cli_noimages", core::MakeSyntheticRoomMap(3, 12), 5);
  const CommandRun run = Track(folder.Args() + " --detect");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("the dataset has no images"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace lineloc::app
