// A coarse grid search over camera positions at a fixed rotation, scored on the line distance
// field.
#include "lineloc/core/registration/registration.h"

#include "map_samples.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {

std::vector<PositionCandidate> SearchPositions(const LineMap& map, const Camera& camera,
                                               const LineDistanceField& field,
                                               const ChamferAlignmentOptions& chamfer,
                                               const PositionSearchOptions& options,
                                               const Rigid3d& cam_from_map) {
  std::vector<PositionCandidate> kept;
  if (!(options.step_m > 0) || !(options.radius_m >= 0) || options.keep < 1) return kept;
  const std::vector<internal::MapSample> samples = internal::SampleMapLines(
      map, camera, cam_from_map, chamfer.search_sample_spacing_px, chamfer);
  if (samples.empty()) return kept;
  // The samples in the camera frame at the start: a camera centre moved by `shift` (map frame)
  // sees p - R shift, R the start's cam_from_map rotation.
  const Eigen::Matrix3d r = cam_from_map.RotationMatrix();
  std::vector<Eigen::Vector3d> points, dirs;
  points.reserve(samples.size());
  dirs.reserve(samples.size());
  for (const internal::MapSample& s : samples) {
    points.push_back(cam_from_map * s.p_in_map);
    dirs.push_back(r * s.direction_in_map);
  }
  const double near = chamfer.near_plane_m;
  // The chance level at truncation tau: the mean of max(0, 1 - d / tau) over the image and the
  // directions. A position that brings more samples into view (farther from the walls) meets
  // more clutter by chance alone; each sample in view counts only what it scores above chance.
  const auto chance_at = [&](double tau) {
    double chance = 0.0;
    int count = 0;
    const int bins = std::max(1, field.bins());
    for (double y = 0.5 * options.chance_step_px; y < camera.height; y += options.chance_step_px) {
      for (double x = 0.5 * options.chance_step_px; x < camera.width; x += options.chance_step_px) {
        const Eigen::Vector2d u = camera.UndistortPixel(Eigen::Vector2d(x, y));
        if (!field.InFootprint(u)) continue;
        for (int b = 0; b < bins; ++b) {
          double d = 0.0;
          if (!field.Distance(u, (b + 0.5) * 180.0 / bins, &d)) continue;
          chance += d < tau ? 1.0 - d / tau : 0.0;
          ++count;
        }
      }
    }
    return count > 0 ? chance / count : 0.0;
  };
  const auto score_at = [&](const Eigen::Vector3d& shift_in_cam, double tau, double chance) {
    double score = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d u;
      double direction_deg = 0.0, d = 0.0;
      if (!internal::ProjectSample(camera, points[i] - shift_in_cam, dirs[i], near, &u,
                                   &direction_deg)) {
        continue;
      }
      if (!field.InFootprint(u) || !field.Distance(u, direction_deg, &d)) continue;
      score += (d < tau ? 1.0 - d / tau : 0.0) - options.chance_weight * chance;
    }
    return score;
  };
  struct Scored {
    Eigen::Vector3d shift_in_map;
    double score;
  };
  // The grid points of spacing `step` within `radius` of `centre` (map frame shifts), scored.
  const auto score_grid = [&](const Eigen::Vector3d& centre, double step, double radius, double tau,
                              double chance, std::vector<Scored>* out) {
    const int n = static_cast<int>(std::floor(radius / step + 1e-9));
    for (int ix = -n; ix <= n; ++ix) {
      for (int iy = -n; iy <= n; ++iy) {
        for (int iz = -n; iz <= n; ++iz) {
          const Eigen::Vector3d offset = step * Eigen::Vector3d(ix, iy, iz);
          const Eigen::Vector3d shift = centre + offset;
          if (offset.norm() > radius + 1e-9 || shift.norm() > options.radius_m + 1e-9) continue;
          out->push_back({shift, score_at(r * shift, tau, chance)});
        }
      }
    }
  };
  // The best `count` shifts at least `separation` apart, best first (ties keep the grid order;
  // the start is not favoured, it is one point of many).
  const auto best_apart = [](std::vector<Scored>* v, int count, double separation) {
    std::stable_sort(v->begin(), v->end(),
                     [](const Scored& a, const Scored& b) { return a.score > b.score; });
    std::vector<Scored> taken;
    for (const Scored& g : *v) {
      if (static_cast<int>(taken.size()) >= count) break;
      if (std::all_of(taken.begin(), taken.end(), [&](const Scored& t) {
            return (t.shift_in_map - g.shift_in_map).norm() >= separation;
          })) {
        taken.push_back(g);
      }
    }
    return taken;
  };
  const double tau = options.truncation_px;
  std::vector<Scored> grid;
  if (options.coarse) {
    // Coarse to fine: the grid at twice the step, scored at twice the truncation (its peaks are
    // twice as wide); around each of the 4 x keep best coarse points (two coarse steps apart) the
    // fine grid (the step, +-1 step on each axis) at the truncation. ~850 scored positions in a
    // 1 m radius instead of 4,189.
    std::vector<Scored> coarse;
    score_grid(Eigen::Vector3d::Zero(), 2.0 * options.step_m, options.radius_m, 2.0 * tau,
               chance_at(2.0 * tau), &coarse);
    const double chance = chance_at(tau);
    for (const Scored& seed : best_apart(&coarse, 4 * options.keep, 4.0 * options.step_m - 1e-9)) {
      score_grid(seed.shift_in_map, options.step_m, std::sqrt(3.0) * options.step_m, tau, chance,
                 &grid);
    }
  } else {
    score_grid(Eigen::Vector3d::Zero(), options.step_m, options.radius_m, tau, chance_at(tau),
               &grid);
  }
  for (const Scored& g : best_apart(&grid, options.keep, options.min_separation_m)) {
    // Camera centre c' = c + shift: cam_from_map' = (R, t - R shift).
    kept.push_back(
        {Rigid3d(cam_from_map.rotation, cam_from_map.translation - r * g.shift_in_map), g.score});
  }
  return kept;
}

}  // namespace lineloc::core
