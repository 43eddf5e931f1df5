// `lineloc-bench render` (P4): headless frames per second at 1280x720 under OSMesa for 10k
// thick lines + 1M points, the lineloc renderer (geometry-shader lines, CPU point splat, ID
// buffer) vs a naive renderer (one VBO, GL_POINTS + GL_LINES, same flat shader) in the same run.
// Both see the same scene from the same orbiting camera, frames interleaved; each frame ends with
// glFinish.
#include "lineloc/render/context.h"
#include "lineloc/render/program.h"
#include "lineloc/render/renderer.h"

#include "bench.h"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <random>

namespace lineloc::bench {
namespace {

// Segments and points on the walls, floor and furniture of a 20 x 12 x 4 m room, seeded.
render::Scene BenchScene(int lines, int points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-10, 10), y(-6, 6), z(0, 4), d(-0.6f, 0.6f);
  render::Scene scene;
  render::Segments3d set;
  for (int i = 0; i < lines; ++i) {
    const Eigen::Vector3f a(x(rng), y(rng), z(rng));
    set.endpoints.push_back(a);
    set.endpoints.push_back(a + Eigen::Vector3f(d(rng), d(rng), d(rng)) * 2.0f);
    set.colors.push_back(render::ColorMap(a.z() / 4.0f));
  }
  set.pick = render::PickKind::kMapLine;
  scene.segments.push_back(std::move(set));
  render::PointCloud cloud;
  cloud.points.reserve(points);
  for (int i = 0; i < points; ++i) {
    Eigen::Vector3f p(x(rng), y(rng), z(rng));
    switch (i % 3) {  // on a wall, the floor, or anywhere inside
      case 0:
        p.x() = (i % 2 ? -10.0f : 10.0f);
        break;
      case 1:
        p.z() = 0.0f;
        break;
      default:
        break;
    }
    cloud.points.push_back(p);
  }
  cloud.color = {200, 200, 200, 255};
  scene.clouds.push_back(std::move(cloud));
  return scene;
}

// The naive baseline: everything in one VBO, drawn as GL_POINTS then GL_LINES.
class NaiveRenderer {
 public:
  explicit NaiveRenderer(const render::Scene& scene) {
    struct Vertex {
      float x, y, z;
      render::Rgba color;
      std::uint32_t id;
    };
    std::vector<Vertex> vertices;
    for (const auto& p : scene.clouds[0].points)
      vertices.push_back({p.x(), p.y(), p.z(), scene.clouds[0].color, 0});
    points_ = static_cast<GLsizei>(vertices.size());
    const render::Segments3d& set = scene.segments[0];
    for (size_t i = 0; i < set.endpoints.size(); ++i) {
      const auto& p = set.endpoints[i];
      vertices.push_back({p.x(), p.y(), p.z(), set.colors[i / 2], 0});
    }
    line_vertices_ = static_cast<GLsizei>(vertices.size()) - points_;
    std::string error;
    program_ = render::Program::Create(render::BuiltinProgramSpec("flat"), &error);
    render::gl.GenVertexArrays(1, &vao_);
    render::gl.GenBuffers(1, &vbo_);
    render::gl.BindVertexArray(vao_);
    render::gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    render::gl.BufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Vertex), vertices.data(),
                          GL_STATIC_DRAW);
    render::gl.EnableVertexAttribArray(0);
    render::gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    render::gl.EnableVertexAttribArray(1);
    render::gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                                   reinterpret_cast<const void*>(12));
    render::gl.EnableVertexAttribArray(2);
    render::gl.VertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(Vertex),
                                    reinterpret_cast<const void*>(16));
  }
  ~NaiveRenderer() {
    render::gl.DeleteBuffers(1, &vbo_);
    render::gl.DeleteVertexArrays(1, &vao_);
  }
  void Render(const render::ViewCamera& view, int width, int height) const {
    render::gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    render::gl.Viewport(0, 0, width, height);
    render::gl.ClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    render::gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    render::gl.Enable(GL_DEPTH_TEST);
    program_->Use();
    program_->Set("u_clip_from_world", view.ClipFromWorld());
    program_->Set("u_point_size_px", 1.0f);
    render::gl.BindVertexArray(vao_);
    render::gl.DrawArrays(GL_POINTS, 0, points_);
    render::gl.DrawArrays(GL_LINES, points_, line_vertices_);
  }

 private:
  std::unique_ptr<render::Program> program_;
  GLuint vao_ = 0, vbo_ = 0;
  GLsizei points_ = 0, line_vertices_ = 0;
};

