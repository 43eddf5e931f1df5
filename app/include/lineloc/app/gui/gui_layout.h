#pragma once

// The GUI's layout: a pure function of the display size (ImGui screen units) and two splitter
// ratios, recomputed every frame, so any window or framebuffer size (HiDPI) tiles the screen:
//
//   +-------+-------------------+
//   | side  |  image view       |
//   | panel |-------------------|   the gaps between the tiles are the splitters
//   |       |  map view         |
//   +-------+-------------------+
//   | timeline strip            |
//   | status bar                |
//   +---------------------------+

namespace lineloc::app::gui {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  float right() const { return x + w; }
  float bottom() const { return y + h; }
  bool Contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
  bool operator==(const Rect&) const = default;
};

// What the user can drag; saved in sessions.
struct LayoutRatios {
  float side = 0.27f;   // side panel width / display width
  float image = 0.58f;  // image view height / (image + map) height
  bool operator==(const LayoutRatios&) const = default;
};

struct GuiLayout {
  Rect side, image, map, timeline, status;
  Rect vertical_splitter;    // between the side panel and the views
  Rect horizontal_splitter;  // between the image and the map view
};

inline constexpr float kSplitterPx = 6.0f;

// Tiles a display of width x height. Minimum sizes win over the ratios (side panel >= 320, or
// min_side_w when that is larger and the views keep 200; views >= 120 tall); the ratios are
// clamped to [0.1, 0.9]. `line_height` is the UI font's.
GuiLayout ComputeLayout(float width, float height, const LayoutRatios& ratios, float line_height,
                        float min_side_w = 320.0f);

// The side panel's minimum while labelling: the pair table's six columns fit unclipped.
inline constexpr float kLabellingSidePx = 480.0f;

}  // namespace lineloc::app::gui
