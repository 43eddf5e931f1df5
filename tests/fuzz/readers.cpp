// The readers under fuzz. Each harness writes the input where the reader expects a file (the
// extension chooses the format for point clouds and pairs) and checks the one contract every
// reader has: it returns (no crash, hang or unbounded allocation: libFuzzer and the sanitizers
// see to those) and a failure carries a message that names the file it read.

#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/extraction/line_extraction.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/io.h"
#include "lineloc/core/options.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/sensor_yaml.h"

#include "fuzz_support.h"

#include <cstdio>
#include <cstdlib>

namespace lineloc::fuzz {
namespace {
namespace fs = std::filesystem;
using core::Status;

// Aborts (a libFuzzer crash, the input saved) when a failed read does not name the file (or for
// a folder, the folder) it read. LINELOC_FUZZ_PRINT=1 prints every outcome (to check seeds).
void CheckStatus(const Status& status, const fs::path& file) {
  static const bool print = std::getenv("LINELOC_FUZZ_PRINT") != nullptr;
  if (print) std::fprintf(stderr, "fuzz: %s\n", status.ok() ? "ok" : status.message().c_str());
  if (status.ok() || status.message().find(file.string()) != std::string::npos) return;
  std::fprintf(stderr, "fuzz: the error does not name %s: '%s'\n", file.c_str(),
               status.message().c_str());
  std::abort();
}

// A reader of one file: `Read(path, &value)`.
template <typename Value, Status (*Read)(const fs::path&, Value*)>
void FuzzFile(const char* file_name, std::string_view input) {
  const fs::path path = WriteScratchFile(ScratchDir(), file_name, input);
  Value value;
  CheckStatus(Read(path, &value), path);
}

void FuzzPaperYaml(std::string_view input) {
  const fs::path path = WriteScratchFile(ScratchDir(), "sensor.yaml", input);
  core::CameraCalibration calibration;
  core::PaperSettings settings;
  CheckStatus(core::ReadPaperSensorYaml(path, &calibration, &settings), path);
}

// The config reader (ConfigFile: YAML, sections, keys, every field kind) over the sections whose
// options live outside the tracking code, each then validated as LinelocConfig::Load does.
void FuzzConfig(std::string_view input) {
  const fs::path path = WriteScratchFile(ScratchDir(), "lineloc.yaml", input);
  core::DatasetLoadOptions dataset;
  core::LineDetectorOptions detector;
  core::LineExtractionOptions extraction;
  const std::vector<core::ConfigSection> sections = {
      core::MakeSection("dataset", "", &dataset),
      core::MakeSection("detector", "", &detector),
      core::MakeSection("extraction", "", &extraction),
  };
  core::ConfigFile file;
  Status status = file.Load(path);
  if (status.ok()) status = file.CheckSections(sections);
  for (const core::ConfigSection& section : sections) {
    if (status.ok()) status = file.Apply(section);
  }
  CheckStatus(status, path);
  std::string error;
  (void)detector.IsValid(&error);
  (void)extraction.IsValid(&error);
}

// Dataset folders: the input is split (kPartSeparator) into the files of a layout; one empty
// image (cam0/data/0.png) and lines file (lines/0.txt, the last part) exist so that rows naming
// them pass the existence check.
void FuzzDatasetFolder(const char* layout, const std::vector<std::string>& files,
                       std::string_view input) {
  const fs::path root = ScratchDir() / layout;
  WriteScratchFiles(root, files, SplitParts(input, files.size()));
  core::Dataset dataset;
  CheckStatus(core::LoadDataset(root, &dataset), root);
}

void FuzzEurocFolder(std::string_view input) {
  static const bool image =
      !WriteScratchFile(ScratchDir(), "euroc/mav0/cam0/data/0.png", "").empty();
  (void)image;
  FuzzDatasetFolder("euroc",
                    {"mav0/cam0/sensor.yaml", "mav0/cam0/data.csv",
                     "mav0/state_groundtruth_estimate0/data.csv", "prior.tum"},
                    input);
}

void FuzzSimulatedFolder(std::string_view input) {
  FuzzDatasetFolder("simulated",
                    {"frames.csv", "camera.yaml", "groundtruth.tum", "prior.tum", "lines/0.txt"},
                    input);
}

// JSON pairs through the in-memory parser (the file reader adds only the file read).
void FuzzPairsJson(std::string_view input) {
  const fs::path origin = ScratchDir() / "pairs.json";
  core::PointPairSet pairs;
  CheckStatus(core::PointPairsFromJson(std::string(input), origin, &pairs), origin);
}

}  // namespace

const std::vector<FuzzReader>& Readers() {
  using core::LineMap;
  using core::PointCloud;
  using core::PointPairSet;
  using core::Trajectory;
  static const std::vector<FuzzReader> readers = {
      {"line_map",
       [](std::string_view in) { FuzzFile<LineMap, core::ReadLineMap>("map.txt", in); }},
      {"lines2d",
       [](std::string_view in) {
         FuzzFile<std::vector<core::Segment2d>, core::ReadLines2d>("lines.txt", in);
       }},
      {"tum",
       [](std::string_view in) { FuzzFile<Trajectory, core::ReadTumTrajectory>("gt.tum", in); }},
      {"euroc_csv",
       [](std::string_view in) {
         FuzzFile<Trajectory, core::ReadEurocGroundTruth>("data.csv", in);
       }},
      {"kitti",
       [](std::string_view in) {
         FuzzFile<Trajectory, core::ReadKittiTrajectory>("poses.txt", in);
       }},
      {"kalibr_yaml",
       [](std::string_view in) {
         FuzzFile<core::CameraCalibration, core::ReadKalibrCamera>("sensor.yaml", in);
       }},
      {"paper_yaml", FuzzPaperYaml},
      {"config", FuzzConfig},
      {"pairs_text",
       [](std::string_view in) { FuzzFile<PointPairSet, core::ReadPointPairs>("pairs.txt", in); }},
      {"pairs_json", FuzzPairsJson},
      {"pcd", [](std::string_view in) { FuzzFile<PointCloud, core::ReadPointCloud>("c.pcd", in); }},
      {"ply", [](std::string_view in) { FuzzFile<PointCloud, core::ReadPointCloud>("c.ply", in); }},
      {"dataset_euroc", FuzzEurocFolder},
      {"dataset_simulated", FuzzSimulatedFolder},
  };
  return readers;
}

}  // namespace lineloc::fuzz
