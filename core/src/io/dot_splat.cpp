#include "cine/io/dot_splat.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "cine/atomic_file.h"
#include "cine/sh.h"
#include "io/byte_colour.h"

namespace cine {
namespace {

constexpr size_t kRecord = 32;

uint8_t to_byte(double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

}  // namespace

Result<SplatScene> read_dot_splat(const std::filesystem::path& path) {
  static_assert(std::endian::native == std::endian::little, ".splat reader assumes a little-endian host");
  const std::string file = path.string();
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return fail(file, ": cannot open file: ", ec.message());
  if (size % kRecord != 0)
    return fail(file, ": .splat file size ", size, " bytes is not a multiple of the 32-byte record (",
                size / kRecord, " records and ", size % kRecord, " bytes left over): truncated or not a .splat file");
  if (size == 0) return fail(file, ": .splat file is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(file, ": cannot open file");
  const size_t n = size_t(size / kRecord);
  SplatScene scene;
  scene.resize(n, 0);
  std::vector<char> buf(kRecord * 4096);
  for (size_t first = 0; first < n; first += 4096) {
    const size_t count = std::min<size_t>(4096, n - first);
    in.read(buf.data(), std::streamsize(count * kRecord));
    if (size_t(in.gcount()) != count * kRecord)
      return fail(file, ": byte ", first * kRecord + size_t(in.gcount()), ": read failed (file changed while reading?)");
    for (size_t j = 0; j < count; ++j) {
      const size_t i = first + j;
      const char* rec = buf.data() + j * kRecord;
      float f[6];
      std::memcpy(f, rec, sizeof f);
      const unsigned char* b = reinterpret_cast<const unsigned char*>(rec + 24);
      auto where = [&] { return file + ": record " + std::to_string(i) + " (byte " + std::to_string(i * kRecord) + "): "; };
      for (int a = 0; a < 6; ++a)
        if (!std::isfinite(f[a])) return fail(where(), a < 3 ? "position" : "scale", " is not finite");
      for (int a = 0; a < 3; ++a) {
        if (!(f[3 + a] > 0.f)) return fail(where(), "scale ", a, " is ", f[3 + a], ", expected a positive number");
        scene.positions[3 * i + a] = f[a];
        scene.log_scales[3 * i + a] = std::log(f[3 + a]);
        scene.sh[3 * i + a] = io::sh_dc_of_byte(b[a]);
      }
      scene.opacity_logits[i] = io::opacity_logit_of_byte(b[3]);
      double q[4], n2 = 0;
      for (int a = 0; a < 4; ++a) {
        q[a] = (double(b[4 + a]) - 128.0) / 128.0;
        n2 += q[a] * q[a];
      }
      if (n2 == 0) return fail(where(), "rotation quaternion is zero (all four bytes 128)");
      for (int a = 0; a < 4; ++a) scene.rotations[4 * i + a] = float(q[a] / std::sqrt(n2));
    }
  }
  return scene;
}

Status write_dot_splat(const std::filesystem::path& path, const SplatScene& scene) {
  if (!scene.consistent())
    return fail(path.string(), ": cannot write: the scene's arrays do not match its size and SH degree");
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    const int K = scene.sh_per_channel();
    char rec[kRecord];
    for (size_t i = 0; i < scene.size(); ++i) {
      float f[6];
      for (int a = 0; a < 3; ++a) {
        f[a] = scene.positions[3 * i + a];
        f[3 + a] = std::exp(scene.log_scales[3 * i + a]);
      }
      std::memcpy(rec, f, sizeof f);
      unsigned char* b = reinterpret_cast<unsigned char*>(rec + 24);
      const float* sh = scene.sh_of(i);
      for (int c = 0; c < 3; ++c) b[c] = to_byte(std::clamp(0.5 + kShC0Double * sh[c * K], 0.0, 1.0) * 255.0);
      b[3] = to_byte(1.0 / (1.0 + std::exp(-double(scene.opacity_logits[i]))) * 255.0);
      const float* q = &scene.rotations[4 * i];
      const double qn = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
      for (int a = 0; a < 4; ++a) b[4 + a] = to_byte(qn > 0 ? q[a] / qn * 128.0 + 128.0 : (a == 0 ? 255.0 : 128.0));
      out.write(rec, kRecord);
    }
    return ok_status();
  });
}

}  // namespace cine
