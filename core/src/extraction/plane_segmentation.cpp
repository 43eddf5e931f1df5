#include "plane_segmentation.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <thread>

namespace lineloc::core::internal {
namespace {

constexpr int kUnlabelled = -1;

// Running least-squares plane of points, about a reference point for numerical safety.
struct PlaneAccumulator {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double count = 0.0;

  void Add(const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - reference;
    sum += d;
    outer.noalias() += d * d.transpose();
    count += 1.0;
  }
  void Add(const PlaneAccumulator& other) {
    const Eigen::Vector3d shift = other.reference - reference;
    // sum over (d' + shift) and (d' + shift)(d' + shift)^T
    outer += other.outer + other.sum * shift.transpose() + shift * other.sum.transpose() +
             other.count * shift * shift.transpose();
    sum += other.sum + other.count * shift;
    count += other.count;
  }
  Eigen::Vector3d Mean() const { return reference + sum / count; }
  Eigen::Vector3d Normal() const {
    const Eigen::Vector3d mean = sum / count;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(outer / count - mean * mean.transpose());
    return solver.eigenvectors().col(0).normalized();
  }
};

struct GrowState {
  const LineExtractionOptions& options;
  const VoxelCloud& voxels;
  std::vector<int>& labels;
  // This state grows only voxels of its part: cell x below split_x (part 0) or not (part 1);
  // part -1: all voxels.
  int part = -1;
  int split_x = 0;

  bool InPart(int voxel) const {
    return part < 0 || ((voxels.cells[voxel].x() < split_x) == (part == 0));
  }
};

// Grows one region from `seed` with id `id`; returns its accumulator (members in *members).
PlaneAccumulator GrowRegion(int seed, int id, GrowState* state, std::vector<int>* members) {
  const VoxelCloud& voxels = state->voxels;
  const double cos_angle = std::cos(state->options.max_normal_angle_deg * M_PI / 180.0);
  const double max_distance = state->options.max_plane_distance_m;
  PlaneAccumulator plane;
  plane.reference = voxels.centroids[seed].cast<double>();
  plane.Add(plane.reference);
  Eigen::Vector3d normal = voxels.normals[seed].cast<double>();
  Eigen::Vector3d point = plane.reference;
  size_t next_refit = 16;
  members->assign(1, seed);
  state->labels[seed] = id;
  std::array<int, 27> around;
  for (size_t head = 0; head < members->size(); ++head) {
    voxels.index.Neighbourhood(voxels.cells[(*members)[head]], &around);
    for (const int j : around) {
      if (j < 0 || !state->InPart(j) || state->labels[j] != kUnlabelled ||
          voxels.curvature[j] >= 1.0f) {
        continue;
      }
      const Eigen::Vector3d c = voxels.centroids[j].cast<double>();
      if (std::abs(normal.dot(voxels.normals[j].cast<double>())) < cos_angle) continue;
      if (std::abs(normal.dot(c - point)) > max_distance) continue;
      state->labels[j] = id;
      members->push_back(j);
      plane.Add(c);
    }
    if (members->size() >= next_refit) {
      normal = plane.Normal();
      point = plane.Mean();
      next_refit *= 2;
    }
  }
  return plane;
}

// Voxels left over join the adjacent plane they are nearest to (within max_plane_distance_m).
// Every other adjacent plane within that distance shares the voxel for its contour (creases and
// wall crossings then leave no gap in either plane's grid): pairs (voxel, plane) in *shared.
// Each pass reaches one voxel further: into creases, and into the sparse or obliquely scanned
// parts of a surface whose normals are too noisy for the growing (a corner half in shadow).
void AbsorbVoxels(const LineExtractionOptions& options, const VoxelCloud& voxels,
                  const std::vector<PlaneRegion>& planes, std::vector<int>* labels,
                  std::vector<std::pair<int, int>>* shared) {
  std::vector<int> near;
  std::array<int, 27> around;
  for (int pass = 0; pass < options.absorb_passes; ++pass) {
    std::vector<int> next = *labels;
    for (size_t i = 0; i < voxels.size(); ++i) {
      if ((*labels)[i] != kUnlabelled) continue;
      const Eigen::Vector3d c = voxels.centroids[i].cast<double>();
      double best = options.max_plane_distance_m;
      near.clear();
      voxels.index.Neighbourhood(voxels.cells[i], &around);
      for (const int j : around) {
        if (j < 0 || (*labels)[j] == kUnlabelled) continue;
        const int plane = (*labels)[j];
        const double distance = std::abs(planes[plane].SignedDistance(c));
        if (distance > options.max_plane_distance_m) continue;
        if (std::find(near.begin(), near.end(), plane) == near.end()) near.push_back(plane);
        if (distance <= best) {
          best = distance;
          next[i] = plane;
        }
      }
      for (const int plane : near) {
        if (plane != next[i]) shared->emplace_back(static_cast<int>(i), plane);
      }
    }
    labels->swap(next);
  }
}

int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) i = (*parent)[i] = (*parent)[(*parent)[i]];
  return i;
}

