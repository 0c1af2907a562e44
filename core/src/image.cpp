#include "cine/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <cstdint>
#include <limits>
#include <string>

#include "cine/assert.h"
#include "cine/atomic_file.h"
#include "cine/escape.h"

namespace cine {

namespace {

// stb's decoded samples (8 or 16 bit, w x h x c) as floats in [0, 1]; frees them.
template <class Sample>
Result<Image> take_decoded(Sample* data, const std::string& path, int w, int h, int c, float max_sample) {
  if (!data) return fail(path, ": cannot decode image: ", stbi_failure_reason());
  Image img(w, h, c);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(data[i]) / max_sample;
  stbi_image_free(data);
  return img;
}

// How many decoded bytes an image file can hold at most: deflate (PNG) expands at most ~1032:1,
// JPEG needs a couple of bits per 8x8 block even with 4:2:0 subsampling (< 600:1), and stb's other
// formats' run-length codes expand less. A header promising more is corrupt or hostile.
constexpr uint64_t kMaxExpansion = 1100;
constexpr uint64_t kSmallFileAllowance = uint64_t(1) << 20;  // tiny files with plain headers
constexpr uint64_t kMaxPixels = uint64_t(1) << 28;           // 16k x 16k; the float image is 4 B/sample

// The decoded size a header claims must be one the file can hold.
Status check_decoded_size(const std::string& path, uint64_t w, uint64_t h, uint64_t c, uint64_t bytes_per_sample,
                          uint64_t file_bytes) {
  const uint64_t pixels = w * h;  // each below 2^32: no overflow
  const uint64_t decoded = pixels > kMaxPixels ? 0 : pixels * c * bytes_per_sample;
  const uint64_t can_hold = file_bytes * kMaxExpansion + kSmallFileAllowance;
  if (w == 0 || h == 0 || c == 0 || pixels > kMaxPixels || decoded > can_hold)
    return fail(path, ": image header says ", w, " x ", h, " pixels x ", c, " channels, more than a ", file_bytes,
                "-byte file can hold (at most ", can_hold, " decoded bytes) or than ", kMaxPixels, " pixels; the file is corrupt");
  return ok_status();
}

// PNG: every chunk up to IEND must fit in the file. stb sizes its IDAT buffer from the chunk
// lengths before reading the data, so a chunk claiming 600 MB in a 200-byte file made it allocate
// 600 MB (found by tests/fuzz, fuzz_image). stb walks the chunks the same way, so what passes here
// is what stb reads.
Status check_png_chunks(const std::string& path, uint64_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  unsigned char sig[8] = {};
  if (!in.read(reinterpret_cast<char*>(sig), 8) || std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8) != 0) return ok_status();
  uint64_t at = 8;
  while (at + 8 <= file_bytes) {
    unsigned char head[8];
    in.seekg(std::streamoff(at));
    if (!in.read(reinterpret_cast<char*>(head), 8)) break;
    const uint64_t length = uint64_t(head[0]) << 24 | uint64_t(head[1]) << 16 | uint64_t(head[2]) << 8 | head[3];
    const std::string type(reinterpret_cast<const char*>(head + 4), 4);
    if (at + 12 + length > file_bytes)
      return fail(path, ": byte ", at, ": PNG chunk '", escaped(type), "' claims ", length, " bytes but the file ends ",
                  file_bytes - at - 8, " bytes later (truncated or corrupt)");
    if (type == "IHDR" && length >= 13) {  // width, height (big-endian), bit depth, colour type
      unsigned char ihdr[10];
      if (!in.read(reinterpret_cast<char*>(ihdr), 10)) break;
      auto be32 = [&](int o) { return uint64_t(ihdr[o]) << 24 | uint64_t(ihdr[o + 1]) << 16 | uint64_t(ihdr[o + 2]) << 8 | ihdr[o + 3]; };
      const uint64_t channels = ihdr[9] == 0 ? 1 : ihdr[9] == 2 ? 3 : ihdr[9] == 3 ? 3 : ihdr[9] == 4 ? 2 : 4;
      if (Status s = check_decoded_size(path, be32(0), be32(4), channels, ihdr[8] == 16 ? 2 : 1, file_bytes); !s) return s;
    }
    if (type == "IEND") break;
    at += 12 + length;
  }
  return ok_status();
}

// Refuses, from the header alone and before stb allocates, an image that cannot be what it claims.
Status check_image_header(const std::string& path) {
  std::error_code ec;
  const uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) return fail(path, ": cannot read the file size: ", ec.message());
  if (Status s = check_png_chunks(path, file_bytes); !s) return s;
  int w = 0, h = 0, c = 0;
  if (!stbi_info(path.c_str(), &w, &h, &c)) return fail(path, ": cannot decode image: ", stbi_failure_reason());
  if (w <= 0 || h <= 0 || c <= 0) return fail(path, ": image header says ", w, " x ", h, " pixels x ", c, " channels");
  return check_decoded_size(path, uint64_t(w), uint64_t(h), uint64_t(c), stbi_is_16_bit(path.c_str()) ? 2 : 1, file_bytes);
}

}  // namespace

Result<Image> read_image(const std::filesystem::path& path) {
  int w = 0, h = 0, c = 0;
  const std::string p = path.string();
  if (!std::filesystem::exists(path)) return fail(p, ": image file does not exist");
  if (Status s = check_image_header(p); !s) return s.error();
  if (stbi_is_16_bit(p.c_str())) {
    stbi_us* data = stbi_load_16(p.c_str(), &w, &h, &c, 0);
    return take_decoded(data, p, w, h, c, 65535.f);
  }
  stbi_uc* data = stbi_load(p.c_str(), &w, &h, &c, 0);
  return take_decoded(data, p, w, h, c, 255.f);
}

std::vector<uint8_t> to_rgb8(const Image& image) {
  std::vector<uint8_t> out(image.pixels.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const float v = std::clamp(image.pixels[i], 0.f, 1.f);
    out[i] = uint8_t(std::lround(v * 255.f));
  }
  return out;
}

Status write_png(const std::filesystem::path& path, const Image& image) {
  if (image.empty() || (image.channels != 1 && image.channels != 3 && image.channels != 4))
    return fail(path.string(), ": cannot write an image of ", image.channels, " channels as PNG");
  const std::vector<uint8_t> bytes = to_rgb8(image);
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    auto sink = [](void* ctx, void* data, int size) {
      static_cast<std::ostream*>(ctx)->write(static_cast<const char*>(data), size);
    };
    if (!stbi_write_png_to_func(sink, &out, image.width, image.height, image.channels, bytes.data(),
                                image.width * image.channels))
      return fail(path.string(), ": PNG encoding failed");
    return ok_status();
  });
}

Image downscale(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out(image.width / factor, image.height / factor, image.channels);
  const float inv = 1.f / float(factor * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < image.channels; ++c) {
        float sum = 0.f;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx) sum += image.at(x * factor + dx, y * factor + dy, c);
        out.at(x, y, c) = sum * inv;
      }
  return out;
}

double psnr(const Image& a, const Image& b) {
  CINE_ASSERT(a.width == b.width && a.height == b.height && a.channels == b.channels);
  double se = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = double(a.pixels[i]) - double(b.pixels[i]);
    se += d * d;
  }
  if (se == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(double(a.pixels.size()) / se);
}

}  // namespace cine