// Frames are interleaved, a few of ours then one naive, so that a change of machine load hits
// both sides alike; the camera orbits 10 degrees of yaw per frame (nothing is reused between
// frames); the first round is a warm-up. Milliseconds per frame, glFinish included.
struct FrameTimes {
  std::vector<double> ours, naive;
};

template <typename Ours, typename Naive>
FrameTimes TimeInterleaved(int ours_frames, int naive_frames, Ours render_ours,
                           Naive render_naive) {
  render::OrbitCamera orbit;
  orbit.distance_m = 16.0;
  orbit.target = {0, 0, 1.5};
  const int naive_rounds = std::max(naive_frames, 1);
  const int ours_per_round = std::max(ours_frames / naive_rounds, 1);
  FrameTimes times;
  auto timed = [&orbit](auto render_frame) {
    orbit.Rotate(10.0, 0.0);
    Stopwatch watch;
    render_frame(orbit);
    render::gl.Finish();
    return watch.ElapsedMs();
  };
  for (int round = 0; round <= naive_rounds; ++round) {
    for (int i = 0; i < ours_per_round; ++i) {
      const double ms = timed(render_ours);
      if (round > 0) times.ours.push_back(ms);
    }
    if (naive_frames <= 0) continue;
    const double ms = timed(render_naive);
    if (round > 0) times.naive.push_back(ms);
  }
  return times;
}

int RunRender(int argc, char** argv) {
  CLI::App app{"P4: headless render fps, lineloc renderer vs naive GL_POINTS + GL_LINES",
               "lineloc-bench render"};
  int width = 1280, height = 720, lines = 10000, points = 1000000, frames = 20, naive_frames = 5;
  std::string json_path;
  app.add_option("--lines", lines, "thick line segments");
  app.add_option("--points", points, "points");
  app.add_option("--frames", frames, "timed frames of our renderer");
  app.add_option("--naive-frames", naive_frames, "timed frames of the naive renderer");
  app.add_option("--json", json_path, "write the named fields here");
  CLI11_PARSE(app, argc, argv);
  std::string error;
  auto context = render::CreateContext({"osmesa", width, height, "bench", false}, &error);
  if (!context) return std::fprintf(stderr, "lineloc-bench: error: %s\n", error.c_str()), 2;
  const render::Scene scene = BenchScene(lines, points, 7);
  auto renderer = render::Renderer::Create(width, height, &error);
  if (!renderer) return std::fprintf(stderr, "lineloc-bench: error: %s\n", error.c_str()), 2;
  renderer->SetScene(scene);
  const NaiveRenderer naive(scene);
  const FrameTimes times = TimeInterleaved(
      frames, naive_frames,
      [&](const render::OrbitCamera& orbit) { renderer->Render(orbit.View(width, height)); },
      [&](const render::OrbitCamera& orbit) {
        naive.Render(orbit.View(width, height), width, height);
      });
  const std::vector<double>& ours = times.ours;
  const std::vector<double>& baseline = times.naive;
  const double ours_fps = 1000.0 / Percentile(ours, 50);
  const double naive_fps = 1000.0 / Percentile(baseline, 50);
  const nlohmann::json json = {
      {"width", width},
      {"height", height},
      {"lines", lines},
      {"points", points},
      {"ours_fps", ours_fps},
      {"naive_fps", naive_fps},
      {"speedup", ours_fps / naive_fps},
      {"ours_ms_p50", Percentile(ours, 50)},
      {"ours_ms_p99", Percentile(ours, 99)},
      {"naive_ms_p50", Percentile(baseline, 50)},
      {"naive_ms_p99", Percentile(baseline, 99)},
      {"ours_frames", ours.size()},
      {"naive_frames", baseline.size()},
      {"gl_renderer", reinterpret_cast<const char*>(render::gl.GetString(GL_RENDERER))},
  };
  std::printf("%-8s %8s %8s %8s\n", "renderer", "fps", "p50 ms", "p99 ms");
  std::printf("%-8s %8.1f %8.1f %8.1f\n", "lineloc", ours_fps, Percentile(ours, 50),
              Percentile(ours, 99));
  std::printf("%-8s %8.1f %8.1f %8.1f\n", "naive", naive_fps, Percentile(baseline, 50),
              Percentile(baseline, 99));
  std::printf("speedup %.1fx at %dx%d, %d lines + %d points\n", ours_fps / naive_fps, width, height,
              lines, points);
  if (!json_path.empty() && !WriteJson(json_path, json)) return 1;
  return 0;
}

const bool kRegistered = RegisterBench(
    {"render", "P4: headless render fps vs a naive GL_POINTS + GL_LINES renderer", &RunRender});

}  // namespace
}  // namespace lineloc::bench
