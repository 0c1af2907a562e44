#pragma once
// A float image, row-major, top row first, channels interleaved, values nominally in [0, 1].
#include <cstdint>
#include <filesystem>
#include <vector>

#include "cine/result.h"

namespace cine {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // (height x width x channels)

  Image() = default;
  Image(int w, int h, int c, float fill = 0.f) : width(w), height(h), channels(c), pixels(size_t(w) * h * c, fill) {}
  float& at(int x, int y, int c) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
  bool empty() const { return pixels.empty(); }
};

// Reads PNG or JPEG (8 or 16 bit) into [0,1] floats, keeping the file's channel count (1..4).
Result<Image> read_image(const std::filesystem::path& path);
// Writes an 8-bit PNG (values clamped to [0,1] and rounded), atomically: a failed write leaves any
// existing file of that name untouched. 1, 3 or 4 channels.
Status write_png(const std::filesystem::path& path, const Image& image);
// 8-bit quantisation as PNG writing does it (clamp, round half up).
std::vector<uint8_t> to_rgb8(const Image& image);
// Box-filter downscale by an integer factor (width and height divided, remainder dropped).
Image downscale(const Image& image, int factor);
// PSNR in dB between two images of the same shape over all channels (peak 1.0); +inf if equal.
double psnr(const Image& a, const Image& b);

}  // namespace cine