// Regions with nearly equal planes become one (they are one surface split by a gap). The
// smaller region's centroid must lie within max_plane_distance_m of the larger one's plane: the
// larger fit is the better one, and a narrow strip's plane (the part of a wall beside a corner)
// may tilt by a degree, which moves it by several centimetres at the far region's centroid.
std::vector<int> CoplanarGroups(const LineExtractionOptions& options,
                                const std::vector<PlaneRegion>& planes,
                                const std::vector<double>& sizes) {
  const double cos_angle = std::cos(options.coplanar_angle_deg * M_PI / 180.0);
  std::vector<int> parent(planes.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t a = 0; a < planes.size(); ++a) {
    for (size_t b = a + 1; b < planes.size(); ++b) {
      if (std::abs(planes[a].normal.dot(planes[b].normal)) < cos_angle) continue;
      const PlaneRegion& larger = sizes[a] >= sizes[b] ? planes[a] : planes[b];
      const PlaneRegion& smaller = sizes[a] >= sizes[b] ? planes[b] : planes[a];
      if (std::abs(larger.SignedDistance(smaller.centroid)) > options.max_plane_distance_m) {
        continue;
      }
      parent[FindRoot(&parent, static_cast<int>(a))] = FindRoot(&parent, static_cast<int>(b));
    }
  }
  for (size_t i = 0; i < planes.size(); ++i) parent[i] = FindRoot(&parent, static_cast<int>(i));
  return parent;
}

void SetPlane(const PlaneAccumulator& fit, PlaneRegion* plane) {
  plane->normal = fit.Normal();
  plane->centroid = fit.Mean();
  plane->offset = -plane->normal.dot(plane->centroid);
}

// Seeds in order of flatness; regions smaller than min_voxels give their voxels back and those
// voxels never seed again.
void GrowAllRegions(size_t min_voxels, GrowState* state, std::vector<PlaneAccumulator>* fits) {
  const VoxelCloud& voxels = state->voxels;
  // Counting sort into 256 curvature bins: flattest first, O(n).
  constexpr int kBins = 256;
  const float max_curvature = static_cast<float>(state->options.max_seed_curvature);
  auto bin_of = [&](size_t i) {
    return std::min(kBins - 1, static_cast<int>(voxels.curvature[i] / max_curvature * kBins));
  };
  std::vector<int> bin_start(kBins + 1, 0);
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (voxels.curvature[i] <= max_curvature && state->InPart(static_cast<int>(i))) {
      ++bin_start[bin_of(i) + 1];
    }
  }
  for (int b = 0; b < kBins; ++b) bin_start[b + 1] += bin_start[b];
  std::vector<int> order(bin_start[kBins]);
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (voxels.curvature[i] <= max_curvature && state->InPart(static_cast<int>(i))) {
      order[bin_start[bin_of(i)]++] = static_cast<int>(i);
    }
  }
  std::vector<char> may_seed(voxels.size(), 1);
  std::vector<int> members;
  for (const int seed : order) {
    if (state->labels[seed] != kUnlabelled || !may_seed[seed]) continue;
    const int id = static_cast<int>(fits->size());
    const PlaneAccumulator fit = GrowRegion(seed, id, state, &members);
    if (members.size() < min_voxels) {
      for (const int m : members) {
        state->labels[m] = kUnlabelled;
        may_seed[m] = 0;
      }
      continue;
    }
    fits->push_back(fit);
  }
}

