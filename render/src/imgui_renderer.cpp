#include "lineloc/render/imgui_renderer.h"

#include "lineloc/render/program.h"
#include "lineloc/render/ui_damage.h"

#include "gl_objects.h"
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstddef>

namespace lineloc::render {

struct ImGuiRenderer::Impl {
  std::unique_ptr<Program> program;
  Texture font;
  GLuint vao = 0, vbo = 0, ebo = 0;

  ~Impl() {
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteBuffers(1, &ebo);
    gl.DeleteVertexArrays(1, &vao);
  }
};

ImGuiRenderer::ImGuiRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImGuiRenderer::~ImGuiRenderer() = default;

std::unique_ptr<ImGuiRenderer> ImGuiRenderer::Create(std::string* error) {
  if (ImGui::GetCurrentContext() == nullptr) {
    if (error) *error = "ImGuiRenderer needs an ImGui context (ImGui::CreateContext)";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->program = Program::Create(BuiltinProgramSpec("imgui"), error);
  if (!impl->program) return nullptr;
  ImGuiIO& io = ImGui::GetIO();
  io.BackendRendererName = "lineloc_gl3";
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
  impl->font.Allocate(GL_RGBA8, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels, GL_LINEAR);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(impl->font.id())));

  gl.GenVertexArrays(1, &impl->vao);
  gl.GenBuffers(1, &impl->vbo);
  gl.GenBuffers(1, &impl->ebo);
  gl.BindVertexArray(impl->vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, impl->vbo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, impl->ebo);
  const GLsizei stride = sizeof(ImDrawVert);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(offsetof(ImDrawVert, pos)));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(offsetof(ImDrawVert, uv)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                         reinterpret_cast<const void*>(offsetof(ImDrawVert, col)));
  gl.BindVertexArray(0);
  return std::unique_ptr<ImGuiRenderer>(new ImGuiRenderer(std::move(impl)));
}

// Screen pixels (origin top left, DisplayPos offset) -> clip: an orthographic projection.
void ImGuiRenderer::RenderDrawData(ImDrawData* draw_data, int framebuffer_width,
                                   int framebuffer_height, const PixelRect* region) {
  if (draw_data == nullptr || framebuffer_width <= 0 || framebuffer_height <= 0) return;
  const ImVec2 origin = draw_data->DisplayPos;
  const ImVec2 size = draw_data->DisplaySize;
  if (size.x <= 0 || size.y <= 0) return;
  const ImVec2 scale(framebuffer_width / size.x, framebuffer_height / size.y);
  Eigen::Matrix4f clip_from_screen = Eigen::Matrix4f::Identity();
  clip_from_screen(0, 0) = 2.0f / size.x;
  clip_from_screen(1, 1) = -2.0f / size.y;
  clip_from_screen(0, 3) = -1.0f - 2.0f * origin.x / size.x;
  clip_from_screen(1, 3) = 1.0f + 2.0f * origin.y / size.y;

  gl.Enable(GL_BLEND);
  gl.BlendEquation(GL_FUNC_ADD);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_DEPTH_TEST);
  gl.Enable(GL_SCISSOR_TEST);
  gl.Viewport(0, 0, framebuffer_width, framebuffer_height);
  impl_->program->Use();
  impl_->program->Set("u_clip_from_screen", clip_from_screen);
  impl_->program->Set("u_texture", 0);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindVertexArray(impl_->vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, impl_->vbo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, impl_->ebo);
  constexpr GLenum kIndexType = sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
  for (int n = 0; n < draw_data->CmdListsCount; ++n) {
    const ImDrawList* list = draw_data->CmdLists[n];
    gl.BufferData(GL_ARRAY_BUFFER, list->VtxBuffer.Size * sizeof(ImDrawVert), list->VtxBuffer.Data,
                  GL_STREAM_DRAW);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, list->IdxBuffer.Size * sizeof(ImDrawIdx),
                  list->IdxBuffer.Data, GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback != nullptr) {
        if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
        continue;
      }
      const float x0 = (cmd.ClipRect.x - origin.x) * scale.x;
      const float y0 = (cmd.ClipRect.y - origin.y) * scale.y;
      const float x1 = (cmd.ClipRect.z - origin.x) * scale.x;
      const float y1 = (cmd.ClipRect.w - origin.y) * scale.y;
      if (x1 <= x0 || y1 <= y0) continue;
      // The command's scissor in GL pixels (bottom-left origin), cut to the region if any.
      int sx0 = static_cast<GLint>(x0), sy0 = static_cast<GLint>(framebuffer_height - y1);
      int sx1 = sx0 + static_cast<GLsizei>(x1 - x0), sy1 = sy0 + static_cast<GLsizei>(y1 - y0);
      if (region != nullptr) {
        sx0 = std::max(sx0, region->x0);
        sx1 = std::min(sx1, region->x1);
        sy0 = std::max(sy0, framebuffer_height - region->y1);
        sy1 = std::min(sy1, framebuffer_height - region->y0);
        if (sx1 <= sx0 || sy1 <= sy0) continue;
      }
      gl.Scissor(sx0, sy0, sx1 - sx0, sy1 - sy0);
      gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<intptr_t>(cmd.TextureId)));
      gl.DrawElementsBaseVertex(
          GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount), kIndexType,
          reinterpret_cast<const void*>(static_cast<intptr_t>(cmd.IdxOffset * sizeof(ImDrawIdx))),
          static_cast<GLint>(cmd.VtxOffset));
    }
  }
  gl.Disable(GL_SCISSOR_TEST);
  gl.Disable(GL_BLEND);
  gl.BindVertexArray(0);
}

HeadlessImGuiPlatform::HeadlessImGuiPlatform(int width, int height, float frame_time_s)
    : width_(width), height_(height), frame_time_s_(frame_time_s) {
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.BackendPlatformName = "lineloc_headless";
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  for (int key = 0; key < ImGuiKey_COUNT; ++key) io.KeyMap[key] = key;
}

void HeadlessImGuiPlatform::NewFrame(const ScriptedInput& input) const {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width_), static_cast<float>(height_));
  io.DeltaTime = frame_time_s_;
  ApplyScriptedInput(input);
}

void ApplyScriptedInput(const ScriptedInput& input) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = input.mouse_px.x() < 0 ? ImVec2(-FLT_MAX, -FLT_MAX)
                                       : ImVec2(input.mouse_px.x(), input.mouse_px.y());
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.mouse_down[b];
  io.MouseWheel = input.wheel;
  for (bool& down : io.KeysDown) down = false;
  for (int key : input.keys_down) {
    const int index = key >= 0 && key < ImGuiKey_COUNT ? io.KeyMap[key] : key;
    if (index >= 0 && index < IM_ARRAYSIZE(io.KeysDown)) io.KeysDown[index] = true;
  }
  io.KeyCtrl = input.ctrl;
  io.KeyShift = input.shift;
  io.KeyAlt = io.KeySuper = false;
  for (char c : input.text) io.AddInputCharacter(static_cast<unsigned char>(c));
}

}  // namespace lineloc::render
