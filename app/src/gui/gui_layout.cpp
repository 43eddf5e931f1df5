#include "lineloc/app/gui/gui_layout.h"

#include <algorithm>
#include <cmath>

namespace lineloc::app::gui {

GuiLayout ComputeLayout(float width, float height, const LayoutRatios& ratios, float line_height,
                        float min_side_w) {
  GuiLayout l;
  const float status_h = std::max(32.0f, line_height + 8.0f);  // ImGui's minimum window size
  const float timeline_h = std::clamp(0.11f * height, 3.0f * line_height, 140.0f);
  const float top_h = std::max(1.0f, height - status_h - timeline_h);
  l.status = {0, height - status_h, width, status_h};
  l.timeline = {0, top_h, width, timeline_h};
  // Side panel: the ratio, but never under min_side_w (at least 320) units or over what leaves
  // 200 for the views.
  const float min_w = std::max(320.0f, min_side_w);
  const float max_w = std::max(320.0f, width - 200.0f - kSplitterPx);
  const float side_w =
      std::clamp(std::clamp(ratios.side, 0.1f, 0.9f) * width, std::min(min_w, max_w), max_w);
  l.side = {0, 0, std::min(side_w, width), top_h};
  const float views_x = l.side.right() + kSplitterPx;
  const float views_w = std::max(1.0f, width - views_x);
  l.vertical_splitter = {l.side.right(), 0, kSplitterPx, top_h};
  const float column_h = std::max(1.0f, top_h - kSplitterPx);
  const float image_h = std::clamp(std::clamp(ratios.image, 0.1f, 0.9f) * column_h, 120.0f,
                                   std::max(120.0f, column_h - 120.0f));
  l.image = {views_x, 0, views_w, std::min(image_h, column_h)};
  l.horizontal_splitter = {views_x, l.image.bottom(), views_w, kSplitterPx};
  const float map_y = l.image.bottom() + kSplitterPx;
  l.map = {views_x, map_y, views_w, std::max(1.0f, top_h - map_y)};
  // Whole screen units, so the tiles meet without sub-pixel gaps (ImGui rounds windows).
  for (Rect* r : {&l.side, &l.image, &l.map, &l.timeline, &l.status, &l.vertical_splitter,
                  &l.horizontal_splitter}) {
    const float x1 = std::round(r->right()), y1 = std::round(r->bottom());
    r->x = std::round(r->x);
    r->y = std::round(r->y);
    r->w = x1 - r->x;
    r->h = y1 - r->y;
  }
  return l;
}

}  // namespace lineloc::app::gui
