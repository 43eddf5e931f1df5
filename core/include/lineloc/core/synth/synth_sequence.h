#pragma once

// The moving parts of a rendered synthetic sequence that need no GL: the camera's smooth
// handheld / drone-like flight through a SynthScene and a terrestrial LiDAR scan of it.

#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/synth/synth_scene.h"

#include <cstdint>
#include <memory>
#include <optional>

namespace lineloc::core {

// A smooth flight: the plan's ellipse (or corridor pass) with slow variations of radius, height
// and heading, and a handheld tremor (a few sinusoids of 1-3 Hz). A pure function of time, so
// motion blur can sample inside the exposure; deterministic for the seed.
class SynthFlight {
 public:
  SynthFlight(const SynthFlightPlan& plan, std::uint32_t seed);
  // The camera (OpenCV axes: x right, y down, z forward) in the map at time t (seconds).
  Rigid3d MapFromCam(double t) const;

 private:
  Eigen::Vector3d Position(double t) const;
  SynthFlightPlan plan_;
  double phase_ = 0;             // start angle on the ellipse / corridor, radians
  double shape_phase_[4] = {};   // phases of the slow radius, height, yaw and pitch variations
  double tremor_phase_[9] = {};  // handheld tremor: 3 axes x 3 sinusoids
  double tremor_freq_hz_[3] = {};
};

struct SynthScanOptions {
  double step_deg = 0.2;             // angular step in azimuth and elevation
  double min_elevation_deg = -65.0;  // the tripod hides the rest
  double max_elevation_deg = 85.0;
  double max_range_m = 40.0;
  double range_sigma_m = 0.004;      // Gaussian range noise
  double range_sigma_per_m = 0.001;  // plus this much per metre of range
  std::uint32_t seed = 3;
};

// Ray-casts the scene from every scanner station like a terrestrial scanner: rays at a fixed
// angular step (so the density falls with the square of the range and with grazing angles),
// first hit only (shadows behind objects), range noise along the ray; quads with in_scan false
// (posters, the sky) are transparent.
PointCloud ScanSynthScene(const SynthScene& scene, const SynthScanOptions& options);

// The parts of the scene's true edges that some scanner station sees (a ray within the scanner's
// elevation limits and range reaches the edge before any other scanned surface): what a map
// extracted from the scan can contain at best. Pieces shorter than min_length_m are dropped.
LineMap ScannedEdges(const SynthScene& scene, const SynthScanOptions& options,
                     double min_length_m = 0.1);

// First hit of the ray origin + t * direction (t > 1e-6) with the scanned quads, its t.
class SynthRayCaster {
 public:
  explicit SynthRayCaster(const SynthScene& scene, bool scan_only = true);
  ~SynthRayCaster();
  std::optional<double> Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_t) const;

 private:
  struct Bvh;
  std::unique_ptr<Bvh> bvh_;
};

}  // namespace lineloc::core
