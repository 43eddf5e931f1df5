#pragma once

#include "lineloc/render/image.h"
#include "lineloc/render/scene.h"
#include "lineloc/render/view.h"

#include <memory>
#include <optional>
#include <string>

namespace lineloc::render {

struct RenderStats {
  int line_vertices = 0;    // world + overlay GL_LINES vertices
  size_t points = 0;        // points in the scene
  size_t points_drawn = 0;  // points that landed in the viewport last frame
};

// Draws a Scene into an offscreen target (colour RGBA8, pick id R32UI, depth) of the current
// context: the camera image behind everything, then depth-tested thick lines, trajectories,
// frustums, grid and splatted points, then 2D overlays in image pixels. Works the same in the
// GLFW, OSMesa and null contexts.
class Renderer {
 public:
  // Needs a current context (CreateContext); nullptr with a message on failure.
  static std::unique_ptr<Renderer> Create(int width, int height, std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] bool Resize(int width, int height, std::string* error);
  // Uploads the draw lists; call again when they change (not per frame).
  void SetScene(const Scene& scene);
  // Renders one frame of the current scene from `view`.
  void Render(const ViewCamera& view);

  // The colour target as RGB, row 0 at the top.
  Image ReadColor() const;
  // Its red channel only (one channel, row 0 at the top): grey scenes at a third of the cost.
  Image ReadRed() const;
  // The pickable item nearest to pixel (x, y) (top-left origin) within radius_px, if any, in
  // the last rendered frame; with `only`, the nearest item of that kind (e.g. a cloud point
  // between map lines). The first pick after a frame draws that frame's ID buffer.
  std::optional<PickId> Pick(int x, int y, int radius_px = 3,
                             std::optional<PickKind> only = std::nullopt);
  // Binds the target with only the colour attachment, viewport set: draw ImGui on top here.
  void BindColorTarget() const;
  // Copies the colour target to the window's default framebuffer (glfw), scaled to its size.
  void PresentToDefaultFramebuffer(int width, int height) const;

  // GL name of the colour target, e.g. for ImGui::Image(id, size, ImVec2(0, 1), ImVec2(1, 0))
  // (GL rows run bottom-up, hence the flipped v).
  unsigned int ColorTexture() const;

  // Scales the mesh's radiance before its gamma (a camera's exposure); 1 by default.
  void SetMeshExposure(float exposure);

  // At most about this many cloud points in colour frames (a stratified subset, PointSplat),
  // e.g. while a camera moves; 0 (default): all. Pick frames always draw all of them.
  void SetPointBudget(size_t points);
  // At most this many segments of each segment set of over 4096 (such sets are stored in a
  // spread order, so the drawn ones cover the whole set) in colour frames; 0 (default): all.
  void SetLineBudget(size_t segments);

  // Threads of the CPU point splat for clouds over 200k points; 0 (default): half the hardware
  // threads, at most 4, leaving the rest to llvmpipe's rasteriser.
  void SetPointSplatThreads(int threads);

  int width() const;
  int height() const;
  const RenderStats& stats() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineloc::render
