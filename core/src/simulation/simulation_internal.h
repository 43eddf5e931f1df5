#pragma once

#include "lineloc/core/lines.h"

#include <cstdint>
#include <optional>
#include <random>

namespace lineloc::core::internal {

// Independent random streams: one per purpose and frame, so that changing one noise model does
// not change the others' draws.
enum class RandomStream : std::uint64_t {
  kObservations = 1,
  kPrior = 2,
  kPnp = 3,
  kPriorCorrelated = 4
};
std::mt19937_64 MakeRandom(int seed, RandomStream stream, std::uint64_t index);

bool ClipToRectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                     double height, double* t0, double* t1);
std::optional<Segment2d> ClipSegment2d(const Segment2d& s, double width, double height);

}  // namespace lineloc::core::internal
