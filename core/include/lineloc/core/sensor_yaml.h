#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"

#include <filesystem>
#include <optional>

namespace lineloc::core {

// A camera calibration file of either kind: Kalibr/EuRoC `sensor.yaml` (`T_BS`, `intrinsics`,
// `distortion_model`, `distortion_coefficients`, `resolution`) or the paper's OpenCV FileStorage
// `sensor.yaml` (`projection_parameters`, `distortion_parameters`,
// `extrinsicRotation/Translation`).
struct CameraCalibration {
  Camera camera;
  Rigid3d body_from_cam;       // T_BS, or extrinsicRotation/Translation
  bool has_image_size = true;  // the paper's EuRoC files do not give the image size
};

// The paper's tracker settings and ground-truth-to-map bias from its sensor.yaml.
struct PaperSettings {
  Rigid3d map_from_gt_world;  // initialRotation (orthonormalised) / initialTranslation
  int iterations = 2;
  int per_inliers = 8;
  double threshold_px = 30.0;  // d0
  double lamda_rad = 0.1745;   // theta0
};

Status ReadKalibrCamera(const std::filesystem::path& path, CameraCalibration* calibration);
Status ReadPaperSensorYaml(const std::filesystem::path& path, CameraCalibration* calibration,
                           PaperSettings* settings);
// Either format, decided by its keys.
Status ReadCameraCalibration(const std::filesystem::path& path, CameraCalibration* calibration);
// Writes a Kalibr-style sensor.yaml that ReadKalibrCamera reads back.
Status WriteKalibrCamera(const std::filesystem::path& path, const CameraCalibration& calibration);

}  // namespace lineloc::core