// The voxel column x (between the 40th and 60th percentile of the voxels' x) with the fewest
// voxels: the split then cuts as few surfaces as possible (none along a wall).
int SplitColumn(const VoxelCloud& voxels) {
  std::vector<int> xs(voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i) xs[i] = voxels.cells[i].x();
  std::sort(xs.begin(), xs.end());
  const int lo = xs[xs.size() * 2 / 5], hi = xs[xs.size() * 3 / 5];
  int best = xs[xs.size() / 2];
  size_t best_count = xs.size();
  for (auto it = std::lower_bound(xs.begin(), xs.end(), lo); it != xs.end() && *it <= hi;) {
    const auto next = std::upper_bound(it, xs.end(), *it);
    if (static_cast<size_t>(next - it) < best_count) {
      best_count = next - it;
      best = *it;
    }
    it = next;
  }
  return best;
}

// With two threads the voxels are split at the median cell x and each half grows on its own
// (writing labels of its own half only); planes cut by the split are rejoined by the coplanar
// merge that follows. The result does not depend on thread timing.
void GrowInParallel(size_t min_voxels, int num_threads, GrowState* state,
                    std::vector<PlaneAccumulator>* fits) {
  const VoxelCloud& voxels = state->voxels;
  if (num_threads < 2 || voxels.size() < 100000) {
    GrowAllRegions(min_voxels, state, fits);
    return;
  }
  GrowState halves[2] = {*state, *state};
  std::vector<PlaneAccumulator> half_fits[2];
  const int split_x = SplitColumn(voxels);
  for (int part = 0; part < 2; ++part) {
    halves[part].part = part;
    halves[part].split_x = split_x;
  }
  std::thread other([&] { GrowAllRegions(min_voxels, &halves[1], &half_fits[1]); });
  GrowAllRegions(min_voxels, &halves[0], &half_fits[0]);
  other.join();
  const int offset = static_cast<int>(half_fits[0].size());
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (state->labels[i] != kUnlabelled && !halves[0].InPart(static_cast<int>(i))) {
      state->labels[i] += offset;
    }
  }
  *fits = std::move(half_fits[0]);
  fits->insert(fits->end(), half_fits[1].begin(), half_fits[1].end());
}

}  // namespace

std::vector<PlaneRegion> SegmentPlanes(const LineExtractionOptions& options,
                                       const VoxelCloud& voxels, int num_threads) {
  std::vector<int> labels(voxels.size(), kUnlabelled);
  GrowState state{options, voxels, labels};
  const double voxel_area = voxels.voxel_size * voxels.voxel_size;
  const size_t min_voxels =
      std::max<size_t>(10, static_cast<size_t>(0.25 * options.min_plane_area_m2 / voxel_area));
  std::vector<PlaneAccumulator> fits;
  GrowInParallel(min_voxels, num_threads, &state, &fits);
  std::vector<PlaneRegion> grown(fits.size());
  for (size_t i = 0; i < fits.size(); ++i) SetPlane(fits[i], &grown[i]);
  // Merge coplanar regions before absorbing, so that absorption sees the merged planes.
  std::vector<double> sizes(fits.size());
  for (size_t i = 0; i < fits.size(); ++i) sizes[i] = fits[i].count;
  const std::vector<int> group = CoplanarGroups(options, grown, sizes);
  std::vector<int> merged_id(fits.size(), -1);
  std::vector<PlaneAccumulator> merged_fits;
  for (size_t i = 0; i < fits.size(); ++i) {
    const int root = group[i];
    if (merged_id[root] < 0) {
      merged_id[root] = static_cast<int>(merged_fits.size());
      merged_fits.push_back(fits[root]);
    }
  }
  for (size_t i = 0; i < fits.size(); ++i) {
    if (group[i] != static_cast<int>(i)) merged_fits[merged_id[group[i]]].Add(fits[i]);
  }
  std::vector<PlaneRegion> planes(merged_fits.size());
  for (size_t i = 0; i < merged_fits.size(); ++i) SetPlane(merged_fits[i], &planes[i]);
  for (int& label : state.labels) {
    if (label != kUnlabelled) label = merged_id[group[label]];
  }
  std::vector<std::pair<int, int>> shared;
  AbsorbVoxels(options, voxels, planes, &state.labels, &shared);
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (state.labels[i] != kUnlabelled)
      planes[state.labels[i]].voxels.push_back(static_cast<int>(i));
  }
  for (const auto& [voxel, plane] : shared) planes[plane].shared_voxels.push_back(voxel);
  for (PlaneRegion& plane : planes) {
    std::sort(plane.shared_voxels.begin(), plane.shared_voxels.end());
    plane.shared_voxels.erase(std::unique(plane.shared_voxels.begin(), plane.shared_voxels.end()),
                              plane.shared_voxels.end());
  }
  return planes;
}

}  // namespace lineloc::core::internal
