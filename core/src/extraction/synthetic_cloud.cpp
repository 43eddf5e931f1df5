#include "lineloc/core/extraction/synthetic_cloud.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

constexpr double kDoorWidth = 0.9;
constexpr double kDoorHeight = 2.0;

void AddEdge(SyntheticScene* scene, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  scene->true_edges.segments.emplace_back(a, b);
}

// Floor, ceiling, four inner wall faces of the box [0, size]; the 12 edges.
void AddRoomShell(SyntheticScene* scene, const Eigen::Vector3d& size) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  auto face = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                  double su, double sv) {
    SyntheticFace f;
    f.origin = origin;
    f.u_axis = u;
    f.v_axis = v;
    f.size = {su, sv};
    scene->faces.push_back(f);
  };
  face({0, 0, 0}, x, y, size.x(), size.y());         // floor (faces[0])
  face({0, 0, size.z()}, x, y, size.x(), size.y());  // ceiling
  face({0, 0, 0}, x, z, size.x(), size.z());         // y = 0
  face({0, size.y(), 0}, x, z, size.x(), size.z());  // y = max
  face({0, 0, 0}, y, z, size.y(), size.z());         // x = 0
  face({size.x(), 0, 0}, y, z, size.y(), size.z());  // x = max
  const double corners[4][2] = {{0, 0}, {size.x(), 0}, {size.x(), size.y()}, {0, size.y()}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d a(corners[i][0], corners[i][1], 0);
    const Eigen::Vector3d b(corners[(i + 1) % 4][0], corners[(i + 1) % 4][1], 0);
    AddEdge(scene, a, b);
    AddEdge(scene, a + size.z() * z, b + size.z() * z);
    AddEdge(scene, a, a + size.z() * z);
  }
}

// A door opening in `wall` (face index) centred at wall coordinate s: a hole reaching the floor,
// with its two jambs and lintel as edges.
void AddDoor(SyntheticScene* scene, int wall, double s_center) {
  SyntheticFace& f = scene->faces[wall];
  SyntheticFace::Hole hole;
  // t in [-0.05, kDoorHeight]: through the floor line.
  hole.center = {s_center, 0.5 * (kDoorHeight - 0.05)};
  hole.half_size = {0.5 * kDoorWidth, 0.5 * (kDoorHeight + 0.05)};
  f.holes.push_back(hole);
  const Eigen::Vector3d left = f.origin + (s_center - 0.5 * kDoorWidth) * f.u_axis;
  const Eigen::Vector3d right = f.origin + (s_center + 0.5 * kDoorWidth) * f.u_axis;
  const Eigen::Vector3d up = kDoorHeight * f.v_axis;
  AddEdge(scene, left, left + up);
  AddEdge(scene, right, right + up);
  AddEdge(scene, left + up, right + up);
}

// A box standing on the floor (face 0, whose coordinates are world x y), rotated by yaw about z:
// its top and four sides, a hole in the floor under it, and its 12 edges.
void AddBox(SyntheticScene* scene, const Eigen::Vector2d& center, const Eigen::Vector3d& size,
            double yaw_rad) {
  const Eigen::Rotation2Dd rotation(yaw_rad);
  const Eigen::Vector2d half(0.5 * size.x(), 0.5 * size.y());
  Eigen::Vector3d c[4];
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d xy =
        center + rotation * Eigen::Vector2d(signs[i][0] * half.x(), signs[i][1] * half.y());
    c[i] = {xy.x(), xy.y(), 0.0};
  }
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), h = size.z() * z;
  SyntheticFace top;
  top.origin = c[0] + h;
  top.u_axis = (c[1] - c[0]).normalized();
  top.v_axis = (c[3] - c[0]).normalized();
  top.size = {size.x(), size.y()};
  scene->faces.push_back(top);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = c[i];
    const Eigen::Vector3d& b = c[(i + 1) % 4];
    SyntheticFace side;
    side.origin = a;
    side.u_axis = (b - a).normalized();
    side.v_axis = z;
    side.size = {(b - a).norm(), size.z()};
    scene->faces.push_back(side);
    AddEdge(scene, a, b);
    AddEdge(scene, a + h, b + h);
    AddEdge(scene, a, a + h);
  }
  SyntheticFace::Hole footprint;
  footprint.center = center;
  footprint.half_size = half;
  footprint.angle_rad = yaw_rad;
  scene->faces[0].holes.push_back(footprint);
}

