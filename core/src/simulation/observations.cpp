// Simulated 2D line observations of one keyframe (protocol A, bench/README.md): visibility by exact
// clipping, observation probability, fragmentation, anisotropic endpoint noise, clutter.
#include "lineloc/core/simulation/simulation.h"

#include "simulation_internal.h"

#include <algorithm>
#include <cmath>

namespace lineloc::core {
namespace internal {

std::mt19937_64 MakeRandom(int seed, RandomStream stream, std::uint64_t index) {
  // SplitMix64 of (seed, stream, index): well-separated seeds for neighbouring frames.
  std::uint64_t z = static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ULL +
                    static_cast<std::uint64_t>(stream) * 0xBF58476D1CE4E5B9ULL + index + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return std::mt19937_64(z ^ (z >> 31));
}

}  // namespace internal

namespace {

class FrameSampler {
 public:
  FrameSampler(const SimulationOptions& options, const Camera& camera, std::mt19937_64* random)
      : o_(options), camera_(camera), random_(*random) {}

  double Uniform(double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random_);
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  double Normal(double sigma) {
    return sigma > 0 ? std::normal_distribution<double>(0.0, sigma)(random_) : 0.0;
  }
  int UniformInt(int a, int b) { return std::uniform_int_distribution<int>(a, b)(random_); }

  // Endpoint noise: sigma_across along the normal, sigma_along along the line, per endpoint;
  // the result is clipped back into the image.
  std::optional<Segment2d> Noisy(const Segment2d& s, double min_length) {
    const Eigen::Vector2d d = s.Direction(), n(-d.y(), d.x());
    Segment2d noisy(s.p1 + Normal(o_.noise_along_px) * d + Normal(o_.noise_across_px) * n,
                    s.p2 + Normal(o_.noise_along_px) * d + Normal(o_.noise_across_px) * n);
    auto clipped = internal::ClipSegment2d(noisy, camera_.width, camera_.height);
    if (!clipped || clipped->Length() < min_length) return std::nullopt;
    return clipped;
  }

  // 2..max_fragments pieces separated by gaps, each with endpoint noise.
  std::vector<Segment2d> Fragments(const Segment2d& s) {
    const int pieces = UniformInt(2, std::max(2, o_.max_fragments));
    std::vector<double> cuts;
    for (int i = 1; i < pieces; ++i) cuts.push_back(Uniform(0.0, s.Length()));
    std::sort(cuts.begin(), cuts.end());
    std::vector<Segment2d> out;
    double start = 0.0;
    const Eigen::Vector2d d = s.Direction();
    for (int i = 0; i <= static_cast<int>(cuts.size()); ++i) {
      const double gap = i < static_cast<int>(cuts.size())
                             ? Uniform(o_.fragment_gap_min_px, o_.fragment_gap_max_px)
                             : 0.0;
      const double end = i < static_cast<int>(cuts.size()) ? cuts[i] - 0.5 * gap : s.Length();
      if (end - start >= o_.min_fragment_length_px) {
        if (auto piece =
                Noisy(Segment2d(s.p1 + start * d, s.p1 + end * d), o_.min_fragment_length_px)) {
          out.push_back(*piece);
        }
      }
      start = end + gap;
    }
    return out;
  }

  // A near-parallel copy of `s`: part of it, offset along the normal and slightly tilted.
  std::optional<Segment2d> ParallelCopy(const Segment2d& s) {
    const double f = Uniform(0.5, 1.0), t0 = Uniform(0.0, 1.0 - f);
    const Eigen::Vector2d d = s.p2 - s.p1;
    const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()).normalized();
    const double offset =
        Uniform(o_.parallel_offset_min_px, o_.parallel_offset_max_px) * (Chance(0.5) ? 1.0 : -1.0);
    const Eigen::Vector2d a = s.p1 + t0 * d + offset * n, b = s.p1 + (t0 + f) * d + offset * n;
    const double angle = Uniform(-o_.parallel_angle_max_deg, o_.parallel_angle_max_deg) * kDegToRad;
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const Eigen::Rotation2Dd r(angle);
    return Noisy(Segment2d(mid + r * (a - mid), mid + r * (b - mid)), o_.min_length_px);
  }

