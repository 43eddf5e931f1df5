#pragma once

// `lineloc synth`: a rendered synthetic sequence of a procedural indoor scene (core/synth)
// through the renderer (OSMesa, the lit textured mesh painter), written as an EuRoC ASL folder
// with ground truth, a simulated VIO prior, the true edges and a LiDAR scan. See docs/synth.md.

#include "lineloc/core/options.h"
#include "lineloc/core/sensor_yaml.h"
#include "lineloc/core/status.h"
#include "lineloc/core/synth/synth_scene.h"
#include "lineloc/core/synth/synth_sequence.h"

#include <filesystem>
#include <string>

namespace lineloc::app {

struct SynthOptions {
  std::string scene = "office";  // office | room | corridor
  int frames = 300;
  int seed = 1;
  double rate_hz = 20.0;
  int supersample = 2;           // render at this many times the resolution, box-filter down
  double read_noise = 1.5;       // sensor noise sigma, grey levels
  double shot_noise = 0.25;      // plus this times sqrt(grey level)
  double exposure_swing = 0.25;  // exposure varies smoothly by +- this fraction
  double motion_blur_s = 0.0;    // exposure time for motion blur, seconds; 0: sharp
  int motion_blur_samples = 4;   // sub-frames averaged over the exposure time
  double scan_step_deg = 0.25;   // LiDAR angular step; 0: no scan.ply
  double range_sigma_m = 0.004;  // LiDAR range noise
  int texture_size = 256;        // texels per material texture side

  void VisitFields(core::FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

// EuRoC cam0: 752 x 480, pinhole + radtan, its T_BS; 20 Hz.
core::CameraCalibration SynthCalibration();

struct SynthSummary {
  int frames = 0;
  size_t scan_points = 0;
  int true_edges = 0;
  double render_s = 0.0, scan_s = 0.0, total_s = 0.0;
  double write_s = 0.0;      // waiting for the PNG writer thread (it overlaps rendering)
  double prior_ate_m = 0.0;  // unaligned ATE of prior.tum against the ground truth
  double path_length_m = 0.0;
};

// Writes DIR/mav0/cam0/{data/*.png, data.csv, sensor.yaml}, DIR/mav0/state_groundtruth_estimate0/
// data.csv, DIR/{groundtruth.tum, prior.tum, true_lines.txt, scan.ply, synth.yaml}.
core::Status WriteSynthSequence(const std::filesystem::path& dir, const SynthOptions& options,
                                SynthSummary* summary);

// True when DIR holds a complete sequence (its synth.yaml, written last) rendered with these
// options: rendering is deterministic per options, so `lineloc-bench e2e --reuse` need not
// render it again.
bool SynthFolderMatches(const std::filesystem::path& dir, const SynthOptions& options);

// Reads a synth description (a lineloc config file with one section `synth`, keys as
// SynthOptions), e.g. assets/sample/synth.yaml.
core::Status ReadSynthDescription(const std::filesystem::path& path, SynthOptions* options);

// The bundled rendered sample: generated on first use from `description` into the user's cache
// ($XDG_CACHE_HOME or ~/.cache)/lineloc/sample-<hash of the description>, reused afterwards.
struct RenderedSample {
  std::filesystem::path dataset;  // the EuRoC folder
  std::filesystem::path map;      // its true edges
  bool generated = false;         // false: found in the cache
  double seconds = 0.0;           // generation time when generated
};
core::Status EnsureRenderedSample(const std::filesystem::path& description, RenderedSample* sample);

}  // namespace lineloc::app
