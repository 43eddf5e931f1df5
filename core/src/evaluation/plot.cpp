// Evaluation plot with OpenCV drawing: top-down trajectory coloured by error, errors over time.
#include "lineloc/core/evaluation/evaluation.h"
#include "lineloc/core/io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::core {
namespace {

const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kReference(150, 150, 150);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string Number(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

// A "nice" tick step (1, 2 or 5 x 10^k) giving about `target` ticks over `span`.
double NiceStep(double span, int target) {
  const double raw = std::max(span, 1e-9) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// Multiples of `step` in [lo, hi] (within `slack`), at most 64 of them; none when the values are
// not finite or the step is too small to move them (a 1e300 coordinate: x + step == x).
std::vector<double> Ticks(double lo, double hi, double step, double slack = 1e-9) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step) || !(step > 0)) {
    return ticks;
  }
  const double first = std::ceil(lo / step), last = std::floor((hi + slack) / step);
  if (!std::isfinite(first) || !std::isfinite(last) || last - first > 64) return ticks;
  for (double k = first; k <= last; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

const char* TickFormat(double step) {
  return step >= 1 ? "%.0f" : step >= 0.1 ? "%.1f" : step >= 0.01 ? "%.2f" : "%.3f";
}

void PutCentered(cv::Mat* image, const std::string& text, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::putText(*image, text, center - cv::Point(size.width / 2, -size.height / 2), kFont, scale,
              kInk, 1, cv::LINE_AA);
}

// Text rotated by 90 degrees (reading bottom to top), centred on `center`.
void PutVertical(cv::Mat* image, const std::string& text, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat label(size.height + baseline + 4, size.width + 4, CV_8UC3, cv::Scalar::all(255));
  cv::putText(label, text, cv::Point(2, size.height + 2), kFont, scale, kInk, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(center.x - rotated.cols / 2, center.y - rotated.rows / 2, rotated.cols,
                        rotated.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, image->cols, image->rows);
  rotated(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height))
      .copyTo((*image)(clipped));
}

// A data rectangle mapped into a pixel rectangle, with ticks, grid and labels.
struct Axes {
  cv::Rect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

  cv::Point2f ToPixel(double x, double y) const {
    return {static_cast<float>(area.x + (x - x0) / (x1 - x0) * area.width),
            static_cast<float>(area.y + area.height - (y - y0) / (y1 - y0) * area.height)};
  }

  void Draw(cv::Mat* image, const std::string& x_label, const std::string& y_label) const {
    const double sx = NiceStep(x1 - x0, 8), sy = NiceStep(y1 - y0, 6);
    for (const double x : Ticks(x0, x1, sx)) {
      const cv::Point2f p = ToPixel(x, y0);
      cv::line(*image, {int(p.x), area.y}, {int(p.x), area.y + area.height}, kGrid, 1);
      cv::line(*image, {int(p.x), area.y + area.height}, {int(p.x), area.y + area.height + 5}, kInk,
               1);
      PutCentered(image, Number(TickFormat(sx), std::abs(x) < 1e-12 ? 0.0 : x),
                  {int(p.x), area.y + area.height + 18}, 0.42);
    }
    for (const double y : Ticks(y0, y1, sy)) {
      const cv::Point2f p = ToPixel(x0, y);
      cv::line(*image, {area.x, int(p.y)}, {area.x + area.width, int(p.y)}, kGrid, 1);
      cv::line(*image, {area.x - 5, int(p.y)}, {area.x, int(p.y)}, kInk, 1);
      const std::string text = Number(TickFormat(sy), std::abs(y) < 1e-12 ? 0.0 : y);
      int baseline = 0;
      const cv::Size size = cv::getTextSize(text, kFont, 0.42, 1, &baseline);
      cv::putText(*image, text, {area.x - 8 - size.width, int(p.y) + size.height / 2}, kFont, 0.42,
                  kInk, 1, cv::LINE_AA);
    }
    cv::rectangle(*image, area, kInk, 1);
    PutCentered(image, x_label, {area.x + area.width / 2, area.y + area.height + 42}, 0.5);
    PutVertical(image, y_label, {area.x - 58, area.y + area.height / 2}, 0.5);
  }
};

cv::Scalar ErrorColour(double error, double max_error) {
  const int level =
      static_cast<int>(std::clamp(error / std::max(max_error, 1e-12), 0.0, 1.0) * 255);
  cv::Mat grey(1, 1, CV_8UC1, cv::Scalar(level)), colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  const cv::Vec3b c = colour.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

void DrawColourBar(cv::Mat* image, cv::Rect bar, double max_error) {
  for (int row = 0; row < bar.height; ++row) {
    const double e = max_error * (1.0 - static_cast<double>(row) / (bar.height - 1));
    cv::line(*image, {bar.x, bar.y + row}, {bar.x + bar.width, bar.y + row},
             ErrorColour(e, max_error));
  }
  cv::rectangle(*image, bar, kInk, 1);
  const double step = NiceStep(max_error, 5);
  for (const double e : Ticks(0.0, max_error, step, 1e-12)) {
    const int y = bar.y + static_cast<int>((1.0 - e / max_error) * (bar.height - 1));
    cv::line(*image, {bar.x + bar.width, y}, {bar.x + bar.width + 4, y}, kInk, 1);
    cv::putText(*image, Number(TickFormat(step), e), {bar.x + bar.width + 7, y + 5}, kFont, 0.42,
                kInk, 1, cv::LINE_AA);
  }
  PutVertical(image, "translation error (m)", {bar.x + bar.width + 62, bar.y + bar.height / 2},
              0.5);
}

void DrawTopDown(cv::Mat* image, cv::Rect area, const EvaluationResult& r) {
  Eigen::AlignedBox2d box;
  for (const auto* positions : {&r.reference_positions, &r.estimate_positions}) {
    for (const Eigen::Vector3d& p : *positions) box.extend(p.head<2>());
  }
  const double span = std::max(box.sizes().maxCoeff(), 1e-3) * 1.08;
  const Eigen::Vector2d c = box.center();
  Axes axes{area, c.x() - span / 2, c.x() + span / 2, c.y() - span / 2, c.y() + span / 2};
  axes.Draw(image, "x (m)", "y (m)");
  const double max_error = std::max(r.ate_translation_m.max, 1e-9);
  for (size_t i = 1; i < r.reference_positions.size(); ++i) {
    const auto& a = r.reference_positions[i - 1];
    const auto& b = r.reference_positions[i];
    cv::line(*image, axes.ToPixel(a.x(), a.y()), axes.ToPixel(b.x(), b.y()), kReference, 2,
             cv::LINE_AA);
  }
  for (size_t i = 1; i < r.estimate_positions.size(); ++i) {
    const auto& a = r.estimate_positions[i - 1];
    const auto& b = r.estimate_positions[i];
    cv::line(*image, axes.ToPixel(a.x(), a.y()), axes.ToPixel(b.x(), b.y()),
             ErrorColour(r.translation_errors_m[i], max_error), 2, cv::LINE_AA);
  }
  const auto& start = r.reference_positions.front();
  cv::circle(*image, axes.ToPixel(start.x(), start.y()), 6, kInk, 2, cv::LINE_AA);
  cv::line(*image, {area.x + 12, area.y + 16}, {area.x + 42, area.y + 16}, kReference, 2,
           cv::LINE_AA);
  cv::putText(*image, "ground truth", {area.x + 48, area.y + 21}, kFont, 0.45, kInk, 1,
              cv::LINE_AA);
  cv::line(*image, {area.x + 12, area.y + 36}, {area.x + 42, area.y + 36}, ErrorColour(0.8, 1), 2,
           cv::LINE_AA);
  cv::putText(*image, "estimate (colour = error)", {area.x + 48, area.y + 41}, kFont, 0.45, kInk, 1,
              cv::LINE_AA);
  cv::circle(*image, {area.x + 27, area.y + 56}, 6, kInk, 2, cv::LINE_AA);
  cv::putText(*image, "start", {area.x + 48, area.y + 61}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  DrawColourBar(image, {area.x + area.width + 14, area.y, 18, area.height}, max_error);
}

void DrawSeries(cv::Mat* image, cv::Rect area, const std::vector<double>& t,
                const std::vector<double>& values, double rmse, const std::string& y_label,
                cv::Scalar colour) {
  const double max_value = *std::max_element(values.begin(), values.end());
  Axes axes{area, 0.0, std::max(t.back() - t.front(), 1e-3), 0.0, std::max(max_value * 1.1, 1e-6)};
  axes.Draw(image, "time since the first matched pose (s)", y_label);
  for (size_t i = 1; i < values.size(); ++i) {
    cv::line(*image, axes.ToPixel(t[i - 1] - t.front(), values[i - 1]),
             axes.ToPixel(t[i] - t.front(), values[i]), colour, 1, cv::LINE_AA);
  }
  const cv::Point2f r0 = axes.ToPixel(0, rmse), r1 = axes.ToPixel(axes.x1, rmse);
  cv::line(*image, r0, r1, cv::Scalar(60, 60, 220), 1, cv::LINE_AA);
  cv::putText(*image, "rmse " + Number(rmse < 1 ? "%.4f" : "%.2f", rmse),
              {int(r1.x) - 110, int(r1.y) - 6}, kFont, 0.42, cv::Scalar(60, 60, 220), 1,
              cv::LINE_AA);
}

}  // namespace

Status WriteEvaluationPlot(const std::filesystem::path& png_path, const EvaluationResult& r,
                           const std::string& title) {
  if (r.translation_errors_m.size() < 2) {
    return Status::InvalidArgument("plot: needs at least 2 matched poses");
  }
  cv::Mat image(860, 1600, CV_8UC3, cv::Scalar::all(255));
  cv::putText(image, title, {20, 30}, kFont, 0.65, kInk, 1, cv::LINE_AA);
  std::string subtitle = std::string("alignment ") + AlignmentModeName(r.alignment) +
                         Number(", ATE rmse %.4f m", r.ate_translation_m.rmse) +
                         Number(", max %.4f m", r.ate_translation_m.max) +
                         Number(", rotation rmse %.3f deg", r.ate_rotation_deg.rmse) + ", " +
                         std::to_string(r.matched_poses) + " poses";
  if (r.frame_check.mismatch) subtitle += "   FRAME MISMATCH: see the warnings";
  cv::putText(image, subtitle, {20, 58}, kFont, 0.5,
              r.frame_check.mismatch ? cv::Scalar(0, 0, 200) : kInk, 1, cv::LINE_AA);
  DrawTopDown(&image, {90, 90, 680, 680}, r);
  DrawSeries(&image, {1000, 90, 570, 300}, r.times_s, r.translation_errors_m,
             r.ate_translation_m.rmse, "translation error (m)", cv::Scalar(180, 90, 20));
  DrawSeries(&image, {1000, 480, 570, 300}, r.times_s, r.rotation_errors_deg,
             r.ate_rotation_deg.rmse, "rotation error (deg)", cv::Scalar(40, 140, 40));
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png)) {
      return Status::Internal(png_path.string() + ": cannot encode the PNG plot");
    }
  } catch (const cv::Exception& e) {
    return Status::Internal(png_path.string() + ": cannot encode the PNG plot: " + e.what());
  }
  return WriteFileAtomic(png_path, std::string(png.begin(), png.end()));
}

}  // namespace lineloc::core
