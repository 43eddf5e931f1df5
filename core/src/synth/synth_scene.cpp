#include "lineloc/core/synth/synth_scene.h"

#include "synth_builder.h"

#include <cmath>

namespace lineloc::core {
namespace {

using synth_internal::Opening;
using synth_internal::SceneBuilder;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

constexpr struct {
  SynthSceneKind kind;
  const char* name;
} kSceneNames[] = {{SynthSceneKind::kOffice, "office"},
                   {SynthSceneKind::kRoom, "room"},
                   {SynthSceneKind::kCorridor, "corridor"}};

// Materials every scene uses; index 0 is the dark metal of handles.
struct Palette {
  int metal, plaster, plain, carpet, tiles, ceiling, door, wood, shelf, sky, column;
  std::vector<int> posters, cardboard;
};

Palette MakePalette(SceneBuilder* b) {
  Palette p;
  p.metal = b->Material(SynthPattern::kPlain, 0.12, 0.02, 0.5);
  p.plaster = b->Material(SynthPattern::kPlaster, 0.7, 0.16, 1.5);
  p.plain = b->Material(SynthPattern::kPlain, 0.78, 0.015, 2.0);
  p.carpet = b->Material(SynthPattern::kCarpet, 0.32, 0.2, 0.8);
  p.tiles = b->Material(SynthPattern::kTiles, 0.55, 0.12, 1.2);
  p.ceiling = b->Material(SynthPattern::kPlain, 0.88, 0.02, 2.0);
  p.door = b->Material(SynthPattern::kWood, 0.42, 0.12, 1.0);
  p.wood = b->Material(SynthPattern::kWood, 0.55, 0.15, 0.8);
  p.shelf = b->Material(SynthPattern::kShelf, 0.45, 0.35, 1.0);
  p.sky = b->Material(SynthPattern::kPlain, 1.0, 0.03, 3.0);
  p.column = b->Material(SynthPattern::kPlaster, 0.6, 0.06, 1.0);
  for (int i = 0; i < 4; ++i) p.posters.push_back(b->Material(SynthPattern::kPoster, 0.5, 0.6, 1));
  for (double albedo : {0.5, 0.38, 0.62}) {
    p.cardboard.push_back(b->Material(SynthPattern::kPlaster, albedo, 0.1, 0.6));
  }
  return p;
}

// A bookcase against a wall: a solid body and its front of books (camera only).
void Bookcase(SceneBuilder* b, const Palette& p, const V3& centre_bottom, double yaw,
              const V3& size) {
  b->Box(centre_bottom, size, yaw, p.wood);
  const V3 front_dir(std::cos(yaw), std::sin(yaw), 0.0);  // local +x faces the room
  const V3 right(front_dir.y(), -front_dir.x(), 0.0);     // the poster faces front_dir
  const V3 centre = centre_bottom + front_dir * (0.5 * size.x() + 0.001) + V3(0, 0, size.z() / 2);
  b->Poster(centre - front_dir * 0.003, right, size.y() - 0.04, size.z() - 0.06, p.shelf);
}

// A few boxes near the given spots, random size and yaw; the first may carry a second one.
void Clutter(SceneBuilder* b, const Palette& p, const std::vector<V2>& spots) {
  for (size_t i = 0; i < spots.size(); ++i) {
    const V3 size(b->Uniform(0.35, 0.6), b->Uniform(0.35, 0.6), b->Uniform(0.35, 0.6));
    const double yaw = b->Uniform(-0.6, 0.6);
    const int material = p.cardboard[i % p.cardboard.size()];
    const V3 base(spots[i].x(), spots[i].y(), 0.0);
    b->Box(base, size, yaw, material);
    if (i == 0) {
      b->Box(base + V3(0, 0, size.z()), size * 0.7, yaw + b->Uniform(-0.3, 0.3),
             p.cardboard[(i + 1) % p.cardboard.size()]);
    }
  }
}

void Office(SceneBuilder* b, SynthScene* s) {
  const Palette p = MakePalette(b);
  const double h = 2.8;
  b->FloorAndCeiling({0, 0}, {8, 6}, h, p.carpet, p.ceiling);
  b->Wall({0, 0}, {8, 0}, h, {{1.5, 2.7, 0.9, 2.1, false}, {5.0, 6.2, 0.9, 2.1, false}}, p.plaster,
          p.door, p.sky);
  b->Wall({8, 0}, {8, 6}, h, {}, p.plain, p.door, p.sky);
  b->Wall({8, 6}, {0, 6}, h, {{1.0, 1.9, 0.0, 2.05, true}}, p.plaster, p.door, p.sky);
  b->Wall({0, 6}, {0, 0}, h, {{3.6, 4.5, 0.0, 2.05, true}}, p.plaster, p.door, p.sky);
  b->Box({2.1, 0.4, 0}, {1.4, 0.7, 0.75}, 0.0, p.wood);  // desks
  b->Box({5.6, 0.4, 0}, {1.4, 0.7, 0.75}, 0.0, p.wood);
  b->Box({3.4, 5.6, 0}, {1.6, 0.7, 0.75}, 0.0, p.wood);
  Bookcase(b, p, {0.22, 1.4, 0}, 0.0, {0.4, 0.9, 1.9});
  Bookcase(b, p, {7.78, 4.0, 0}, M_PI, {0.4, 1.0, 1.8});
  b->Box({6.5, 1.3, 0}, {0.25, 0.25, h}, 0.0, p.column);  // occluders
  b->Box({1.5, 4.7, 0}, {0.25, 0.25, h}, 0.0, p.column);
  Clutter(b, p, {{7.4, 1.0}, {0.7, 5.3}, {5.2, 5.4}, {7.3, 5.5}});
  b->Poster({4.5, 6.0, 1.55}, {-1, 0, 0}, 0.8, 1.1, p.posters[0]);
  b->Poster({0.0, 2.6, 1.5}, {0, -1, 0}, 1.6, 1.0, p.posters[1]);
  b->Poster({8.0, 2.0, 1.6}, {0, 1, 0}, 0.6, 0.8, p.posters[2]);
  b->Poster({3.8, 0.0, 1.5}, {1, 0, 0}, 0.7, 0.9, p.posters[3]);
  s->lights = {{2, 1.5, 2.6}, {4, 1.5, 2.6}, {6, 1.5, 2.6},
               {2, 4.5, 2.6}, {4, 4.5, 2.6}, {6, 4.5, 2.6}};
  s->scanner_stations = {{2.6, 3.0, 1.2}, {5.5, 3.3, 1.0}, {4.0, 1.9, 1.5}};
  s->flight.centre = {4.0, 3.0, 0.0};
  s->flight.radii_m = {1.6, 1.0};
  s->flight.height_m = 1.35;
  s->flight.speed_m_s = 0.6;
}

void Room(SceneBuilder* b, SynthScene* s) {
  const Palette p = MakePalette(b);
  const double h = 2.6;
  b->FloorAndCeiling({0, 0}, {5, 4}, h, p.tiles, p.ceiling);
  b->Wall({0, 0}, {5, 0}, h, {{1.8, 3.0, 0.9, 2.0, false}}, p.plaster, p.door, p.sky);
  b->Wall({5, 0}, {5, 4}, h, {}, p.plain, p.door, p.sky);
  b->Wall({5, 4}, {0, 4}, h, {{1.2, 2.1, 0.0, 2.0, true}}, p.plaster, p.door, p.sky);
  b->Wall({0, 4}, {0, 0}, h, {}, p.plaster, p.door, p.sky);
  Bookcase(b, p, {0.22, 2.0, 0}, 0.0, {0.4, 0.9, 1.8});
  b->Box({2.4, 0.4, 0}, {1.2, 0.6, 0.75}, 0.0, p.wood);
  Clutter(b, p, {{4.4, 0.6}, {0.7, 0.6}, {4.3, 3.4}});
  b->Poster({5.0, 2.0, 1.5}, {0, 1, 0}, 0.7, 1.0, p.posters[0]);
  b->Poster({1.2, 4.0, 1.6}, {-1, 0, 0}, 0.6, 0.8, p.posters[1]);
  s->lights = {{1.5, 2.0, 2.4}, {3.5, 2.0, 2.4}};
  s->scanner_stations = {{1.8, 2.2, 1.2}, {3.4, 1.8, 1.0}};
  s->flight.centre = {2.5, 2.0, 0.0};
  s->flight.radii_m = {0.8, 0.5};
  s->flight.height_m = 1.3;
  s->flight.speed_m_s = 0.45;
}

void Corridor(SceneBuilder* b, SynthScene* s) {
  const Palette p = MakePalette(b);
  const double h = 2.6, w = 2.2;
  b->FloorAndCeiling({0, 0}, {14, w}, h, p.tiles, p.ceiling);
  b->Wall({0, 0}, {14, 0}, h,
          {{2.0, 2.9, 0, 2.05, true}, {6.0, 6.9, 0, 2.05, true}, {10.0, 10.9, 0, 2.05, true}},
          p.plaster, p.door, p.sky);
  b->Wall({14, 0}, {14, w}, h, {{0.6, 1.6, 1.0, 2.0, false}}, p.plain, p.door, p.sky);
  b->Wall({14, w}, {0, w}, h, {{3.0, 3.9, 0, 2.05, true}, {8.0, 8.9, 0, 2.05, true}}, p.plaster,
          p.door, p.sky);
  b->Wall({0, w}, {0, 0}, h, {}, p.plain, p.door, p.sky);
  b->Box({4.5, 0.08, 0.15}, {1.0, 0.12, 0.6}, 0.0, p.metal);  // radiators
  b->Box({8.5, w - 0.08, 0.15}, {1.0, 0.12, 0.6}, 0.0, p.metal);
  b->Box({12.5, 0.3, 0}, {1.2, 0.4, 0.45}, 0.0, p.wood);  // a bench
  Clutter(b, p, {{1.0, 1.8}, {13.4, 1.8}});
  b->Poster({4.4, 0.0, 1.5}, {1, 0, 0}, 0.6, 0.8, p.posters[0]);
  b->Poster({8.5, 0.0, 1.5}, {1, 0, 0}, 0.9, 0.7, p.posters[1]);
  b->Poster({6.5, w, 1.5}, {-1, 0, 0}, 0.6, 0.9, p.posters[2]);
  b->Poster({1.5, w, 1.6}, {-1, 0, 0}, 0.8, 1.0, p.posters[3]);
  for (double x = 1.5; x < 14; x += 2.5) s->lights.push_back({x, w / 2, 2.45});
  s->scanner_stations = {{3.0, 1.1, 1.2}, {7.0, 1.0, 1.2}, {11.0, 1.2, 1.2}};
  s->flight.centre = {7.0, 1.1, 0.0};
  s->flight.radii_m = {4.5, 0.15};
  s->flight.height_m = 1.4;
  s->flight.speed_m_s = 0.7;
  s->flight.along_x = true;
}

}  // namespace

const char* SynthSceneName(SynthSceneKind kind) {
  for (const auto& entry : kSceneNames) {
    if (entry.kind == kind) return entry.name;
  }
  return "?";
}

Status ParseSynthScene(const std::string& name, SynthSceneKind* kind) {
  for (const auto& entry : kSceneNames) {
    if (name == entry.name) {
      *kind = entry.kind;
      return Status::Ok();
    }
  }
  return Status::InvalidArgument("unknown scene '" + name +
                                 "'; expected one of office, room, corridor");
}

std::vector<SynthSceneKind> AllSynthScenes() {
  std::vector<SynthSceneKind> kinds;
  for (const auto& entry : kSceneNames) kinds.push_back(entry.kind);
  return kinds;
}

SynthScene MakeSynthScene(SynthSceneKind kind, std::uint32_t seed) {
  SynthScene scene;
  scene.kind = kind;
  SceneBuilder builder(&scene, seed);
  switch (kind) {
    case SynthSceneKind::kOffice:
      Office(&builder, &scene);
      break;
    case SynthSceneKind::kRoom:
      Room(&builder, &scene);
      break;
    case SynthSceneKind::kCorridor:
      Corridor(&builder, &scene);
      break;
  }
  return scene;
}

}  // namespace lineloc::core
