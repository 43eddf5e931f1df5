#pragma once

// Building blocks of the procedural scenes: boxes, walls with openings, recessed doors, posters.
// Each adds its quads and, for geometry, its true edges (edges shorter than kMinEdgeM are left out:
// the extraction drops them too).

#include "lineloc/core/synth/synth_scene.h"

#include <random>

namespace lineloc::core::synth_internal {

constexpr double kMinEdgeM = 0.3;

// An opening in a wall, in wall coordinates: s along the wall from its start, z height.
struct Opening {
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
  bool door = false;  // a recessed closed door leaf fills it; else a window to the sky
};

class SceneBuilder {
 public:
  SceneBuilder(SynthScene* scene, std::uint32_t seed) : scene_(scene), rng_(seed) {}

  int Material(SynthPattern pattern, double albedo, double contrast, double metres_per_tile);
  void Quad(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
            int material, bool in_scan = true, bool stretch = false);
  void Edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
  // A solid box standing on z = min.z(), rotated by yaw_rad about the vertical through its
  // centre; 6 faces and 12 edges (only `edges` true).
  void Box(const Eigen::Vector3d& centre_bottom, const Eigen::Vector3d& size, double yaw_rad,
           int material, bool edges = true);
  // A vertical wall from floor point a to b (z = 0 .. height) with openings, listed
  // counter-clockwise around the room (the room is on the left of a -> b; doors recess and the
  // sky lies on the right). Adds the floor creases outside door openings, the ceiling crease and
  // every opening's borders.
  void Wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double height,
            const std::vector<Opening>& openings, int material, int door_material, int sky);
  // A flat picture 3 mm in front of a wall (camera only: texture edges, not map lines).
  void Poster(const Eigen::Vector3d& centre, const Eigen::Vector3d& right, double width,
              double height, int material);
  // Floor and ceiling of an axis-aligned room, and its vertical corner edges.
  void FloorAndCeiling(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double height,
                       int floor_material, int ceiling_material);
  std::mt19937& rng() { return rng_; }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }

 private:
  void Door(const Eigen::Vector3d& start, const Eigen::Vector3d& along,
            const Eigen::Vector3d& outward, const Opening& o, int material);
  SynthScene* scene_;
  std::mt19937 rng_;
};

}  // namespace lineloc::core::synth_internal