double FaceArea(const SyntheticFace& face) {
  double area = face.size.x() * face.size.y();
  for (const SyntheticFace::Hole& hole : face.holes) {
    area -= 4.0 * hole.half_size.x() * hole.half_size.y();
  }
  return std::max(0.0, area);
}

// Two boxes per room at random places, sizes and yaws, clear of the walls and of each other.
void AddRandomBoxes(SyntheticScene* scene, const Eigen::Vector2d& room_min,
                    const Eigen::Vector2d& room_size, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // center, radius
  for (int attempt = 0; attempt < 100 && placed.size() < 2; ++attempt) {
    const Eigen::Vector3d size(0.4 + 0.6 * unit(*rng), 0.4 + 0.4 * unit(*rng),
                               0.3 + 0.7 * unit(*rng));
    const double radius = 0.5 * std::hypot(size.x(), size.y());
    const double margin = radius + 0.5;
    if (room_size.x() < 2 * margin || room_size.y() < 2 * margin) continue;
    const Eigen::Vector2d center(room_min.x() + margin + (room_size.x() - 2 * margin) * unit(*rng),
                                 room_min.y() + margin + (room_size.y() - 2 * margin) * unit(*rng));
    bool clear = true;
    for (const auto& [other, other_radius] : placed) {
      clear = clear && (center - other).norm() > radius + other_radius + 0.4;
    }
    if (!clear) continue;
    placed.emplace_back(center, radius);
    AddBox(scene, center, size, (unit(*rng) - 0.5) * M_PI / 2);
  }
}

}  // namespace

bool SyntheticFace::Hole::Contains(const Eigen::Vector2d& st) const {
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-angle_rad) * (st - center);
  return std::abs(local.x()) <= half_size.x() && std::abs(local.y()) <= half_size.y();
}

SyntheticScene MakeRoomScene() {
  SyntheticScene scene;
  AddRoomShell(&scene, {5.0, 4.0, 2.6});
  AddDoor(&scene, 2, 1.95);
  AddBox(&scene, {3.6, 2.7}, {0.8, 0.6, 0.5}, 0.0);
  AddBox(&scene, {1.3, 2.6}, {0.5, 0.5, 0.9}, 30.0 * M_PI / 180.0);
  AddBox(&scene, {3.3, 1.1}, {0.7, 0.45, 0.4}, -20.0 * M_PI / 180.0);
  return scene;
}

namespace {

// An interior wall at wall coordinate range [0, length] with a door per room it borders: the
// face, its doors, its ceiling line, its floor line (broken at the doors) and its end lines.
void AddInteriorWall(SyntheticScene* scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                     double length, double room_length, double height, std::mt19937* rng) {
  SyntheticFace wall;
  wall.origin = origin;
  wall.u_axis = u;
  wall.v_axis = Eigen::Vector3d::UnitZ();
  wall.size = {length, height};
  scene->faces.push_back(wall);
  const int index = static_cast<int>(scene->faces.size()) - 1;
  std::uniform_real_distribution<double> offset(-0.25 * room_length, 0.25 * room_length);
  const Eigen::Vector3d up = height * Eigen::Vector3d::UnitZ();
  double floor_start = 0.0;
  const int rooms = static_cast<int>(std::lround(length / room_length));
  for (int r = 0; r < rooms; ++r) {
    const double door = (r + 0.5) * room_length + offset(*rng);
    AddDoor(scene, index, door);
    AddEdge(scene, origin + floor_start * u, origin + (door - 0.5 * kDoorWidth) * u);
    floor_start = door + 0.5 * kDoorWidth;
  }
  AddEdge(scene, origin + floor_start * u, origin + length * u);
  AddEdge(scene, origin + up, origin + length * u + up);
  AddEdge(scene, origin, origin + up);
  AddEdge(scene, origin + length * u, origin + length * u + up);
}

}  // namespace

