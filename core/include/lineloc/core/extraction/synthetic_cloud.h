#pragma once

#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/core/lines.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace lineloc::core {

// A rectangle in 3D, scene frame (metres): points origin + s * u_axis + t * v_axis for
// s in [0, size.x()], t in [0, size.y()], minus its holes. u_axis and v_axis are orthonormal.
struct SyntheticFace {
  // An oriented rectangle cut out of the face, in face coordinates (s, t).
  struct Hole {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    Eigen::Vector2d half_size = Eigen::Vector2d::Zero();
    double angle_rad = 0.0;  // rotation of the hole's axes from (s, t)
    bool Contains(const Eigen::Vector2d& st) const;
  };
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  std::vector<Hole> holes;
};

// A scene made of planar faces with its true edges: every crease between two faces and every
// boundary of a face that is not continued by a coplanar face (door openings).
struct SyntheticScene {
  std::vector<SyntheticFace> faces;
  LineMap true_edges;
};

// How a scene is turned into a cloud, as a LiDAR map of it would look.
struct SyntheticSamplingOptions {
  // Isotropic Gaussian noise added to every point, metres.
  double noise_sigma_m = 0.01;
  // Uneven density: each face gets a random density factor and a linear density ramp across it;
  // the sparsest spot has this fraction of the densest one's density. 1 = uniform.
  double min_density_ratio = 0.35;
  uint32_t seed = 7;
};

// A 5 x 4 x 2.6 m room: floor, ceiling, four walls, a 0.9 x 2.0 m door opening in one wall and
// three boxes on the floor (two of them rotated about z). 3 + 12 + 3 * 12 = 51 true edges.
SyntheticScene MakeRoomScene();

// A building of rooms_x * rooms_y rooms (5 x 4 x 2.8 m each) on a grid, with zero-thickness
// interior walls that each have a 0.9 x 2.0 m door between neighbouring rooms, and two random
// boxes (rotated about z) per room.
SyntheticScene MakeBuildingScene(int rooms_x, int rooms_y, uint32_t seed = 11);

// The building grid whose area density for `num_points` is closest to `points_per_m2`, so that
// clouds of different sizes have the same density and the scene grows with the point count.
SyntheticScene MakeBuildingSceneForPoints(size_t num_points, double points_per_m2 = 3000.0,
                                          uint32_t seed = 11);

// Samples exactly `num_points` points from the scene's faces (uneven density, noise).
PointCloud SampleScene(const SyntheticScene& scene, size_t num_points,
                       const SyntheticSamplingOptions& options);

// Total area of the faces (holes removed), square metres.
double SceneArea(const SyntheticScene& scene);

}  // namespace lineloc::core
