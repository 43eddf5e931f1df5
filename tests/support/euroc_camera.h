#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/tracking/synthetic_scene.h"

namespace lineloc::testing {

// EuRoC cam0 as calibrated by Kalibr (cam0_sensor.yaml): the camera the real-data tests use,
// written once for the tests that need it without reading the file. Core and app tests only.
inline core::Camera EurocCam0() {
  core::Camera camera = core::MakeSyntheticCamera();  // cam0's pinhole part
  camera.distortion = core::DistortionModel::kRadTan;
  camera.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return camera;
}

}  // namespace lineloc::testing
