// Procedural grey textures of the synthetic materials. Every texture tiles seamlessly (periodic
// value noise), so walls can repeat it every metres_per_tile.
#include "lineloc/core/synth/synth_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

constexpr struct {
  SynthPattern pattern;
  const char* name;
} kPatternNames[] = {{SynthPattern::kPlain, "plain"},   {SynthPattern::kPlaster, "plaster"},
                     {SynthPattern::kCarpet, "carpet"}, {SynthPattern::kWood, "wood"},
                     {SynthPattern::kPoster, "poster"}, {SynthPattern::kShelf, "shelf"},
                     {SynthPattern::kTiles, "tiles"}};

// Periodic value noise: a cells x cells lattice of uniform values in [-1, 1], smoothstep
// interpolation; (x, y) in [0, 1) wraps around.
class PeriodicNoise {
 public:
  PeriodicNoise(int cells, std::mt19937* rng) : cells_(cells), values_(cells * cells) {
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    for (float& v : values_) v = uniform(*rng);
  }
  float At(double x, double y) const {
    const double fx = x * cells_, fy = y * cells_;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const double tx = Smooth(fx - x0), ty = Smooth(fy - y0);
    const float a = Value(x0, y0), b = Value(x0 + 1, y0);
    const float c = Value(x0, y0 + 1), d = Value(x0 + 1, y0 + 1);
    return static_cast<float>((a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty);
  }

 private:
  static double Smooth(double t) { return t * t * (3 - 2 * t); }
  float Value(int x, int y) const {
    x = ((x % cells_) + cells_) % cells_;
    y = ((y % cells_) + cells_) % cells_;
    return values_[y * cells_ + x];
  }
  int cells_;
  std::vector<float> values_;
};

// Sum of octaves from `first_cells` lattice cells, each half the amplitude of the previous.
class Fractal {
 public:
  Fractal(int first_cells, int octaves, std::mt19937* rng) {
    for (int i = 0, cells = first_cells; i < octaves; ++i, cells *= 2)
      layers_.emplace_back(cells, rng);
  }
  float At(double x, double y) const {
    float sum = 0, amplitude = 1, norm = 0;
    for (const PeriodicNoise& layer : layers_) {
      sum += amplitude * layer.At(x, y);
      norm += amplitude;
      amplitude *= 0.5f;
    }
    return sum / norm;
  }

 private:
  std::vector<PeriodicNoise> layers_;
};

// Posters: random rectangles of random grey over a light background, plus lines of "text".
std::vector<float> PosterLayer(int size, std::mt19937* rng) {
  std::vector<float> layer(static_cast<size_t>(size) * size, 0.8f);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto fill = [&](double x0, double y0, double x1, double y1, float value) {
    for (int y = static_cast<int>(y0 * size); y < static_cast<int>(y1 * size); ++y) {
      for (int x = static_cast<int>(x0 * size); x < static_cast<int>(x1 * size); ++x) {
        layer[static_cast<size_t>(y) * size + x] = value;
      }
    }
  };
  fill(0.0, 0.0, 1.0, 1.0, static_cast<float>(0.6 * u01(*rng) - 0.3));
  for (int i = 0; i < 5; ++i) {
    const double x0 = 0.05 + 0.6 * u01(*rng), y0 = 0.05 + 0.6 * u01(*rng);
    fill(x0, y0, std::min(0.95, x0 + 0.1 + 0.4 * u01(*rng)),
         std::min(0.95, y0 + 0.05 + 0.3 * u01(*rng)), static_cast<float>(2 * u01(*rng) - 1));
  }
  for (double y = 0.75; y < 0.93; y += 0.045) fill(0.1, y, 0.1 + 0.8 * u01(*rng), y + 0.015, -0.9f);
  return layer;
}

float ShelfAt(double x, double y, const PeriodicNoise& books) {
  const double row = y * 5.0, in_row = row - std::floor(row);
  if (in_row < 0.08) return 0.6f;  // the board
  if (in_row > 0.9) return -0.9f;  // the shadow above the next board
  // Books: a grey per stroke of random width along x, some shorter than the row.
  const int row_index = static_cast<int>(std::floor(row));
  const float book = books.At(std::floor(x * 48.0) / 48.0 + 0.37 * row_index, 0.13 * row_index);
  const double top = 0.65 + 0.25 * (0.5 + 0.5 * books.At(x * 3.1, 0.7 + row_index * 0.21));
  return in_row > top ? -0.8f : 1.6f * book;
}

}  // namespace

const char* SynthPatternName(SynthPattern pattern) {
  for (const auto& entry : kPatternNames) {
    if (entry.pattern == pattern) return entry.name;
  }
  return "?";
}

std::vector<std::uint8_t> MakeMaterialTexture(const SynthMaterial& material, int size) {
  std::mt19937 rng(material.seed);
  const Fractal fine(16, 4, &rng), coarse(2, 3, &rng);
  const PeriodicNoise grain(128, &rng), books(96, &rng);
  std::vector<float> poster;
  if (material.pattern == SynthPattern::kPoster) poster = PosterLayer(size, &rng);
  std::vector<std::uint8_t> texels(static_cast<size_t>(size) * size);
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const double x = (i + 0.5) / size, y = (j + 0.5) / size;
      float value = 0;
      switch (material.pattern) {
        case SynthPattern::kPlain:
          value = 0.5f * fine.At(x, y);
          break;
        case SynthPattern::kPlaster:
          value = 0.5f * fine.At(x, y) + 0.8f * coarse.At(x, y);
          break;
        case SynthPattern::kCarpet:
          value = 0.7f * grain.At(x, y) + 0.3f * fine.At(x, y);
          break;
        case SynthPattern::kWood:
          value = 0.8f * fine.At(x, y * 4.0 - std::floor(y * 4.0)) + 0.3f * grain.At(x, y);
          break;
        case SynthPattern::kPoster:
          value = poster[static_cast<size_t>(j) * size + i] + 0.1f * fine.At(x, y);
          break;
        case SynthPattern::kShelf:
          value = ShelfAt(x, y, books);
          break;
        case SynthPattern::kTiles: {
          const double gx = x * 4 - std::floor(x * 4), gy = y * 4 - std::floor(y * 4);
          const bool grout = gx < 0.03 || gy < 0.03;
          value = grout ? -1.6f : 0.4f * fine.At(x, y) + 0.4f * coarse.At(x * 4, y * 4);
          break;
        }
      }
      const double grey = material.albedo * (1.0 + material.contrast * value);
      texels[static_cast<size_t>(j) * size + i] =
          static_cast<std::uint8_t>(std::clamp(grey * 255.0, 0.0, 255.0) + 0.5);
    }
  }
  return texels;
}

}  // namespace lineloc::core
