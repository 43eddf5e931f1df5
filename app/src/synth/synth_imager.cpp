#include "synth_imager.h"

#include <algorithm>
#include <cmath>

namespace lineloc::app::synth_internal {

render::TexturedMesh BuildSynthMesh(const core::SynthScene& scene, int texture_size) {
  render::TexturedMesh mesh;
  for (const core::SynthMaterial& material : scene.materials) {
    mesh.textures.push_back(
        {texture_size, texture_size, 1, core::MakeMaterialTexture(material, texture_size)});
  }
  for (const core::SynthQuad& q : scene.quads) {
    const double tile = scene.materials[q.material].metres_per_tile;
    // Texture coordinates: repeating every `tile` metres from the world origin along the quad's
    // axes (so the pieces of one wall continue each other's texture), or (posters) once over the
    // quad with the image's top row at the top (v grows down the image, t up the quad).
    const Eigen::Vector2f span = q.stretch_texture
                                     ? Eigen::Vector2f(1, 1)
                                     : Eigen::Vector2f(q.u.norm() / tile, q.v.norm() / tile);
    const Eigen::Vector2f offset = q.stretch_texture
                                       ? Eigen::Vector2f(0, 0)
                                       : Eigen::Vector2f(q.origin.dot(q.u.normalized()) / tile,
                                                         q.origin.dot(q.v.normalized()) / tile);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const Eigen::Vector3f n = q.Normal().cast<float>();
    for (const auto& [s, t] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
      mesh.positions.push_back((q.origin + s * q.u + t * q.v).cast<float>());
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(offset.x() + s * span.x(),
                            q.stretch_texture ? 1.0f - t : offset.y() + t * span.y());
      mesh.layers.push_back(static_cast<float>(q.material));
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
  }
  for (const Eigen::Vector3d& light : scene.lights) mesh.lights.push_back(light.cast<float>());
  return mesh;
}

core::Status SynthImager::Create(const core::SynthScene& scene, const core::Camera& camera,
                                 const SynthOptions& options,
                                 std::unique_ptr<SynthImager>* imager) {
  std::unique_ptr<SynthImager> self(new SynthImager());
  self->camera_ = camera;
  self->options_ = options;
  // The undistorted extent of the raw image's border fixes the canvas.
  double min_x = 0, min_y = 0, max_x = camera.width - 1, max_y = camera.height - 1;
  for (int i = 0; i <= 2 * (camera.width + camera.height); ++i) {
    const double a = static_cast<double>(i) / (2 * (camera.width + camera.height));
    for (const Eigen::Vector2d& raw :
         {Eigen::Vector2d(a * camera.width - 0.5, -0.5),
          Eigen::Vector2d(a * camera.width - 0.5, camera.height - 0.5),
          Eigen::Vector2d(-0.5, a * camera.height - 0.5),
          Eigen::Vector2d(camera.width - 0.5, a * camera.height - 0.5)}) {
      const Eigen::Vector2d u = camera.UndistortPixel(raw);
      min_x = std::min(min_x, u.x());
      min_y = std::min(min_y, u.y());
      max_x = std::max(max_x, u.x());
      max_y = std::max(max_y, u.y());
    }
  }
  const int s = options.supersample;
  self->pad_x_ = std::ceil(-min_x) + 2;
  self->pad_y_ = std::ceil(-min_y) + 2;
  render::Intrinsics& c = self->canvas_;
  c.width = static_cast<int>(s * (std::ceil(max_x) + self->pad_x_ + 3));
  c.height = static_cast<int>(s * (std::ceil(max_y) + self->pad_y_ + 3));
  // Canvas texel i has its centre at undistorted pixel (i + 0.5) / s - 0.5 - pad.
  c.fx = s * camera.fx;
  c.fy = s * camera.fy;
  c.cx = s * (camera.cx + self->pad_x_ + 0.5) - 0.5;
  c.cy = s * (camera.cy + self->pad_y_ + 0.5) - 0.5;
  std::string error;
  self->context_ =
      render::CreateContext({"osmesa", c.width, c.height, "lineloc synth", false}, &error);
  if (self->context_) self->renderer_ = render::Renderer::Create(c.width, c.height, &error);
  if (!self->renderer_) return core::Status::Unavailable("synth: no offscreen renderer: " + error);
  render::Scene draw;
  draw.background = {235, 235, 235, 255};
  draw.grid.visible = false;
  draw.mesh = BuildSynthMesh(scene, options.texture_size);
  draw.mesh.light_power = 0.45f;
  draw.mesh.ambient = 0.12f;
  self->renderer_->SetScene(draw);
  self->BuildRemap();
  *imager = std::move(self);
  return core::Status::Ok();
}

void SynthImager::BuildRemap() {
  const int s = options_.supersample, w = camera_.width, h = camera_.height;
  taps_.assign(static_cast<size_t>(w) * h * s * s, Tap());
  size_t k = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      for (int b = 0; b < s; ++b) {
        for (int a = 0; a < s; ++a, ++k) {
          const Eigen::Vector2d raw(u + (a + 0.5) / s - 0.5, v + (b + 0.5) / s - 0.5);
          const Eigen::Vector2d und = camera_.UndistortPixel(raw);
          const double cx = s * (und.x() + pad_x_ + 0.5) - 0.5;
          const double cy = s * (und.y() + pad_y_ + 0.5) - 0.5;
          const int ix = static_cast<int>(std::floor(cx)), iy = static_cast<int>(std::floor(cy));
          if (ix < 0 || iy < 0 || ix + 1 >= canvas_.width || iy + 1 >= canvas_.height) continue;
          taps_[k] = {iy * canvas_.width + ix, static_cast<float>(cx - ix),
                      static_cast<float>(cy - iy)};
        }
      }
    }
  }
}

