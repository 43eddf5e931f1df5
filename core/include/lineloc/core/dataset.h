#pragma once

#include "lineloc/core/sensor_yaml.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::core {

struct DatasetFrame {
  int index = 0;
  std::int64_t timestamp_ns = 0;
  double time_s = 0.0;
  // Full paths as plain strings: a std::filesystem::path keeps a list of its components, each a
  // path of its own (~300-450 B per frame for a typical folder), which made a 30k-frame list
  // tens of MB (issue 15: memory flat in the sequence length). Both convert to a path implicitly.
  std::string image_path;  // empty for simulated sequences
  std::string lines_path;  // 2D lines file, when the sequence carries them
};

// A camera sequence. Two layouts are read:
//  - EuRoC ASL: DIR/mav0/cam0/{data.csv, data/*.png, sensor.yaml},
//    DIR/mav0/state_groundtruth_estimate0/data.csv (body in world). DIR may also be mav0 itself.
//    A DIR/prior.tum beside it (`lineloc synth`) is read as the VIO prior.
//  - lineloc simulated (written by `lineloc simulate`): DIR/{simulation.yaml, camera.yaml,
//    frames.csv (`timestamp_ns,lines_file`), lines/*.txt, groundtruth.tum, prior.tum}; poses are
//    body in map.
struct Dataset {
  enum class Kind { kEuroc, kSimulated };
  Kind kind = Kind::kEuroc;
  std::filesystem::path root;
  CameraCalibration calibration;
  std::vector<DatasetFrame> frames;
  std::optional<Trajectory> groundtruth;  // body in world (EuRoC) or map (simulated)
  std::optional<Trajectory> prior;        // simulated VIO, body in map (prior.tum)

  const Camera& camera() const { return calibration.camera; }
  const Rigid3d& body_from_cam() const { return calibration.body_from_cam; }
};

struct DatasetLoadOptions {
  bool check_images_exist = true;  // every image named in data.csv must exist
  // File names in data.csv / frames.csv must stay inside the dataset (no absolute paths, no
  // `..` leaving it) unless this is set: a dataset does not make lineloc read elsewhere.
  bool allow_paths_outside = false;

  void VisitFields(class FieldVisitor* v);
};

Status LoadDataset(const std::filesystem::path& path, Dataset* dataset,
                   const DatasetLoadOptions& options = {});
// True when `path` looks like a dataset folder of either layout.
bool IsDatasetFolder(const std::filesystem::path& path);

}  // namespace lineloc::core
