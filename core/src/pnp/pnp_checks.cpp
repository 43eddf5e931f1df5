// What the PnP result can be trusted for: degeneracy of the labelled geometry, and support of
// the pose by the frame's detected lines.
#include "lineloc/core/pnp/pnp.h"

#include "pnp_internal.h"
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::core {
namespace internal {

namespace {

// The inliers' 3D points: point pairs' map points and line pairs' map ends.
std::vector<Eigen::Vector3d> InlierPoints(const PnpProblem& problem,
                                          const std::vector<bool>& inliers) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < problem.size(); ++i) {
    if (!inliers[i]) continue;
    if (i < problem.num_points()) {
      points.push_back(problem.points_in_map[i]);
    } else {
      const PoseObservation& o = problem.lines.observations[i - problem.num_points()];
      points.push_back(o.p1_in_map);
      points.push_back(o.p2_in_map);
    }
  }
  return points;
}

}  // namespace

// Spread: singular values s1 <= s2 <= s3 of the centred points. Collinear when s2 < 3% of s3;
// planar when s1 < 3% of s3, and frontal when that plane's normal is within 20 degrees of the
// optical axis. The Hessian J^T J is scaled to [rad, rad] (translation times the median depth)
// before its condition number is taken.
namespace {

// Centroid and RMS distance from it.
template <typename Vector>
double RmsSpread(const std::vector<Vector>& points, Vector* mean) {
  *mean = Vector::Zero();
  for (const Vector& p : points) *mean += p / static_cast<double>(points.size());
  double sum = 0.0;
  for (const Vector& p : points) sum += (p - *mean).squaredNorm();
  return points.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(points.size()));
}

}  // namespace

std::string DegenerateImageSpread(const PnpProblem& problem) {
  std::vector<Eigen::Vector2d> pixels = problem.pixels;
  for (const Segment2d& s : problem.segments) {
    pixels.push_back(s.p1);
    pixels.push_back(s.p2);
  }
  Eigen::Vector2d mean;
  const double spread = RmsSpread(pixels, &mean);
  if (spread >= kMinPixelSpreadPx) return "";
  char text[256];
  std::snprintf(text, sizeof(text),
                "degenerate pairs: their pixels all lie within %.2f px (RMS) of (%.1f, %.1f) "
                "(undistorted); "
                "expected pixels spread over the image (at least %.0f px RMS)",
                spread, mean.x(), mean.y(), kMinPixelSpreadPx);
  return text;
}

std::string DegenerateDistance(const PnpProblem& problem, const Rigid3d& cam_from_map) {
  const std::vector<Eigen::Vector3d> points =
      InlierPoints(problem, std::vector<bool>(problem.size(), true));
  Eigen::Vector3d mean;
  const double spread = RmsSpread(points, &mean);
  const double distance = (cam_from_map.Inverse().translation - mean).norm();
  if (std::isfinite(distance) && distance <= kMaxDistanceOverSpread * spread) return "";
  char text[256];
  std::snprintf(text, sizeof(text),
                "degenerate pairs: the best fit puts the camera %.3g m from the labelled points, "
                "which spread %.3g m; expected a camera within %.0f spreads of them",
                distance, spread, kMaxDistanceOverSpread);
  return text;
}

void AssessDegeneracy(const PnpProblem& problem, const std::vector<bool>& inliers,
                      const JointFit& fit, PnpSummary* summary) {
  const std::vector<Eigen::Vector3d> points = InlierPoints(problem, inliers);
  std::vector<double> depths;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    mean += p / static_cast<double>(points.size());
    depths.push_back((fit.cam_from_map * p).z());
  }
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const Eigen::Vector3d s = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double depth = depths.empty() ? 1.0 : std::max(0.1, depths[depths.size() / 2]);
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, depth, depth, depth;
  const Eigen::Matrix<double, 6, 6> h = scale.asDiagonal() * fit.hessian * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> h_eigen(h);
  const double lo = h_eigen.eigenvalues()(0), hi = h_eigen.eigenvalues()(5);
  summary->hessian_condition = lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
  const double normal_z = std::abs((fit.cam_from_map.rotation * eigen.eigenvectors().col(0)).z());
  char detail[200];
  if (points.size() < 3 || s(1) < 0.03 * s(2)) {
    summary->degeneracy = PnpDegeneracy::kCollinear;
    std::snprintf(detail, sizeof(detail),
                  "the labelled 3D points are nearly collinear (spread %.3f m across, %.3f m "
                  "along): label points off that line",
                  s(1), s(2));
  } else if (!summary->alternatives.empty()) {
    summary->degeneracy = PnpDegeneracy::kAmbiguous;
    std::snprintf(detail, sizeof(detail),
                  "%zu other pose(s) fit the pairs about as well: add a pair",
                  summary->alternatives.size());
  } else if (s(0) < 0.03 * s(2) && normal_z > std::cos(20.0 * kDegToRad)) {
    summary->degeneracy = PnpDegeneracy::kPlanarFrontal;
    std::snprintf(detail, sizeof(detail),
                  "the labelled 3D points are nearly planar (%.3f m off the plane) and the plane "
                  "faces the camera (%.0f deg): depth trades with rotation; label points off it",
                  s(0), std::acos(std::min(1.0, normal_z)) * kRadToDeg);
  } else if (summary->hessian_condition > 1e8) {
    summary->degeneracy = PnpDegeneracy::kIllConditioned;
    std::snprintf(detail, sizeof(detail),
                  "the pose is weakly constrained (Hessian condition %.2g): add pairs in other "
                  "directions",
                  summary->hessian_condition);
  } else {
    summary->degeneracy = PnpDegeneracy::kNone;
    detail[0] = '\0';
  }
  summary->degeneracy_detail = detail;
}

}  // namespace internal