  std::optional<Segment2d> RandomSegment() {
    const Eigen::Vector2d mid(Uniform(0, camera_.width), Uniform(0, camera_.height));
    const double angle = Uniform(0.0, M_PI);
    const double half = 0.5 * Uniform(o_.random_length_min_px, o_.random_length_max_px);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    auto s = internal::ClipSegment2d(Segment2d(mid - half * d, mid + half * d), camera_.width,
                                     camera_.height);
    if (!s || s->Length() < o_.min_length_px) return std::nullopt;
    return s;
  }

  std::mt19937_64& random() { return random_; }

 private:
  const SimulationOptions& o_;
  const Camera& camera_;
  std::mt19937_64& random_;
};

// floor(x) plus one with probability frac(x): the expected count is exactly x.
int StochasticRound(double x, FrameSampler* sampler) {
  const double base = std::floor(x);
  return static_cast<int>(base) + (sampler->Chance(x - base) ? 1 : 0);
}

void AddClutter(const std::vector<VisibleLine>& observed, int true_segments,
                const SimulationOptions& o, FrameSampler* sampler, SimulatedFrame* frame) {
  const int count = StochasticRound(o.clutter_ratio * true_segments, sampler);
  for (int k = 0; k < count; ++k) {
    const bool parallel = !observed.empty() && sampler->Chance(o.clutter_parallel_fraction);
    for (int attempt = 0; attempt < 10; ++attempt) {  // retry copies that leave the image
      SimulatedObservation obs;
      std::optional<Segment2d> s;
      if (parallel) {
        const VisibleLine& parent = observed[sampler->UniformInt(0, int(observed.size()) - 1)];
        s = sampler->ParallelCopy(parent.projected);
        obs.kind = ObservationKind::kParallelClutter;
        obs.map_id = parent.map_id;
      } else {
        s = sampler->RandomSegment();
        obs.kind = ObservationKind::kRandomClutter;
      }
      if (!s) continue;
      obs.segment = *s;
      frame->observations.push_back(obs);
      break;
    }
  }
}

}  // namespace

VisibilityOptions SimulationVisibility(const SimulationOptions& options) {
  VisibilityOptions visibility;
  visibility.near_plane_m = options.near_plane_m;
  visibility.image_margin_px = 0.0;
  visibility.min_projected_length_px = options.min_length_px;
  visibility.fixed_step_clipping = false;
  return visibility;
}

const char* ObservationKindName(ObservationKind kind) {
  switch (kind) {
    case ObservationKind::kLine:
      return "line";
    case ObservationKind::kFragment:
      return "fragment";
    case ObservationKind::kParallelClutter:
      return "parallel";
    case ObservationKind::kRandomClutter:
      return "random";
  }
  return "line";
}

SimulatedFrame SimulateFrame(const LineMap& map, const CameraCalibration& calibration,
                             const Rigid3d& map_from_body, std::int64_t timestamp_ns,
                             int frame_index, const SimulationOptions& o) {
  std::mt19937_64 random = internal::MakeRandom(o.seed, internal::RandomStream::kObservations,
                                                static_cast<std::uint64_t>(frame_index));
  FrameSampler sampler(o, calibration.camera, &random);
  SimulatedFrame frame;
  frame.timestamp_ns = timestamp_ns;
  const Rigid3d cam_from_map = (map_from_body * calibration.body_from_cam).Inverse();
  std::vector<VisibleLine> lines, observed;
  ComputeVisibleLines(map, calibration.camera, cam_from_map, SimulationVisibility(o), &lines);
  for (const VisibleLine& line : lines) {
    if (line.state == VisibleLine::kCulled) continue;
    ++frame.visible_lines;
    if (!sampler.Chance(o.observation_probability)) continue;
    observed.push_back(line);
    if (sampler.Chance(o.fragment_probability)) {
      for (const Segment2d& piece : sampler.Fragments(line.projected)) {
        frame.observations.push_back({piece, ObservationKind::kFragment, line.map_id});
      }
    } else if (auto s = sampler.Noisy(line.projected, o.min_fragment_length_px)) {
      frame.observations.push_back({*s, ObservationKind::kLine, line.map_id});
    }
  }
  frame.observed_lines = static_cast<int>(observed.size());
  AddClutter(observed, static_cast<int>(frame.observations.size()), o, &sampler, &frame);
  std::shuffle(frame.observations.begin(), frame.observations.end(), sampler.random());
  return frame;
}

}  // namespace lineloc::core
