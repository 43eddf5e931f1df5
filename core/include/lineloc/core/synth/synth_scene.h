#pragma once

// Procedural indoor scenes for rendered synthetic sequences (`lineloc synth`): a triangle-ready
// set of textured rectangles with materials, light sources, scanner stations, the region the
// camera flies through, and the scene's true edges (the line map a perfect extraction would give).
// Map frame: z up, metres. No GL here: the render layer draws the mesh built from this.

#include "lineloc/core/lines.h"
#include "lineloc/core/status.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace lineloc::core {

enum class SynthSceneKind { kOffice, kRoom, kCorridor };
const char* SynthSceneName(SynthSceneKind kind);
Status ParseSynthScene(const std::string& name, SynthSceneKind* kind);
std::vector<SynthSceneKind> AllSynthScenes();

// How a surface looks: a grey albedo with a procedural texture pattern.
enum class SynthPattern {
  kPlain,    // low-amplitude noise only: a nearly textureless wall
  kPlaster,  // fine noise with blotches
  kCarpet,   // strong fine grain
  kWood,     // streaks along u
  kPoster,   // random blocks and stripes of high contrast (non-map lines)
  kShelf,    // rows of books: vertical strokes in horizontal bands (non-map lines)
  kTiles,    // square tiles with dark grout (non-map lines)
};
const char* SynthPatternName(SynthPattern pattern);

struct SynthMaterial {
  SynthPattern pattern = SynthPattern::kPlain;
  double albedo = 0.6;           // mean reflectance in [0, 1]
  double contrast = 0.1;         // amplitude of the pattern around the albedo
  double metres_per_tile = 1.0;  // the texture repeats every this many metres
  std::uint32_t seed = 1;        // the pattern's random seed
};

// A rectangle origin + s * u + t * v, s, t in [0, 1]; its normal is u x v normalised (both sides
// are lit and hit by the scanner).
struct SynthQuad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  int material = 0;
  bool in_scan = true;  // false: seen by the camera only (posters, the sky behind a window)
  bool stretch_texture = false;  // true: the texture covers the quad once (posters)

  Eigen::Vector3d Normal() const { return u.cross(v).normalized(); }
};

// The camera's flight region: an ellipse around `centre` at `height_m`, heading mode.
struct SynthFlightPlan {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector2d radii_m = {1.0, 1.0};  // semi-axes along x and y
  double height_m = 1.4;
  double speed_m_s = 0.6;
  bool along_x = false;  // true: back and forth along x (a corridor) instead of an ellipse
};

struct SynthScene {
  SynthSceneKind kind = SynthSceneKind::kOffice;
  std::vector<SynthMaterial> materials;
  std::vector<SynthQuad> quads;
  std::vector<Eigen::Vector3d> lights;  // point lights, map frame
  std::vector<Eigen::Vector3d> scanner_stations;
  SynthFlightPlan flight;
  LineMap true_edges;  // creases and opening borders of the geometry (not texture edges)
  Eigen::Vector3f sky_grey = {0.9f, 0.9f, 0.9f};
};

// The scene of `kind`, deterministic for `seed` (clutter positions, textures, posters).
SynthScene MakeSynthScene(SynthSceneKind kind, std::uint32_t seed);

// A square grey texture of the material, size x size, values 0-255 (tiles seamlessly).
std::vector<std::uint8_t> MakeMaterialTexture(const SynthMaterial& material, int size);

}  // namespace lineloc::core
