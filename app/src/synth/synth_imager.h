#pragma once

// Camera images of a SynthScene: the renderer draws the lit, textured mesh on an undistorted
// canvas large enough to cover the lens (optionally supersampled); each raw pixel then samples
// the canvas at its undistorted position (the core camera model) with a box filter over its
// sub-pixels, so the image carries the camera's radtan distortion. Exposure, motion blur and
// sensor noise are applied here.

#include "lineloc/app/synth_sequence.h"
#include "lineloc/core/camera.h"
#include "lineloc/render/context.h"
#include "lineloc/render/renderer.h"

#include <memory>
#include <random>
#include <vector>

namespace lineloc::app::synth_internal {

// The mesh of the scene's quads (two triangles each) with one texture layer per material.
render::TexturedMesh BuildSynthMesh(const core::SynthScene& scene, int texture_size);

class SynthImager {
 public:
  static core::Status Create(const core::SynthScene& scene, const core::Camera& camera,
                             const SynthOptions& options, std::unique_ptr<SynthImager>* imager);
  // The raw grey image of a camera at the given poses (several: motion blur, averaged) with
  // exposure `gain`; noise from `rng`.
  render::Image Render(const std::vector<core::Rigid3d>& map_from_cam, double gain,
                       std::mt19937* rng);
  int canvas_width() const { return canvas_.width; }
  int canvas_height() const { return canvas_.height; }

 private:
  SynthImager() = default;
  void BuildRemap();
  core::Camera camera_;
  SynthOptions options_;
  render::Intrinsics canvas_;  // the undistorted, supersampled canvas
  double pad_x_ = 0, pad_y_ = 0;
  std::unique_ptr<render::Context> context_;
  std::unique_ptr<render::Renderer> renderer_;
  // Per raw pixel and sub-pixel: canvas texel index of the top-left bilinear tap and weights.
  struct Tap {
    std::int32_t index = -1;
    float fx = 0, fy = 0;
  };
  std::vector<Tap> taps_;
  std::vector<float> accumulation_;
};

}  // namespace lineloc::app::synth_internal
