#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lineloc::render {

// An 8-bit image, row-major, row 0 at the top, channels interleaved (1 grey, 3 RGB, 4 RGBA).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  const std::uint8_t* At(int x, int y) const {
    return pixels.data() + (static_cast<size_t>(y) * width + x) * channels;
  }
};

// The PNG file bytes of an image (stb_image_write); false with a message. The app writes them
// with core::WriteFileAtomic (app/include/lineloc/app/png_output.h), never in place.
[[nodiscard]] bool EncodePng(const Image& image, std::string* bytes, std::string* error);
// Image files through stb_image_write / stb_image; false with a message naming the file.
// WritePng writes in place: for tests and their diff images only.
[[nodiscard]] bool WritePng(const std::filesystem::path& path, const Image& image,
                            std::string* error);
// Reads PNG, JPEG, BMP, PGM... (stb_image), keeping the file's channels.
[[nodiscard]] bool ReadImageFile(const std::filesystem::path& path, Image* image,
                                 std::string* error);

// RGB comparison of two images of equal size: per pixel, the largest channel difference.
struct ImageDifference {
  bool same_size = false;
  double mean_abs = 0.0;       // mean over pixels and RGB channels, 0-255
  int max_abs = 0;             // largest channel difference, 0-255
  double fraction_over = 0.0;  // fraction of pixels whose difference exceeds `threshold`
  Image diff;                  // RGB: |a - b| scaled x4, for looking at failures
};
ImageDifference CompareRgb(const Image& a, const Image& b, int threshold);

}  // namespace lineloc::render
