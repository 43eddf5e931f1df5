// The joint point + line pair solver: residuals, Levenberg-Marquardt, linear translation.
#include "../tracking/pose_optimizer_internal.h"
#include "pnp_internal.h"
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace lineloc::core::internal {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

bool Used(const std::vector<bool>& use, int i) { return use.empty() || use[i]; }

// cam_from_map <- (Exp(d_theta), d_t) * cam_from_map.
Rigid3d Retract(const Rigid3d& cam_from_map, const Vector6d& delta) {
  return Rigid3d(QuaternionFromAxisAngle(delta.head<3>()), delta.tail<3>()) * cam_from_map;
}

// Gauss-Newton system of the used pairs; returns the robust cost (infinity if a pair is behind).
double BuildSystem(const PnpProblem& problem, const std::vector<bool>& use,
                   const Rigid3d& cam_from_map, double huber_px, Matrix6d* h, Vector6d* g) {
  h->setZero();
  g->setZero();
  double cost = 0.0;
  for (int i = 0; i < problem.size(); ++i) {
    if (!Used(use, i)) continue;
    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, 6> j;
    if (!PairResiduals(problem, i, cam_from_map, &r, &j)) {
      return std::numeric_limits<double>::infinity();
    }
    const double s = r.squaredNorm();
    const double w = huber_px > 0 ? HuberWeight(s, huber_px) : 1.0;
    cost += 0.5 * (huber_px > 0 ? HuberRho(s, huber_px) : s);
    *h += w * j.transpose() * j;
    *g += w * j.transpose() * r;
  }
  return cost;
}

}  // namespace

PnpProblem MakePnpProblem(const PointPairSet& pairs, const Camera& camera) {
  PnpProblem problem;
  problem.camera = camera;
  for (const PointPair& p : pairs.pairs) {
    problem.points_in_map.push_back(p.point_in_map);
    problem.raw_pixels.push_back(p.pixel);
    problem.pixels.push_back(camera.UndistortPixel(p.pixel));
  }
  problem.lines.SetIntrinsics(camera);
  problem.lines.cam_from_current_body = {Rigid3d::Identity()};
  for (const LinePair& l : pairs.line_pairs) {
    const Segment2d s(camera.UndistortPixel(l.segment.p1), camera.UndistortPixel(l.segment.p2));
    problem.segments.push_back(s);
    problem.lines.observations.push_back({0, s.Coefficients(), l.line_in_map.p1, l.line_in_map.p2});
  }
  return problem;
}

// Point pair: r = pi(K p) - u, p = R X + t;
//   dr/dp = [[fx / z, 0, -fx x / z^2], [0, fy / z, -fy y / z^2]],  dp/dxi = [-[p]x | I].
// Line pair: PoseResiduals with body = camera (the tracker's residual and Jacobian).
bool PairResiduals(const PnpProblem& problem, int i, const Rigid3d& cam_from_map,
                   Eigen::Vector2d* r, Eigen::Matrix<double, 2, 6>* jacobian) {
  const Camera& c = problem.camera;
  if (i >= problem.num_points()) {
    const PoseObservation& o = problem.lines.observations[i - problem.num_points()];
    if ((cam_from_map * o.p1_in_map).z() <= 1e-6 || (cam_from_map * o.p2_in_map).z() <= 1e-6) {
      return false;
    }
    *r = PoseResiduals(problem.lines, o, cam_from_map, jacobian);
    return true;
  }
  const Eigen::Vector3d p = cam_from_map * problem.points_in_map[i];
  if (p.z() <= 1e-6) return false;
  const double inv_z = 1.0 / p.z();
  *r = c.UndistortedPixelFromCam(p) - problem.pixels[i];
  if (jacobian) {
    Eigen::Matrix<double, 2, 3> dr_dp;
    dr_dp << c.fx * inv_z, 0, -c.fx * p.x() * inv_z * inv_z, 0, c.fy * inv_z,
        -c.fy * p.y() * inv_z * inv_z;
    for (int row = 0; row < 2; ++row) {
      // -dr_dp * [p]x = (p x dr_dp^T)^T
      jacobian->block<1, 3>(row, 0) = p.cross(dr_dp.row(row).transpose()).transpose();
    }
    jacobian->block<2, 3>(0, 3) = dr_dp;
  }
  return true;
}