std::string PoseVerification::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%s: %d of %d visible map lines supported by detected lines (%.0f%%), RMS %.2f px",
                verified ? "verified" : "NOT verified", supported_lines, visible_lines,
                100.0 * supported_ratio, rms_px);
  return buffer;
}

namespace {

// Clips the map segment to z >= near in the camera; false when nothing is left.
bool ClipToFront(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double near,
                 Eigen::Vector3d* ca, Eigen::Vector3d* cb) {
  if (a.z() < near && b.z() < near) return false;
  *ca = a;
  *cb = b;
  if (a.z() < near) *ca = a + (b - a) * ((near - a.z()) / (b.z() - a.z()));
  if (b.z() < near) *cb = b + (a - b) * ((near - b.z()) / (a.z() - b.z()));
  return true;
}

// Distance from `q` to the nearest detected segment within the angle gate (infinity if none).
double NearestSupport(const std::vector<Segment2d>& lines, const Eigen::Vector2d& q,
                      const Eigen::Vector2d& direction, double cos_gate) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment2d& l : lines) {
    const Eigen::Vector2d d = l.Direction();
    if (std::abs(d.dot(direction)) < cos_gate) continue;
    const double t = std::clamp((q - l.p1).dot(d), 0.0, l.Length());
    best = std::min(best, (l.p1 + t * d - q).norm());
  }
  return best;
}

}  // namespace

PoseVerification VerifyPoseWithLines(const LineMap& map, const Camera& camera,
                                     const std::vector<Segment2d>& lines,
                                     const Rigid3d& cam_from_map, const PnpOptions& options) {
  PoseVerification v;
  const double cos_gate = std::cos(options.verify_max_angle_deg * kDegToRad);
  double sum_sq = 0.0;
  int supporting = 0;
  for (const Segment3d& s : map.segments) {
    Eigen::Vector3d a, b;
    if (!ClipToFront(cam_from_map * s.p1, cam_from_map * s.p2, 0.2, &a, &b)) continue;
    const Eigen::Vector2d pa = camera.UndistortedPixelFromCam(a);
    const Eigen::Vector2d pb = camera.UndistortedPixelFromCam(b);
    const double length = (pb - pa).norm();
    if (length < 1e-6) continue;
    const Eigen::Vector2d d = (pb - pa) / length;
    std::vector<double> near;
    int in_image = 0;
    for (double t = 0.0; t <= length; t += options.verify_sample_spacing_px) {
      const Eigen::Vector2d q = pa + t * d;
      // Far outside the image, radial distortion folds back: both tests are needed.
      if (!camera.InImage(q, 100.0) || !camera.InImage(camera.DistortPixel(q))) continue;
      ++in_image;
      const double dist = NearestSupport(lines, q, d, cos_gate);
      if (dist <= options.verify_max_distance_px) near.push_back(dist);
    }
    if (in_image * options.verify_sample_spacing_px < options.verify_min_line_px) continue;
    ++v.visible_lines;
    if (2 * static_cast<int>(near.size()) < in_image) continue;
    ++v.supported_lines;
    for (double dist : near) sum_sq += dist * dist;
    supporting += static_cast<int>(near.size());
  }
  v.supported_ratio = v.visible_lines > 0 ? double(v.supported_lines) / v.visible_lines : 0.0;
  v.rms_px = supporting > 0 ? std::sqrt(sum_sq / supporting) : 0.0;
  v.verified = v.supported_lines >= options.verify_min_supported_lines &&
               v.supported_ratio >= options.verify_min_supported_ratio;
  return v;
}

}  // namespace lineloc::core