render::Image SynthImager::Render(const std::vector<core::Rigid3d>& map_from_cam, double gain,
                                  std::mt19937* rng) {
  const int cw = canvas_.width, ch = canvas_.height;
  accumulation_.assign(static_cast<size_t>(cw) * ch, 0.0f);
  renderer_->SetMeshExposure(static_cast<float>(gain));
  for (const core::Rigid3d& pose : map_from_cam) {
    Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
    const core::Rigid3d cam_from_map = pose.Inverse();
    cam_from_world.linear() = cam_from_map.RotationMatrix();
    cam_from_world.translation() = cam_from_map.translation;
    render::ViewCamera view = render::ThroughTheLensView(canvas_, cam_from_world);
    view.near_m = 0.05;
    view.far_m = 100.0;
    renderer_->Render(view);
    const render::Image grey = renderer_->ReadRed();
    for (size_t i = 0; i < accumulation_.size(); ++i) accumulation_[i] += grey.pixels[i];
  }
  const float scale = 1.0f / static_cast<float>(map_from_cam.size());
  const int s = options_.supersample, w = camera_.width, h = camera_.height;
  render::Image out{w, h, 1, std::vector<std::uint8_t>(static_cast<size_t>(w) * h)};
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  const float inv_taps = scale / static_cast<float>(s * s);
  for (size_t p = 0; p < out.pixels.size(); ++p) {
    float sum = 0.0f;
    for (int k = 0; k < s * s; ++k) {
      const Tap& tap = taps_[p * s * s + k];
      if (tap.index < 0) continue;
      const float* t = accumulation_.data() + tap.index;
      const float top = t[0] + tap.fx * (t[1] - t[0]);
      const float bottom = t[cw] + tap.fx * (t[cw + 1] - t[cw]);
      sum += top + tap.fy * (bottom - top);
    }
    const float level = sum * inv_taps;
    const float sigma = static_cast<float>(options_.read_noise) +
                        static_cast<float>(options_.shot_noise) * std::sqrt(std::max(level, 0.0f));
    out.pixels[p] =
        static_cast<std::uint8_t>(std::clamp(level + sigma * gauss(*rng), 0.0f, 255.0f) + 0.5f);
  }
  return out;
}

}  // namespace lineloc::app::synth_internal
