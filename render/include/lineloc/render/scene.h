#pragma once

// Plain draw lists: what the renderer draws, built by the app from core results. Positions are
// in one "world" frame chosen by the caller (lineloc: the map frame, z up), metres; 2D overlays
// are in image pixels (u right, v down, pixel centres at integers).

#include "lineloc/render/image.h"
#include "lineloc/render/view.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace lineloc::render {

struct Rgba {
  std::uint8_t r = 255, g = 255, b = 255, a = 255;
};

// What a pixel of the ID buffer belongs to. Encoded as kind << 28 | part << 26 | index.
enum class PickKind : std::uint8_t {
  kNone = 0,
  kMapLine = 1,
  kTrajectoryPose = 2,
  kPoint = 3,
  kFrustum = 4,
  kOverlaySegment = 5,
  kOverlayPoint = 6,
  kOther = 7,
};
enum class PickPart : std::uint8_t { kBody = 0, kStart = 1, kEnd = 2 };

struct PickId {
  PickKind kind = PickKind::kNone;
  PickPart part = PickPart::kBody;
  std::uint32_t index = 0;  // < 2^26: segment, point or pose index as given by the draw list
};
constexpr std::uint32_t kMaxPickIndex = (1u << 26) - 1;
std::uint32_t EncodePickId(PickKind kind, std::uint32_t index);
PickId DecodePickId(std::uint32_t encoded);

// Thick 3D segments, width in screen pixels (geometry shader).
struct Segments3d {
  std::vector<Eigen::Vector3f> endpoints;  // 2 per segment: start, end
  std::vector<Rgba> colors;                // one per segment; empty: `color`
  Rgba color;
  float width_px = 2.0f;
  PickKind pick = PickKind::kNone;
  std::vector<std::uint32_t> pick_indices;  // one per segment; empty: the segment's index
  bool pick_endpoints = true;  // the ID buffer says which end is within 6 px of the cursor
};

// A point cloud, drawn by a CPU splat of size_px x size_px pixels (1M points stay interactive
// on llvmpipe, where GL_POINTS costs ~0.5 us each).
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgba> colors;  // one per point; empty: `color`
  Rgba color;
  int size_px = 1;
  PickKind pick = PickKind::kPoint;
};

// A trajectory polyline; coloured by a per-pose scalar (e.g. error) through a colour map.
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> scalars;                  // one per point; empty: `color`
  float scalar_min = 0.0f, scalar_max = 0.0f;  // equal: the scalars' own range
  Rgba color;
  float width_px = 2.0f;
  PickKind pick = PickKind::kTrajectoryPose;  // index = the pose at the segment's start
};

// A camera drawn as a pyramid from its centre to the image corners at depth_m.
struct Frustum {
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();  // OpenCV camera axes
  Intrinsics intrinsics;
  float depth_m = 0.3f;
  Rgba color;
  float width_px = 1.5f;
  std::uint32_t pick_index = 0;
};

struct Grid {
  bool visible = true;
  float spacing_m = 1.0f;
  int half_count = 10;  // lines from -half_count to +half_count spacings
  float z_m = 0.0f;
  Rgba color = {90, 90, 100, 255};
  bool axes = true;  // x red, y green, z blue from the origin
  float axes_length_m = 1.0f;
};

// 2D overlays in the pixels of an image of width x height (the camera image when there is one).
struct Overlay2d {
  int width = 0, height = 0;  // 0: the camera image's size
  struct Segment {
    Eigen::Vector2f start, end;
    Rgba color;
    std::uint32_t pick_index = 0;
  };
  struct Point {
    Eigen::Vector2f position;
    Rgba color;
    float size_px = 5.0f;  // side of the square, image pixels
    std::uint32_t pick_index = 0;
  };
  struct Label {
    Eigen::Vector2f position;  // top-left of the text
    std::string text;
    Rgba color;
    float scale = 1.0f;              // 1: glyphs about 7 image pixels tall
    Rgba background = {0, 0, 0, 0};  // alpha 0: none; else an opaque box behind the text
  };
  std::vector<Segment> segments;
  float segment_width_px = 2.0f;  // screen pixels
  std::vector<Point> points;
  std::vector<Label> labels;
};

// A lit, textured triangle mesh in the world frame (e.g. a synthetic indoor scene). Each vertex
// has a position, a normal (either side of a triangle is lit), repeating texture coordinates and
// a texture layer. All textures have one size (one mipmapped 2D array texture).
// Shading, per fragment: albedo * (ambient + sum over lights of power * |n . l| / (1 + 0.15 d^2))
// * exposure, then sRGB-like gamma 1/2.2.
struct TexturedMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<float> layers;            // index into `textures`, one per vertex
  std::vector<std::uint32_t> indices;   // 3 per triangle
  std::vector<Image> textures;          // 1 channel (albedo), all width x height
  std::vector<Eigen::Vector3f> lights;  // point lights, at most kMaxMeshLights
  float light_power = 0.7f;
  float ambient = 0.3f;

  bool empty() const { return indices.empty(); }
};
constexpr int kMaxMeshLights = 8;

struct Scene {
  Rgba background = {28, 30, 36, 255};
  Grid grid;
  std::vector<Segments3d> segments;
  std::vector<PointCloud> clouds;
  std::vector<Polyline> polylines;
  std::vector<Frustum> frustums;
  Image image;        // empty: no camera image; drawn over the whole viewport behind everything
  TexturedMesh mesh;  // depth-tested with the lines and points
  Overlay2d overlay;
};

// Colour of t in [0, 1] (clamped) on a perceptual blue-green-yellow map (viridis).
Rgba ColorMap(float t);

}  // namespace lineloc::render