SyntheticScene MakeBuildingScene(int rooms_x, int rooms_y, uint32_t seed) {
  constexpr double kRoomX = 5.0, kRoomY = 4.0, kHeight = 2.8;
  std::mt19937 rng(seed);
  SyntheticScene scene;
  const Eigen::Vector3d size(rooms_x * kRoomX, rooms_y * kRoomY, kHeight);
  AddRoomShell(&scene, size);
  for (int i = 1; i < rooms_x; ++i) {
    AddInteriorWall(&scene, {i * kRoomX, 0, 0}, Eigen::Vector3d::UnitY(), size.y(), kRoomY, kHeight,
                    &rng);
  }
  for (int j = 1; j < rooms_y; ++j) {
    AddInteriorWall(&scene, {0, j * kRoomY, 0}, Eigen::Vector3d::UnitX(), size.x(), kRoomX, kHeight,
                    &rng);
  }
  // Where an x wall crosses a y wall: one vertical crease line.
  for (int i = 1; i < rooms_x; ++i) {
    for (int j = 1; j < rooms_y; ++j) {
      AddEdge(&scene, {i * kRoomX, j * kRoomY, 0}, {i * kRoomX, j * kRoomY, kHeight});
    }
  }
  for (int i = 0; i < rooms_x; ++i) {
    for (int j = 0; j < rooms_y; ++j) {
      AddRandomBoxes(&scene, {i * kRoomX, j * kRoomY}, {kRoomX, kRoomY}, &rng);
    }
  }
  return scene;
}

SyntheticScene MakeBuildingSceneForPoints(size_t num_points, double points_per_m2, uint32_t seed) {
  SyntheticScene best;
  double best_error = 1e300;
  for (int rooms = 1; rooms <= 400; ++rooms) {
    const int rooms_x = static_cast<int>(std::ceil(std::sqrt(rooms)));
    const int rooms_y = (rooms + rooms_x - 1) / rooms_x;
    if (rooms_x * rooms_y != rooms) continue;
    SyntheticScene scene = MakeBuildingScene(rooms_x, rooms_y, seed);
    const double density = num_points / SceneArea(scene);
    const double error = std::abs(std::log(density / points_per_m2));
    if (error < best_error) {
      best_error = error;
      best = std::move(scene);
    }
    if (density < points_per_m2) break;
  }
  return best;
}

double SceneArea(const SyntheticScene& scene) {
  double area = 0.0;
  for (const SyntheticFace& face : scene.faces) area += FaceArea(face);
  return area;
}

PointCloud SampleScene(const SyntheticScene& scene, size_t num_points,
                       const SyntheticSamplingOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, options.noise_sigma_m);
  const double root_ratio = std::sqrt(std::clamp(options.min_density_ratio, 0.01, 1.0));
  // Face density factor in [root_ratio, 1], times a ramp from 1 to root_ratio along s.
  std::vector<double> factor(scene.faces.size()), weight(scene.faces.size());
  double total_weight = 0.0;
  for (size_t f = 0; f < scene.faces.size(); ++f) {
    factor[f] = root_ratio + (1.0 - root_ratio) * unit(rng);
    weight[f] = FaceArea(scene.faces[f]) * factor[f] * 0.5 * (1.0 + root_ratio);
    total_weight += weight[f];
  }
  PointCloud cloud;
  cloud.points.reserve(num_points);
  double cumulative = 0.0;
  for (size_t f = 0; f < scene.faces.size(); ++f) {
    const SyntheticFace& face = scene.faces[f];
    cumulative += weight[f];
    const size_t target =
        f + 1 == scene.faces.size()
            ? num_points
            : static_cast<size_t>(std::llround(num_points * cumulative / total_weight));
    while (cloud.points.size() < target) {
      const Eigen::Vector2d st(face.size.x() * unit(rng), face.size.y() * unit(rng));
      const double ramp = 1.0 - (1.0 - root_ratio) * st.x() / std::max(face.size.x(), 1e-9);
      if (unit(rng) > ramp) continue;
      if (std::any_of(face.holes.begin(), face.holes.end(),
                      [&](const SyntheticFace::Hole& h) { return h.Contains(st); })) {
        continue;
      }
      const Eigen::Vector3d p = face.origin + st.x() * face.u_axis + st.y() * face.v_axis +
                                Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      cloud.points.push_back(p.cast<float>());
    }
  }
  return cloud;
}

}  // namespace lineloc::core
