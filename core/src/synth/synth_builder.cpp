#include "synth_builder.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core::synth_internal {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
constexpr double kDoorRecessM = 0.1;  // a closed door leaf sits this far behind the wall
constexpr double kSkyOffsetM = 0.3;   // the sky quad behind a window

Eigen::Vector3d At(const Eigen::Vector2d& p, double z) { return {p.x(), p.y(), z}; }

}  // namespace

int SceneBuilder::Material(SynthPattern pattern, double albedo, double contrast,
                           double metres_per_tile) {
  SynthMaterial m;
  m.pattern = pattern;
  m.albedo = albedo;
  m.contrast = contrast;
  m.metres_per_tile = metres_per_tile;
  m.seed = static_cast<std::uint32_t>(rng_());
  scene_->materials.push_back(m);
  return static_cast<int>(scene_->materials.size()) - 1;
}

void SceneBuilder::Quad(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                        const Eigen::Vector3d& v, int material, bool in_scan, bool stretch) {
  if (u.norm() < 1e-9 || v.norm() < 1e-9) return;
  SynthQuad q;
  q.origin = origin;
  q.u = u;
  q.v = v;
  q.material = material;
  q.in_scan = in_scan;
  q.stretch_texture = stretch;
  scene_->quads.push_back(q);
}

void SceneBuilder::Edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if ((b - a).norm() >= kMinEdgeM) scene_->true_edges.segments.emplace_back(a, b);
}

void SceneBuilder::Box(const Eigen::Vector3d& centre_bottom, const Eigen::Vector3d& size,
                       double yaw_rad, int material, bool edges) {
  const Eigen::Vector3d ex(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d ey(-ex.y(), ex.x(), 0.0);
  const Eigen::Vector3d dx = ex * size.x(), dy = ey * size.y(), dz = kUp * size.z();
  const Eigen::Vector3d o = centre_bottom - 0.5 * dx - 0.5 * dy;  // bottom corner
  // Four sides with outward normals (u x v), and the top.
  Quad(o, dx, dz, material);
  Quad(o + dx, dy, dz, material);
  Quad(o + dx + dy, -dx, dz, material);
  Quad(o + dy, -dy, dz, material);
  Quad(o + dz, dx, dy, material);
  if (!edges) return;
  const Eigen::Vector3d corners[4] = {o, o + dx, o + dx + dy, o + dy};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = corners[i];
    const Eigen::Vector3d& b = corners[(i + 1) % 4];
    Edge(a, b);
    Edge(a + dz, b + dz);
    Edge(a, a + dz);
  }
}

void SceneBuilder::Door(const Eigen::Vector3d& start, const Eigen::Vector3d& along,
                        const Eigen::Vector3d& outward, const Opening& o, int material) {
  const Eigen::Vector3d a = start + along * o.s0, b = start + along * o.s1;
  const Eigen::Vector3d recess = outward * kDoorRecessM, width = along * (o.s1 - o.s0);
  const Eigen::Vector3d height = kUp * o.z1;
  Quad(a + recess, width, height, material);  // the leaf
  Quad(a, recess, height, material);          // reveals: left, right, head
  Quad(b, recess, height, material);
  Quad(a + height, width, recess, material);
  Edge(a + recess, b + recess);  // the leaf meets the floor
  Edge(a + recess, a + recess + height);
  Edge(b + recess, b + recess + height);
  Edge(a + recess + height, b + recess + height);
  // A handle: clutter, too small for the map.
  const Eigen::Vector3d handle = a + along * (0.85 * (o.s1 - o.s0)) + kUp * 1.0 + recess * 0.7;
  const double yaw = std::atan2(along.y(), along.x());
  Box(handle, {0.14, 0.04, 0.03}, yaw, 0, false);
}

void SceneBuilder::Wall(const Eigen::Vector2d& a2, const Eigen::Vector2d& b2, double height,
                        const std::vector<Opening>& openings, int material, int door_material,
                        int sky) {
  const Eigen::Vector3d a = At(a2, 0.0), b = At(b2, 0.0);
  const double length = (b - a).norm();
  const Eigen::Vector3d along = (b - a) / length;
  const Eigen::Vector3d outward(along.y(), -along.x(), 0.0);  // the room is on the left
  std::vector<double> cuts = {0.0, length};
  for (const Opening& o : openings) {
    cuts.push_back(o.s0);
    cuts.push_back(o.s1);
  }
  std::sort(cuts.begin(), cuts.end());
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double s0 = cuts[i], s1 = cuts[i + 1], mid = 0.5 * (s0 + s1);
    if (s1 - s0 < 1e-6) continue;
    const Eigen::Vector3d p = a + along * s0, w = along * (s1 - s0);
    const Opening* hole = nullptr;
    for (const Opening& o : openings) {
      if (mid > o.s0 && mid < o.s1) hole = &o;
    }
    if (!hole) {
      Quad(p, w, kUp * height, material);
      Edge(p, p + w);
      continue;
    }
    Quad(p, w, kUp * hole->z0, material);
    Quad(p + kUp * hole->z1, w, kUp * (height - hole->z1), material);
    if (!hole->door) Edge(p, p + w);
  }
  Edge(a + kUp * height, b + kUp * height);
  for (const Opening& o : openings) {
    const Eigen::Vector3d p0 = a + along * o.s0, p1 = a + along * o.s1;
    Edge(p0 + kUp * o.z0, p0 + kUp * o.z1);
    Edge(p1 + kUp * o.z0, p1 + kUp * o.z1);
    if (o.z1 < height - 1e-6) Edge(p0 + kUp * o.z1, p1 + kUp * o.z1);
    if (o.z0 > 1e-6) Edge(p0 + kUp * o.z0, p1 + kUp * o.z0);
    if (o.door) {
      Door(a, along, outward, o, door_material);
    } else {
      // The sky: a bright quad behind the window, larger than it; the scanner sees through.
      const Eigen::Vector3d margin = along * 0.6 + kUp * 0.6;
      Quad(p0 + kUp * o.z0 + outward * kSkyOffsetM - margin, along * (o.s1 - o.s0) + along * 1.2,
           kUp * (o.z1 - o.z0) + kUp * 1.2, sky, false);
    }
  }
}

void SceneBuilder::Poster(const Eigen::Vector3d& centre, const Eigen::Vector3d& right, double width,
                          double height, int material) {
  const Eigen::Vector3d normal = kUp.cross(right).normalized();
  Quad(centre - right * (0.5 * width) - kUp * (0.5 * height) + normal * 0.003, right * width,
       kUp * height, material, false, true);
}

void SceneBuilder::FloorAndCeiling(const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                                   double height, int floor_material, int ceiling_material) {
  // The floor reaches under the door recesses; the ceiling faces down (u x v = -z).
  const double m = kDoorRecessM + 0.02;
  const Eigen::Vector2d size = max - min;
  Quad(At(min, 0.0) - Eigen::Vector3d(m, m, 0), Eigen::Vector3d(size.x() + 2 * m, 0, 0),
       Eigen::Vector3d(0, size.y() + 2 * m, 0), floor_material);
  Quad(At(min, height), Eigen::Vector3d(0, size.y(), 0), Eigen::Vector3d(size.x(), 0, 0),
       ceiling_material);
  for (const Eigen::Vector2d& corner :
       {min, Eigen::Vector2d(max.x(), min.y()), max, Eigen::Vector2d(min.x(), max.y())}) {
    Edge(At(corner, 0.0), At(corner, height));
  }
}

}  // namespace lineloc::core::synth_internal
