#include "lineloc/render/renderer.h"

#include "lineloc/render/program.h"

#include "gl_objects.h"
#include "mesh_painter.h"
#include "point_splat.h"
#include "scene_geometry.h"
#include <climits>

#include <algorithm>

namespace lineloc::render {

struct Renderer::Impl {
  std::unique_ptr<Program> lines, lines_pick, flat, image, splat;
  std::unique_ptr<MeshPainter> mesh;
  RenderTarget target;
  LineVertexBuffer world_lines, overlay_lines, overlay_triangles;
  std::vector<DrawRange> world_ranges, overlay_ranges;
  Texture image_texture, splat_texture;
  bool has_image = false, grey_image = false;
  int overlay_width = 0, overlay_height = 0;
  PointSplat splat_buffers;
  Rgba background;
  RenderStats stats;
  ViewCamera last_view;
  bool ids_current = false;  // the ID attachment holds the last frame's ids
  size_t point_budget = 0;   // colour frames: at most about this many points (0: all)
  size_t line_budget = 0;    // colour frames: segments of each spread set at most (0: all)

  void AllocateSplat(int width, int height) {
    splat_buffers.Resize(width, height);
    splat_texture.Allocate(GL_RG32UI, width, height, GL_RG_INTEGER, GL_UNSIGNED_INT, nullptr);
  }
  void DrawLines(const LineVertexBuffer& buffer, const std::vector<DrawRange>& ranges,
                 const Eigen::Matrix4f& clip_from_world, bool ids) const;
  void DrawImage() const;
  void DrawPoints(const Eigen::Matrix4f& clip_from_world, bool ids);
  void DrawOverlay(bool ids) const;
  void DrawFrame(const ViewCamera& view, RenderTarget::Pass pass);
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

std::unique_ptr<Renderer> Renderer::Create(int width, int height, std::string* error) {
  auto impl = std::make_unique<Impl>();
  for (auto [program, name] :
       {std::pair{&impl->lines, "lines"}, std::pair{&impl->lines_pick, "lines_pick"},
        std::pair{&impl->flat, "flat"}, std::pair{&impl->image, "image"},
        std::pair{&impl->splat, "splat"}}) {
    *program = Program::Create(BuiltinProgramSpec(name), error);
    if (!*program) return nullptr;
  }
  impl->mesh = MeshPainter::Create(error);
  if (!impl->mesh) return nullptr;
  std::unique_ptr<Renderer> renderer(new Renderer(std::move(impl)));
  if (!renderer->Resize(width, height, error)) return nullptr;
  return renderer;
}

bool Renderer::Resize(int width, int height, std::string* error) {
  if (!impl_->target.Resize(width, height, error)) return false;
  impl_->AllocateSplat(width, height);
  return true;
}

void Renderer::SetScene(const Scene& scene) {
  Impl& impl = *impl_;
  LineBatch world = BuildWorldLines(scene);
  impl.world_lines.Upload(world.vertices);
  impl.world_ranges = std::move(world.ranges);
  LineBatch overlay = BuildOverlayLines(scene.overlay);
  impl.overlay_lines.Upload(overlay.vertices);
  impl.overlay_ranges = std::move(overlay.ranges);
  impl.overlay_triangles.Upload(BuildOverlayTriangles(scene.overlay));
  impl.has_image = !scene.image.empty();
  if (impl.has_image) {
    static constexpr GLenum kFormats[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
    const GLenum format = kFormats[std::clamp(scene.image.channels, 1, 4) - 1];
    impl.grey_image = scene.image.channels == 1;
    impl.image_texture.Allocate(GL_RGBA8, scene.image.width, scene.image.height, format,
                                GL_UNSIGNED_BYTE, scene.image.pixels.data(), GL_LINEAR);
  }
  impl.overlay_width = scene.overlay.width > 0 ? scene.overlay.width : scene.image.width;
  impl.overlay_height = scene.overlay.height > 0 ? scene.overlay.height : scene.image.height;
  impl.splat_buffers.SetClouds(scene.clouds);
  impl.mesh->SetMesh(scene.mesh);
  impl.background = scene.background;
  impl.stats.line_vertices = impl.world_lines.size() + impl.overlay_lines.size();
  impl.stats.points = 0;
  for (const PointCloud& cloud : scene.clouds) impl.stats.points += cloud.points.size();
}

void Renderer::Impl::DrawLines(const LineVertexBuffer& buffer, const std::vector<DrawRange>& ranges,
                               const Eigen::Matrix4f& clip_from_world, bool ids) const {
  if (ranges.empty()) return;
  const Program& program = ids ? *lines_pick : *lines;
  program.Use();
  program.Set("u_clip_from_world", clip_from_world);
  program.Set("u_viewport_px", Eigen::Vector2f(target.width(), target.height()));
  buffer.Bind();
  // Colour pass: a line's alpha blends it over what is below (layer opacity); the colour
  // target keeps alpha 1. The ID pass writes integers, which never blend.
  if (!ids) {
    gl.Enable(GL_BLEND);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  for (const DrawRange& range : ranges) {
    program.Set("u_width_px", range.width_px);
    if (ids) program.Set("u_endpoint_px", range.pick_endpoints ? 6.0f : 0.0f);
    gl.DepthMask(range.depth_write ? GL_TRUE : GL_FALSE);
    // Level of detail: a spread set's prefix of line_budget segments (colour frames only).
    const int count = range.spread && !ids && line_budget > 0
                          ? std::min(range.count, static_cast<int>(2 * line_budget))
                          : range.count;
    gl.DrawArrays(GL_LINES, range.first, count);
  }
  gl.Disable(GL_BLEND);
}

void Renderer::Impl::DrawImage() const {
  image->Use();
  image_texture.Bind(0);
  image->Set("u_image", 0);
  image->Set("u_grey", grey_image ? 1 : 0);
  overlay_lines.Bind();  // any VAO: the quad comes from gl_VertexID
  gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

// The GL work queued so far is flushed first: llvmpipe's threads rasterise it while this
// thread splats the points.
void Renderer::Impl::DrawPoints(const Eigen::Matrix4f& clip_from_world, bool ids) {
  if (splat_buffers.size() == 0) return;
  gl.Flush();
  stats.points_drawn = splat_buffers.Draw(clip_from_world, ids, ids ? 0 : point_budget);
  if (stats.points_drawn == 0) return;
  splat_texture.Upload(GL_RG_INTEGER, GL_UNSIGNED_INT, splat_buffers.resolved().data());
  splat->Use();
  splat_texture.Bind(0);
  splat->Set("u_splat", 0);
  overlay_lines.Bind();
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::Impl::DrawOverlay(bool ids) const {
  if (overlay_width <= 0 || overlay_height <= 0) return;
  const Eigen::Matrix4f clip_from_pixel = OverlayClipFromPixel(overlay_width, overlay_height);
  DrawLines(overlay_lines, overlay_ranges, clip_from_pixel, ids);
  if (overlay_triangles.size() == 0) return;
  flat->Use();
  flat->Set("u_clip_from_world", clip_from_pixel);
  flat->Set("u_point_size_px", 1.0f);
  overlay_triangles.Bind();
  gl.DrawArrays(GL_TRIANGLES, 0, overlay_triangles.size());
}

// The colour pass writes colour and depth; the pick pass draws the same frame into the id
// attachment and depth only, so the colour image stays as it was.
void Renderer::Impl::DrawFrame(const ViewCamera& view, RenderTarget::Pass pass) {
  const bool ids = pass == RenderTarget::Pass::kIds;
  target.Bind(pass);
  const float clear_color[4] = {background.r / 255.0f, background.g / 255.0f, background.b / 255.0f,
                                1.0f};
  const GLuint no_id[4] = {0, 0, 0, 0};
  const float far_depth = 1.0f;
  if (ids) {
    gl.ClearBufferuiv(GL_COLOR, 1, no_id);
  } else {
    gl.ClearBufferfv(GL_COLOR, 0, clear_color);
  }
  gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_SCISSOR_TEST);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_DEPTH_TEST);
  gl.DepthMask(GL_FALSE);
  if (has_image) DrawImage();
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_TRUE);
  const Eigen::Matrix4f clip_from_world = view.ClipFromWorld();
  mesh->Draw(clip_from_world, view.cam_from_world.inverse().translation().cast<float>());
  DrawLines(world_lines, world_ranges, clip_from_world, ids);
  gl.DepthMask(GL_TRUE);
  DrawPoints(clip_from_world, ids);
  gl.Disable(GL_DEPTH_TEST);
  gl.DepthMask(GL_FALSE);
  DrawOverlay(ids);
  gl.DepthMask(GL_TRUE);
  gl.BindVertexArray(0);
}

// Frames draw colour only; the ID buffer is drawn on demand by the first Pick() of a frame, so
// interactive frames do not pay for it.
void Renderer::Render(const ViewCamera& view) {
  impl_->DrawFrame(view, RenderTarget::Pass::kColor);
  impl_->last_view = view;
  impl_->ids_current = false;
}

Image Renderer::ReadColor() const {
  const int w = width(), h = height();
  std::vector<std::uint8_t> rgba(static_cast<size_t>(w) * h * 4);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->target.framebuffer());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  Image image{w, h, 3, std::vector<std::uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + static_cast<size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = image.pixels.data() + static_cast<size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

Image Renderer::ReadRed() const {
  const int w = width(), h = height();
  std::vector<std::uint8_t> red(static_cast<size_t>(w) * h);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->target.framebuffer());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, red.data());
  Image image{w, h, 1, std::vector<std::uint8_t>(red.size())};
  for (int y = 0; y < h; ++y) {
    std::copy_n(red.data() + static_cast<size_t>(h - 1 - y) * w, w,
                image.pixels.data() + static_cast<size_t>(y) * w);
  }
  return image;
}

std::optional<PickId> Renderer::Pick(int x, int y, int radius_px, std::optional<PickKind> only) {
  if (!impl_->ids_current) {
    impl_->DrawFrame(impl_->last_view, RenderTarget::Pass::kIds);
    impl_->ids_current = true;
  }
  const int r = std::max(radius_px, 0);
  const int x0 = std::max(x - r, 0), x1 = std::min(x + r, width() - 1);
  const int gl_y = height() - 1 - y;
  const int y0 = std::max(gl_y - r, 0), y1 = std::min(gl_y + r, height() - 1);
  if (x0 > x1 || y0 > y1) return std::nullopt;
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<GLuint> ids(static_cast<size_t>(w) * h, 0);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->target.framebuffer());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl.ReadPixels(x0, y0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, ids.data());
  int best_distance = INT_MAX;
  std::optional<PickId> best;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const GLuint id = ids[static_cast<size_t>(j) * w + i];
      const int dx = x0 + i - x, dy = y0 + j - gl_y, distance = dx * dx + dy * dy;
      if (id == 0 || distance >= best_distance) continue;
      const PickId decoded = DecodePickId(id);
      if (only && decoded.kind != *only) continue;
      best_distance = distance;
      best = decoded;
    }
  }
  return best;
}

void Renderer::BindColorTarget() const { impl_->target.Bind(RenderTarget::Pass::kColor); }

void Renderer::PresentToDefaultFramebuffer(int width, int height) const {
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->target.framebuffer());
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl.BlitFramebuffer(0, 0, this->width(), this->height(), 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                     GL_LINEAR);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.Viewport(0, 0, width, height);
}

void Renderer::SetMeshExposure(float exposure) { impl_->mesh->set_exposure(exposure); }
void Renderer::SetPointBudget(size_t points) { impl_->point_budget = points; }
void Renderer::SetLineBudget(size_t segments) { impl_->line_budget = segments; }
void Renderer::SetPointSplatThreads(int threads) { impl_->splat_buffers.set_threads(threads); }
unsigned int Renderer::ColorTexture() const { return impl_->target.color_texture(); }
int Renderer::width() const { return impl_->target.width(); }
int Renderer::height() const { return impl_->target.height(); }
const RenderStats& Renderer::stats() const { return impl_->stats; }

}  // namespace lineloc::render
