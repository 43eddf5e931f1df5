#include "lineloc/render/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cstdlib>

namespace lineloc::render {

bool EncodePng(const Image& image, std::string* bytes, std::string* error) {
  if (image.empty() || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    if (error) *error = "cannot encode an empty or inconsistent image";
    return false;
  }
  bytes->clear();
  const int ok = stbi_write_png_to_func(
      [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
      },
      bytes, image.width, image.height, image.channels, image.pixels.data(),
      image.width * image.channels);
  if (!ok && error) *error = "cannot encode the PNG";
  return ok != 0;
}

bool WritePng(const std::filesystem::path& path, const Image& image, std::string* error) {
  if (image.empty() || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    if (error) *error = path.string() + ": cannot write an empty or inconsistent image";
    return false;
  }
  if (path.has_parent_path()) {
    std::error_code ignored;
    std::filesystem::create_directories(path.parent_path(), ignored);
  }
  const int ok = stbi_write_png(path.string().c_str(), image.width, image.height, image.channels,
                                image.pixels.data(), image.width * image.channels);
  if (!ok) {
    if (error) *error = path.string() + ": cannot write the PNG file";
    return false;
  }
  return true;
}

bool ReadImageFile(const std::filesystem::path& path, Image* image, std::string* error) {
  int width = 0, height = 0, channels = 0;
  unsigned char* data = stbi_load(path.string().c_str(), &width, &height, &channels, 0);
  if (!data) {
    if (error) *error = path.string() + ": cannot read the image (" + stbi_failure_reason() + ")";
    return false;
  }
  image->width = width;
  image->height = height;
  image->channels = channels;
  image->pixels.assign(data, data + static_cast<size_t>(width) * height * channels);
  stbi_image_free(data);
  return true;
}

namespace {
// RGB of pixel (x, y), grey replicated; alpha ignored.
void Rgb(const Image& image, int x, int y, int rgb[3]) {
  const std::uint8_t* p = image.At(x, y);
  for (int c = 0; c < 3; ++c) rgb[c] = image.channels >= 3 ? p[c] : p[0];
}
}  // namespace

ImageDifference CompareRgb(const Image& a, const Image& b, int threshold) {
  ImageDifference result;
  result.same_size = a.width == b.width && a.height == b.height && !a.empty() && !b.empty();
  if (!result.same_size) return result;
  result.diff = {a.width, a.height, 3, std::vector<std::uint8_t>(a.pixels.size() / a.channels * 3)};
  long long sum = 0;
  int over = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      int pa[3], pb[3], largest = 0;
      Rgb(a, x, y, pa);
      Rgb(b, x, y, pb);
      std::uint8_t* out = result.diff.pixels.data() + (static_cast<size_t>(y) * a.width + x) * 3;
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(pa[c] - pb[c]);
        sum += d;
        largest = std::max(largest, d);
        out[c] = static_cast<std::uint8_t>(std::min(255, 4 * d));
      }
      result.max_abs = std::max(result.max_abs, largest);
      if (largest > threshold) ++over;
    }
  }
  const double pixels = static_cast<double>(a.width) * a.height;
  result.mean_abs = sum / (3.0 * pixels);
  result.fraction_over = over / pixels;
  return result;
}

}  // namespace lineloc::render
