#pragma once

#include "lineloc/core/camera.h"

namespace lineloc::testing {

// EuRoC cam0 as calibrated by Kalibr (cam0_sensor.yaml): the camera the real-data tests use,
// written once for the tests that need it without reading the file. Core and app tests only.
inline core::Camera EurocCam0() {
  core::Camera camera;
  camera.width = 752;
  camera.height = 480;
  camera.fx = 458.654;
  camera.fy = 457.296;
  camera.cx = 367.215;
  camera.cy = 248.375;
  camera.distortion = core::DistortionModel::kRadTan;
  camera.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return camera;
}

}  // namespace lineloc::testing
