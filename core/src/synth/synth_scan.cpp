#include "lineloc/core/synth/synth_sequence.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace lineloc::core {

// A bounding-volume hierarchy over the quads: median split on the longest axis, leaves of at
// most 4 quads. A few hundred quads: building takes microseconds, a ray visits ~20 quads.
struct SynthRayCaster::Bvh {
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children; -1: a leaf holding quads [first, first + count)
    int first = 0, count = 0;
  };
  std::vector<SynthQuad> quads;
  std::vector<Node> nodes;

  int Build(int first, int count) {
    Node node;
    for (int i = first; i < first + count; ++i) {
      const SynthQuad& q = quads[i];
      const Eigen::Vector3d corners[4] = {q.origin, q.origin + q.u, q.origin + q.v,
                                          q.origin + q.u + q.v};
      for (const Eigen::Vector3d& c : corners) node.box.extend(c);
    }
    const int index = static_cast<int>(nodes.size());
    nodes.push_back(node);
    if (count <= 4) {
      nodes[index].first = first;
      nodes[index].count = count;
      return index;
    }
    int axis = 0;
    node.box.sizes().maxCoeff(&axis);
    auto centre = [axis](const SynthQuad& q) { return (q.origin + 0.5 * (q.u + q.v))[axis]; };
    std::nth_element(quads.begin() + first, quads.begin() + first + count / 2,
                     quads.begin() + first + count,
                     [&](const SynthQuad& a, const SynthQuad& b) { return centre(a) < centre(b); });
    const int left = Build(first, count / 2);
    const int right = Build(first + count / 2, count - count / 2);
    nodes[index].left = left;
    nodes[index].right = right;
    return index;
  }

  // Slab test: does the ray enter the box before best_t?
  static bool HitsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& inv_d, double best_t) {
    double t0 = 0.0, t1 = best_t;
    for (int a = 0; a < 3; ++a) {
      double near = (box.min()[a] - 1e-9 - o[a]) * inv_d[a];
      double far = (box.max()[a] + 1e-9 - o[a]) * inv_d[a];
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near);
      t1 = std::min(t1, far);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Ray-rectangle: the plane hit, then the hit's coordinates along u and v in [0, 1].
  static std::optional<double> HitQuad(const SynthQuad& q, const Eigen::Vector3d& o,
                                       const Eigen::Vector3d& d) {
    const Eigen::Vector3d n = q.u.cross(q.v);
    const double denom = n.dot(d);
    if (std::abs(denom) < 1e-12) return std::nullopt;
    const double t = n.dot(q.origin - o) / denom;
    if (t <= 1e-6) return std::nullopt;
    const Eigen::Vector3d rel = o + t * d - q.origin;
    const double s = rel.dot(q.u) / q.u.squaredNorm(), r = rel.dot(q.v) / q.v.squaredNorm();
    if (s < 0 || s > 1 || r < 0 || r > 1) return std::nullopt;
    return t;
  }
};

SynthRayCaster::SynthRayCaster(const SynthScene& scene, bool scan_only)
    : bvh_(std::make_unique<Bvh>()) {
  for (const SynthQuad& q : scene.quads) {
    if (q.in_scan || !scan_only) bvh_->quads.push_back(q);
  }
  if (!bvh_->quads.empty()) bvh_->Build(0, static_cast<int>(bvh_->quads.size()));
}

SynthRayCaster::~SynthRayCaster() = default;

std::optional<double> SynthRayCaster::Cast(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction, double max_t) const {
  if (bvh_->nodes.empty()) return std::nullopt;
  const Eigen::Vector3d inv_d = direction.cwiseInverse();
  double best = max_t;
  bool hit = false;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Bvh::Node& node = bvh_->nodes[stack[--top]];
    if (!Bvh::HitsBox(node.box, origin, inv_d, best)) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const auto t = Bvh::HitQuad(bvh_->quads[i], origin, direction);
        if (t && *t < best) {
          best = *t;
          hit = true;
        }
      }
      continue;
    }
    stack[top++] = node.left;
    stack[top++] = node.right;
  }
  return hit ? std::optional<double>(best) : std::nullopt;
}

PointCloud ScanSynthScene(const SynthScene& scene, const SynthScanOptions& options) {
  const SynthRayCaster caster(scene);
  PointCloud cloud;
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double step = options.step_deg * kDegToRad;
  const int azimuths = static_cast<int>(std::round(2 * M_PI / step));
  for (size_t s = 0; s < scene.scanner_stations.size(); ++s) {
    const Eigen::Vector3d& origin = scene.scanner_stations[s];
    const double azimuth0 = 0.37 * static_cast<double>(s);  // stations do not share ray angles
    for (double el = options.min_elevation_deg * kDegToRad;
         el <= options.max_elevation_deg * kDegToRad; el += step) {
      for (int a = 0; a < azimuths; ++a) {
        const double az = azimuth0 + a * step;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        const auto t = caster.Cast(origin, d, options.max_range_m);
        if (!t) continue;
        const double sigma = options.range_sigma_m + options.range_sigma_per_m * *t;
        cloud.points.push_back((origin + (*t + sigma * gauss(rng)) * d).cast<float>());
      }
    }
  }
  cloud.viewpoints = scene.scanner_stations;
  return cloud;
}

namespace {

// Does some station see `point` (no scanned surface before it on the ray)?
bool SeenFromAStation(const SynthScene& scene, const SynthRayCaster& caster,
                      const SynthScanOptions& options, const Eigen::Vector3d& point) {
  constexpr double kSlackM = 0.02;  // the edge's own faces end at it
  for (const Eigen::Vector3d& station : scene.scanner_stations) {
    const Eigen::Vector3d ray = point - station;
    const double range = ray.norm();
    if (range <= kSlackM || range > options.max_range_m) continue;
    const double elevation = std::asin(std::clamp(ray.z() / range, -1.0, 1.0)) / kDegToRad;
    if (elevation < options.min_elevation_deg || elevation > options.max_elevation_deg) continue;
    if (!caster.Cast(station, ray / range, range - kSlackM)) return true;
  }
  return false;
}

}  // namespace

LineMap ScannedEdges(const SynthScene& scene, const SynthScanOptions& options,
                     double min_length_m) {
  const SynthRayCaster caster(scene);
  constexpr double kStepM = 0.01;
  constexpr double kMaxGapM = 0.03;  // single hidden samples (ray through a quad's seam) bridged
  LineMap scanned;
  for (const Segment3d& edge : scene.true_edges.segments) {
    const double length = edge.Length();
    const int samples = std::max(2, static_cast<int>(std::ceil(length / kStepM)) + 1);
    double run_start = -1.0, run_end = -1.0;
    auto close_run = [&] {
      if (run_start >= 0 && (run_end - run_start) * length >= min_length_m) {
        scanned.segments.emplace_back(edge.p1 + run_start * (edge.p2 - edge.p1),
                                      edge.p1 + run_end * (edge.p2 - edge.p1));
      }
      run_start = run_end = -1.0;
    };
    for (int k = 0; k < samples; ++k) {
      const double t = static_cast<double>(k) / (samples - 1);
      if (!SeenFromAStation(scene, caster, options, edge.p1 + t * (edge.p2 - edge.p1))) continue;
      if (run_start >= 0 && (t - run_end) * length > kMaxGapM) close_run();
      if (run_start < 0) run_start = t;
      run_end = t;
    }
    close_run();
  }
  return scanned;
}

}  // namespace lineloc::core