double PairError(const PnpProblem& problem, int i, const Rigid3d& cam_from_map) {
  if (i < problem.num_points()) {
    const Eigen::Vector3d p = cam_from_map * problem.points_in_map[i];
    if (p.z() <= 1e-6) return std::numeric_limits<double>::infinity();
    return (problem.camera.PixelFromCam(p) - problem.raw_pixels[i]).norm();
  }
  Eigen::Vector2d r;
  if (!PairResiduals(problem, i, cam_from_map, &r, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  return std::sqrt(0.5 * r.squaredNorm());
}

bool PairPlausible(const PnpProblem& problem, int i, const Rigid3d& cam_from_map) {
  if (i < problem.num_points()) return (cam_from_map * problem.points_in_map[i]).z() > 1e-3;
  const int j = i - problem.num_points();
  const PoseObservation& o = problem.lines.observations[j];
  const Eigen::Vector3d a = cam_from_map * o.p1_in_map, b = cam_from_map * o.p2_in_map;
  if (a.z() <= 1e-3 || b.z() <= 1e-3) return false;
  // Overlap, along the projected map segment, of the drawn segment's projection onto it.
  const Eigen::Vector2d qa = problem.camera.UndistortedPixelFromCam(a);
  const Eigen::Vector2d qb = problem.camera.UndistortedPixelFromCam(b);
  const double length = (qb - qa).norm();
  if (length < 1e-6) return false;
  const Eigen::Vector2d d = (qb - qa) / length;
  const double s1 = (problem.segments[j].p1 - qa).dot(d), s2 = (problem.segments[j].p2 - qa).dot(d);
  const double lo = std::max(0.0, std::min(s1, s2)), hi = std::min(length, std::max(s1, s2));
  return hi - lo > 0.1 * std::max(1.0, std::abs(s2 - s1));
}

JointFit RefineJoint(const PnpProblem& problem, const std::vector<bool>& use, const Rigid3d& start,
                     double huber_px, int max_iterations) {
  JointFit fit;
  fit.cam_from_map = start;
  Matrix6d h;
  Vector6d g;
  fit.cost = BuildSystem(problem, use, start, huber_px, &h, &g);
  if (!std::isfinite(fit.cost)) return fit;
  double lambda = 1e-4 * std::max(1e-12, h.trace() / 6.0);
  for (int it = 0; it < max_iterations; ++it) {
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Matrix6d damped = h;
      damped.diagonal() += lambda * (Vector6d::Ones() + h.diagonal());
      const Vector6d delta = -damped.ldlt().solve(g);
      if (!delta.allFinite()) break;
      const Rigid3d candidate = Retract(fit.cam_from_map, delta);
      Matrix6d h_new;
      Vector6d g_new;
      const double cost = BuildSystem(problem, use, candidate, huber_px, &h_new, &g_new);
      if (cost < fit.cost) {
        const bool tiny = delta.norm() < 1e-12 || fit.cost - cost < 1e-14 * (1.0 + fit.cost);
        fit.cam_from_map = candidate;
        fit.cost = cost;
        h = h_new;
        g = g_new;
        lambda = std::max(1e-12, lambda * 0.3);
        accepted = true;
        if (tiny) it = max_iterations;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) break;
  }
  fit.hessian = h;
  fit.ok = true;
  return fit;
}

bool TranslationForRotation(const PnpProblem& problem, const std::vector<bool>& use,
                            const Eigen::Quaterniond& cam_from_map_rotation,
                            Eigen::Vector3d* translation) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  auto add_row = [&](const Eigen::Vector3d& a, double b) {
    ata += a * a.transpose();
    atb += a * b;
  };
  const Eigen::Matrix3d k_t = problem.camera.K().transpose();
  for (int i = 0; i < problem.size(); ++i) {
    if (!Used(use, i)) continue;
    if (i < problem.num_points()) {
      const Eigen::Vector3d m =
          problem.camera.CamRayFromUndistortedPixel(problem.pixels[i]).normalized();
      const Eigen::Vector3d rx = cam_from_map_rotation * problem.points_in_map[i];
      // [m]x t = -[m]x R X: three rows, rank two.
      for (int row = 0; row < 3; ++row) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(row);
        const Eigen::Vector3d a = e.cross(m);  // row `row` of [m]x, as e . (m x t) = (e x m) . t
        add_row(a, -a.dot(rx));
      }
      continue;
    }
    const PoseObservation& o = problem.lines.observations[i - problem.num_points()];
    const Eigen::Vector3d n = (k_t * o.line).normalized();
    for (const Eigen::Vector3d& p : {o.p1_in_map, o.p2_in_map}) {
      add_row(n, -n.dot(cam_from_map_rotation * p));
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(ata);
  if (eigen.eigenvalues()(0) < 1e-9 * std::max(1.0, eigen.eigenvalues()(2))) return false;
  *translation = ata.ldlt().solve(atb);
  return translation->allFinite();
}

std::vector<Eigen::Quaterniond> SampleRotations(int count) {
  // Shoemake's uniform quaternions from three uniform numbers.
  std::mt19937 rng(20201025);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Quaterniond> rotations;
  rotations.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double u1 = uniform(rng), u2 = 2 * M_PI * uniform(rng), u3 = 2 * M_PI * uniform(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    rotations.emplace_back(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3),
                           b * std::cos(u3));  // (w, x, y, z)
  }
  return rotations;
}

}  // namespace lineloc::core::internal
