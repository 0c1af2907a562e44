#include "cine/io/spz.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cine/atomic_file.h"
#include "cine/log.h"

namespace cine {
namespace {

constexpr uint32_t kMagic = 0x5053474e;  // "NGSP" in file order
constexpr size_t kHeaderBytes = 16;
constexpr size_t kV4HeaderBytes = 32, kTocEntryBytes = 16;
// No zstd data inflates to more than this per byte: every block has a 3-byte header and holds at
// most 128 KiB (ZSTD_BLOCKSIZE_MAX); skippable frames and frame headers inflate to nothing.
constexpr uint64_t kMaxZstdRatio = (128 * 1024) / 3 + 1;
constexpr uint64_t kMaxDeflateRatio = 1032;  // no deflate stream inflates to more than ~1032x its size
constexpr uint8_t kFlagAntialiased = 1, kFlagExtensions = 2;
constexpr double kColorScale = 0.15;  // Niantic's DC scale: room for colours a little outside [0, 1]
constexpr double kSqrt1_2 = 0.70710678118654752440;
constexpr double kOpacityEps = 1e-6;  // alpha 0 or 255 would give an infinite logit
constexpr size_t kChunk = 65536;      // Gaussians coded per step, so no attribute is held packed whole
constexpr int kWriteFractionalBits = 12;
constexpr int kSh1Bits = 5, kShRestBits = 4;

// RDF (3DGS PLY) <-> RUB (.spz) negates y and z: the sign each SH coefficient k >= 1 takes, i.e.
// (-1)^(number of y and z factors) of the real SH basis function, bands 1..3.
constexpr std::array<float, 15> kShFlip = {-1, -1, 1,            // y z x
                                           -1, 1, 1, -1, 1,      // xy yz (3z2-1) xz (x2-y2)
                                           -1, 1, -1, -1, 1, -1, 1};

int spz_sh_dim(int degree) { return sh_coeff_count(degree) - 1; }  // coefficients per channel beyond DC

uint8_t to_byte(double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

// Niantic's SH quantiser: 8 bits, then rounded to a bucket of 2^(8 - bits), so zero stays exact
// and the gzip stream has less entropy.
uint8_t quantize_sh(double v, int bits) {
  const long bucket = 1L << (8 - bits);
  long q = std::lround(v * 128.0) + 128;
  q = (q + bucket / 2) / bucket * bucket;
  return uint8_t(std::clamp(q, 0L, 255L));
}

// Inflates a gzip file piece by piece; never more than asked for.
class GzipIn {
 public:
  explicit GzipIn(const std::filesystem::path& path) : in_(path, std::ios::binary), buf_(1 << 16) {
    ok_ = bool(in_) && inflateInit2(&zs_, 16 + MAX_WBITS) == Z_OK;
    init_ = ok_;
  }
  ~GzipIn() {
    if (init_) inflateEnd(&zs_);
  }
  GzipIn(const GzipIn&) = delete;
  GzipIn& operator=(const GzipIn&) = delete;
  bool opened() const { return ok_; }
  uint64_t inflated() const { return zs_.total_out; }
  // Fills n bytes; returns how many it could (fewer at the stream's end); error() says why.
  size_t read(void* dst, size_t n) {
    zs_.next_out = static_cast<Bytef*>(dst);
    zs_.avail_out = uInt(n);
    while (zs_.avail_out > 0 && !ended_ && error_.empty()) {
      if (zs_.avail_in == 0) {
        in_.read(reinterpret_cast<char*>(buf_.data()), std::streamsize(buf_.size()));
        zs_.next_in = buf_.data();
        zs_.avail_in = uInt(in_.gcount());
        if (zs_.avail_in == 0) {
          error_ = "the gzip stream ends early (truncated file)";
          break;
        }
      }
      const int rc = inflate(&zs_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) ended_ = true;
      else if (rc != Z_OK)
        error_ = std::string("gzip data is corrupt at compressed byte ") + std::to_string(zs_.total_in) + ": " +
                 (zs_.msg ? zs_.msg : "inflate failed");
    }
    return n - zs_.avail_out;
  }
  bool ended() const { return ended_; }
  const std::string& error() const { return error_; }

 private:
  std::ifstream in_;
  std::vector<Bytef> buf_;
  z_stream zs_{};
  bool ok_ = false, init_ = false, ended_ = false;
  std::string error_;
};

// Deflates into a stream as gzip.
class GzipOut {
 public:
  explicit GzipOut(std::ostream& out) : out_(out), buf_(1 << 16) {
    init_ = deflateInit2(&zs_, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 16 + MAX_WBITS, 9, Z_DEFAULT_STRATEGY) == Z_OK;
  }
  ~GzipOut() {
    if (init_) deflateEnd(&zs_);
  }
  GzipOut(const GzipOut&) = delete;
  GzipOut& operator=(const GzipOut&) = delete;
  bool write(const void* data, size_t n) { return pump(data, n, Z_NO_FLUSH); }
  bool finish() { return pump(nullptr, 0, Z_FINISH); }

 private:
  bool pump(const void* data, size_t n, int flush) {
    if (!init_) return false;
    zs_.next_in = static_cast<Bytef*>(const_cast<void*>(data));
    zs_.avail_in = uInt(n);
    for (;;) {
      zs_.next_out = buf_.data();
      zs_.avail_out = uInt(buf_.size());
      const int rc = deflate(&zs_, flush);
      if (rc == Z_STREAM_ERROR) return false;
      out_.write(reinterpret_cast<const char*>(buf_.data()), std::streamsize(buf_.size() - zs_.avail_out));
      if (flush == Z_FINISH ? rc == Z_STREAM_END : (zs_.avail_in == 0 && zs_.avail_out != 0)) return bool(out_);
    }
  }
  std::ostream& out_;
  std::vector<Bytef> buf_;
  z_stream zs_{};
  bool init_ = false;
};

uint32_t le32(const uint8_t* b) { return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24; }
void put_le32(uint8_t* b, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[k] = uint8_t(v >> (8 * k));
}

// Our quaternion (w x y z, RDF) -> the file's x y z w in RUB: x stays, y and z change sign.
std::array<double, 4> to_file_quaternion(const float* q) {
  std::array<double, 4> c = {q[1], -double(q[2]), -double(q[3]), q[0]};
  const double n = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
  if (!(n > 0)) return {0, 0, 0, 1};
  for (double& v : c) v /= n;
  return c;
}
void from_file_quaternion(const std::array<double, 4>& c, float* q) {
  const double n = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);  // > 0 by construction
  q[0] = float(c[3] / n);
  q[1] = float(c[0] / n);
  q[2] = float(-c[1] / n);
  q[3] = float(-c[2] / n);
}

void pack_smallest_three(const float* q, uint8_t* out) {
  const auto c = to_file_quaternion(q);
  int largest = 0;
  for (int k = 1; k < 4; ++k)
    if (std::abs(c[k]) > std::abs(c[largest])) largest = k;
  const bool negate = c[largest] < 0;  // q and -q are the same rotation: store the largest positive
  uint32_t comp = uint32_t(largest);
  for (int k = 0; k < 4; ++k) {
    if (k == largest) continue;
    const uint32_t mag = uint32_t(std::min(511L, std::lround(511.0 * std::abs(c[k]) / kSqrt1_2)));
    const uint32_t neg = uint32_t((c[k] < 0) != negate);
    comp = comp << 10 | neg << 9 | mag;
  }
  put_le32(out, comp);
}

void unpack_smallest_three(const uint8_t* b, float* q) {
  uint32_t comp = le32(b);
  const int largest = int(comp >> 30);
  std::array<double, 4> c{};
  double sum = 0;
  for (int k = 3; k >= 0; --k) {
    if (k == largest) continue;
    const double v = kSqrt1_2 * double(comp & 511u) / 511.0;
    c[k] = (comp >> 9 & 1u) ? -v : v;
    sum += c[k] * c[k];
    comp >>= 10;
  }
  c[largest] = std::sqrt(std::max(0.0, 1.0 - sum));  // the others may sum past 1 in a hand-made file
  from_file_quaternion(c, q);
}

void unpack_first_three(const uint8_t* b, float* q) {
  std::array<double, 4> c{};
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    c[k] = b[k] / 127.5 - 1.0;
    sum += c[k] * c[k];
  }
  c[3] = std::sqrt(std::max(0.0, 1.0 - sum));  // never all zero: b / 127.5 - 1 is never 0
  from_file_quaternion(c, q);
}

}  // namespace

namespace {

// The header fields both containers share.
struct SpzHeader {
  uint32_t version = 0, count = 0;
  int degree = 0, fractional_bits = 0;
  uint8_t flags = 0;
};

// Bytes per Gaussian of each attribute, in file order: positions, alphas, colours, scales,
// rotations, SH bands 1.. (the sections of v2/v3's one stream, the streams of v4).
constexpr int kAttributes = 6;
const char* const kAttributeNames[kAttributes] = {"position", "alpha", "colour", "scale", "rotation", "SH coefficients"};
std::array<uint64_t, kAttributes> attribute_bytes(const SpzHeader& h) {
  return {9, 1, 3, 3, h.version >= 3 ? 4u : 3u, 3 * uint64_t(spz_sh_dim(h.degree))};
}

Status check_header(const std::string& file, const SpzHeader& h) {
  if (h.degree > 4) return fail(file, ": header byte 12: SH degree ", h.degree, ", expected 0..4");
  if (h.fractional_bits > 24) return fail(file, ": header byte 13: ", h.fractional_bits, " fractional bits, expected 0..24");
  if (h.count == 0) return fail(file, ": the .spz header says it holds no Gaussians");
  return ok_status();
}

// Fills `n` bytes of attribute `a` (its next bytes: each attribute is read in order, start to
// end); returns "" or why it could not, naming the byte offsets.
using ReadAttribute = std::function<std::string(int a, uint8_t* dst, size_t n)>;

// Decodes every attribute of a checked header, kChunk Gaussians at a time, from `read`.
Result<SplatScene> decode_attributes(const std::string& file, const SpzHeader& h, const ReadAttribute& read) {
  const size_t count = h.count;
  const int kept_degree = std::min(h.degree, 3);
  if (h.degree > 3)
    log::warning(file + ": SH degree 4 is read as degree 3 (band 4 dropped; scenes here go up to degree 3)");
  SplatScene scene;
  scene.resize(count, kept_degree);
  const size_t K = size_t(scene.sh_per_channel());
  const auto sizes = attribute_bytes(h);
  std::vector<uint8_t> buf(kChunk * std::max<size_t>(9, size_t(sizes[5])));
  // Reads attribute a for all Gaussians, handing each Gaussian's bytes to decode.
  auto each = [&](int a, auto&& decode) -> Status {
    const size_t bytes = size_t(sizes[size_t(a)]);
    if (bytes == 0) return ok_status();
    for (size_t first = 0; first < count; first += kChunk) {
      const size_t n = std::min<size_t>(kChunk, count - first);
      if (std::string why = read(a, buf.data(), n * bytes); !why.empty())
        return fail(file, ": ", kAttributeNames[a], " of Gaussian ", first, "..", first + n - 1, ": ", why);
      for (size_t j = 0; j < n; ++j) decode(first + j, buf.data() + j * bytes);
    }
    return ok_status();
  };
  Status st = each(0, [&](size_t i, const uint8_t* b) {
    for (int a = 0; a < 3; ++a) {
      int32_t v = int32_t(uint32_t(b[3 * a]) | uint32_t(b[3 * a + 1]) << 8 | uint32_t(b[3 * a + 2]) << 16);
      if (v & 0x800000) v -= 0x1000000;  // 24-bit two's complement
      const float p = float(std::ldexp(double(v), -h.fractional_bits));
      scene.positions[3 * i + a] = a == 0 ? p : -p;  // RUB -> RDF
    }
  });
  if (!st) return st.error();
  st = each(1, [&](size_t i, const uint8_t* b) {
    const double alpha = std::clamp(b[0] / 255.0, kOpacityEps, 1.0 - kOpacityEps);
    scene.opacity_logits[i] = float(std::log(alpha / (1.0 - alpha)));
  });
  if (!st) return st.error();
  st = each(2, [&](size_t i, const uint8_t* b) {
    for (int c = 0; c < 3; ++c) scene.sh[(3 * i + c) * K] = float((b[c] / 255.0 - 0.5) / kColorScale);
  });
  if (!st) return st.error();
  st = each(3, [&](size_t i, const uint8_t* b) {
    for (int a = 0; a < 3; ++a) scene.log_scales[3 * i + a] = float(b[a] / 16.0 - 10.0);
  });
  if (!st) return st.error();
  st = each(4, [&](size_t i, const uint8_t* b) {
    if (h.version >= 3) unpack_smallest_three(b, &scene.rotations[4 * i]);
    else unpack_first_three(b, &scene.rotations[4 * i]);
  });
  if (!st) return st.error();
  st = each(5, [&](size_t i, const uint8_t* b) {
    for (size_t k = 1; k < K; ++k)
      for (int c = 0; c < 3; ++c)
        scene.sh[(3 * i + c) * K + k] = float((b[3 * (k - 1) + c] - 128.0) / 128.0 * kShFlip[k - 1]);
  });
  if (!st) return st.error();
  return scene;
}

// Version 2 and 3: one gzip stream, the 16-byte header and then the attributes.
Result<SplatScene> read_gzip_spz(const std::string& file, const std::filesystem::path& path, uint64_t file_size,
                                 uint32_t trailer_size, SpzReadInfo* info) {
  GzipIn gz(path);
  if (!gz.opened()) return fail(file, ": cannot open file");
  uint8_t b[kHeaderBytes];
  if (gz.read(b, kHeaderBytes) != kHeaderBytes)
    return fail(file, ": cannot read the 16-byte .spz header: ", gz.error().empty() ? "the stream ends" : gz.error());
  if (le32(b) != kMagic) return fail(file, ": inflated data does not start with the .spz magic \"NGSP\"");
  const SpzHeader h{le32(b + 4), le32(b + 8), b[12], b[13], b[14]};
  if (h.version == 1) return fail(file, ": .spz version 1 (float16 positions, never released) is not supported");
  if (h.version != 2 && h.version != 3)
    return fail(file, ": .spz version ", h.version, " is not supported (expected 2 or 3 in a gzip stream)");
  if (auto st = check_header(file, h); !st) return st.error();
  uint64_t per_gaussian = 0;
  for (uint64_t bytes : attribute_bytes(h)) per_gaussian += bytes;
  const uint64_t needed = kHeaderBytes + uint64_t(h.count) * per_gaussian;
  if (needed > file_size * kMaxDeflateRatio)
    return fail(file, ": header claims ", h.count, " Gaussians (", needed, " bytes inflated), more than a ", file_size,
                "-byte gzip file can hold (at most ", kMaxDeflateRatio, "x)");
  // The trailer states the inflated size; where it cannot have wrapped past 2^32 it bounds the
  // count too (a wrong one is caught by the CRC at the stream's end anyway).
  if (file_size * kMaxDeflateRatio < (uint64_t(1) << 32) && trailer_size < needed)
    return fail(file, ": header claims ", h.count, " Gaussians (", needed, " bytes inflated), but the gzip trailer says the ",
                "stream inflates to ", trailer_size, " bytes");
  auto scene = decode_attributes(file, h, [&](int, uint8_t* dst, size_t n) -> std::string {
    const uint64_t at = gz.inflated();
    if (gz.read(dst, n) == n) return "";
    return "inflated byte " + std::to_string(gz.inflated()) + " of " + std::to_string(needed) + " (from " +
           std::to_string(at) + "): " + (gz.error().empty() ? "the gzip stream ends early" : gz.error());
  });
  if (!scene) return scene;
  if (!(h.flags & kFlagExtensions)) {
    // The stream must end here; reading its end checks gzip's CRC. Extensions (flag 2) would follow
    // and are not read.
    uint8_t extra = 0;
    if (gz.read(&extra, 1) != 0)
      return fail(file, ": the gzip stream holds more data than the header's ", h.count, " Gaussians need (", needed,
                  " bytes)");
    if (!gz.error().empty()) return fail(file, ": ", gz.error());
  }
  if (info) *info = SpzReadInfo{h.version, h.fractional_bits, (h.flags & kFlagAntialiased) != 0, h.degree};
  return scene;
}

uint64_t le64(const uint8_t* b) { return uint64_t(le32(b)) | uint64_t(le32(b + 4)) << 32; }

// One zstd stream of a v4 file, inflated piece by piece from its byte range; never more than asked.
class ZstdIn {
 public:
  ZstdIn(const std::filesystem::path& path, uint64_t offset, uint64_t size)
      : in_(path, std::ios::binary), left_(size), offset_(offset), size_(size), buf_(ZSTD_DStreamInSize()), zs_(ZSTD_createDStream()) {
    in_.seekg(std::streamoff(offset));
  }
  ~ZstdIn() { ZSTD_freeDStream(zs_); }
  ZstdIn(const ZstdIn&) = delete;
  ZstdIn& operator=(const ZstdIn&) = delete;
  uint64_t inflated() const { return out_total_; }
  // Fills n bytes; "" or why not.
  std::string read(uint8_t* dst, size_t n) {
    if (!zs_ || !in_) return "cannot read the stream at file byte " + std::to_string(offset_);
    ZSTD_outBuffer out{dst, n, 0};
    while (out.pos < out.size) {
      if (!refill()) return "the file ends inside the zstd stream (truncated file)";
      const size_t before = out.pos;
      const size_t rc = ZSTD_decompressStream(zs_, &out, &in_buf_);
      if (ZSTD_isError(rc)) return "zstd data is corrupt near file byte " + std::to_string(file_byte()) + ": " + ZSTD_getErrorName(rc);
      if (out.pos == before && in_buf_.pos == in_buf_.size && left_ == 0)
        return "the zstd stream ends at inflated byte " + std::to_string(out_total_ + out.pos);
    }
    out_total_ += n;
    return "";
  }
  // After the last read: true when the stream's bytes hold nothing more (skippable frames aside).
  bool at_end() {
    uint8_t extra = 0;
    ZSTD_outBuffer out{&extra, 1, 0};
    for (;;) {
      if (!refill()) return false;
      const size_t rc = ZSTD_decompressStream(zs_, &out, &in_buf_);
      if (ZSTD_isError(rc) || out.pos > 0) return false;
      if (in_buf_.pos == in_buf_.size && left_ == 0) return true;
    }
  }

 private:
  std::ifstream in_;
  uint64_t left_, offset_, size_, out_total_ = 0;
  std::vector<uint8_t> buf_;
  ZSTD_DStream* zs_;
  ZSTD_inBuffer in_buf_{nullptr, 0, 0};

  // The next piece of the stream's bytes once the last is used up; false if the file ends early.
  bool refill() {
    if (in_buf_.pos < in_buf_.size || left_ == 0) return true;
    const size_t want = size_t(std::min<uint64_t>(left_, buf_.size()));
    in_.read(reinterpret_cast<char*>(buf_.data()), std::streamsize(want));
    if (size_t(in_.gcount()) != want) return false;
    left_ -= want;
    in_buf_ = ZSTD_inBuffer{buf_.data(), want, 0};
    return true;
  }
  uint64_t file_byte() const { return offset_ + size_ - left_ - (in_buf_.size - in_buf_.pos); }
};

// Version 4: a plain 32-byte header (the 16 of v3, a stream count and the table's offset), a table
// of (compressed, inflated) sizes, then one zstd stream per attribute.
Result<SplatScene> read_zstd_spz(const std::string& file, const std::filesystem::path& path, uint64_t file_size,
                                 SpzReadInfo* info) {
  std::ifstream in(path, std::ios::binary);
  uint8_t b[kV4HeaderBytes];
  in.read(reinterpret_cast<char*>(b), kV4HeaderBytes);
  if (!in) return fail(file, ": .spz version 4 file is too short (", file_size, " bytes) to hold its 32-byte header");
  const SpzHeader h{le32(b + 4), le32(b + 8), b[12], b[13], b[14]};
  if (h.version != 4)
    return fail(file, ": .spz version ", h.version, " in a plain \"NGSP\" header is not supported (expected 4; 2 and 3 "
                "are gzip streams)");
  if (auto st = check_header(file, h); !st) return st.error();
  const int streams = b[15];
  const uint64_t toc = le32(b + 16);
  const int expected = h.degree > 0 ? kAttributes : kAttributes - 1;  // no SH stream at degree 0 (or an empty one)
  if (streams != expected && !(h.degree == 0 && streams == kAttributes))
    return fail(file, ": header byte 15: ", streams, " zstd streams, expected ", expected, " for SH degree ", h.degree);
  const uint64_t data_start = toc + uint64_t(streams) * kTocEntryBytes;
  if (toc < kV4HeaderBytes || data_start > file_size)
    return fail(file, ": header bytes 16-19: the stream table at byte ", toc, " (", streams, " entries) lies outside the ",
                file_size, "-byte file");
  in.seekg(std::streamoff(toc));
  std::vector<uint8_t> table(size_t(streams) * kTocEntryBytes);
  in.read(reinterpret_cast<char*>(table.data()), std::streamsize(table.size()));
  if (!in) return fail(file, ": cannot read the stream table at byte ", toc);
  const auto sizes = attribute_bytes(h);
  std::array<uint64_t, kAttributes> offset{}, compressed{};
  uint64_t at = data_start;
  for (int a = 0; a < streams; ++a) {
    compressed[size_t(a)] = le64(&table[size_t(a) * kTocEntryBytes]);
    const uint64_t inflated = le64(&table[size_t(a) * kTocEntryBytes + 8]);
    const uint64_t want = uint64_t(h.count) * sizes[size_t(a)];
    if (inflated != want)
      return fail(file, ": stream table entry ", a, " (", kAttributeNames[a], "): ", inflated, " bytes inflated, but ",
                  h.count, " Gaussians need ", want);
    if (compressed[size_t(a)] > file_size - at)
      return fail(file, ": stream table entry ", a, " (", kAttributeNames[a], "): ", compressed[size_t(a)],
                  " compressed bytes from byte ", at, " run past the ", file_size, "-byte file");
    // Checked before anything is allocated: a count the stream's bytes cannot hold is refused here.
    if (want > compressed[size_t(a)] * kMaxZstdRatio)
      return fail(file, ": header claims ", h.count, " Gaussians (", want, " bytes of ", kAttributeNames[a],
                  "), more than ", compressed[size_t(a)], " bytes of zstd data can hold (at most ", kMaxZstdRatio, "x)");
    offset[size_t(a)] = at;
    at += compressed[size_t(a)];
  }
  std::vector<std::unique_ptr<ZstdIn>> zs;
  for (int a = 0; a < streams; ++a) zs.push_back(std::make_unique<ZstdIn>(path, offset[size_t(a)], compressed[size_t(a)]));
  auto scene = decode_attributes(file, h, [&](int a, uint8_t* dst, size_t n) -> std::string {
    return zs[size_t(a)]->read(dst, n);
  });
  if (!scene) return scene;
  for (int a = 0; a < streams; ++a)
    if (!zs[size_t(a)]->at_end())
      return fail(file, ": the ", kAttributeNames[a], " stream holds more data than the header's ", h.count,
                  " Gaussians need, or is corrupt after them");
  if (info) *info = SpzReadInfo{h.version, h.fractional_bits, (h.flags & kFlagAntialiased) != 0, h.degree};
  return scene;
}

}  // namespace

Result<SplatScene> read_spz(const std::filesystem::path& path, SpzReadInfo* info) {
  const std::string file = path.string();
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return fail(file, ": cannot open file: ", ec.message());
  uint32_t trailer_size = 0;  // gzip's ISIZE: the inflated size mod 2^32
  std::ifstream probe(path, std::ios::binary);
  unsigned char magic[4] = {0, 0, 0, 0};
  probe.read(reinterpret_cast<char*>(magic), 4);
  if (probe && file_size >= 18) {
    unsigned char t[4];
    probe.seekg(std::streamoff(file_size - 4));
    probe.read(reinterpret_cast<char*>(t), 4);
    trailer_size = le32(t);
  }
  if (!probe) return fail(file, ": .spz file is too short (", file_size, " bytes) to hold a header");
  if (le32(magic) == kMagic) return read_zstd_spz(file, path, file_size, info);
  if (magic[0] != 0x1f || magic[1] != 0x8b)
    return fail(file, ": not a .spz file (expected a gzip stream, bytes 1f 8b, or the plain \"NGSP\" header of version ",
                "4; found ", int(magic[0]), " ", int(magic[1]), ")");
  return read_gzip_spz(file, path, file_size, trailer_size, info);
}

Status write_spz(const std::filesystem::path& path, const SplatScene& scene) {
  const std::string file = path.string();
  if (!scene.consistent()) return fail(file, ": cannot write: the scene's arrays do not match its size and SH degree");
  if (scene.size() == 0) return fail(file, ": cannot write an empty scene as .spz (its header needs a count > 0)");
  if (scene.size() > 0xffffffffu) return fail(file, ": ", scene.size(), " Gaussians do not fit .spz's 32-bit count");
  double extent = 0;
  for (float p : scene.positions) extent = std::max(extent, std::abs(double(p)));
  constexpr double kLimit = double(1 << 23) - 1;  // the 24-bit fixed point's largest magnitude
  int bits = kWriteFractionalBits;
  while (bits > 0 && extent * std::ldexp(1.0, bits) > kLimit) --bits;
  if (extent > kLimit) return fail(file, ": a position of magnitude ", extent, " does not fit .spz's 24-bit fixed point");
  const size_t n = scene.size(), K = size_t(scene.sh_per_channel()), sh_dim = K - 1;
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    GzipOut gz(out);
    uint8_t h[kHeaderBytes] = {};
    put_le32(h, kMagic);
    put_le32(h + 4, 3);
    put_le32(h + 8, uint32_t(n));
    h[12] = uint8_t(scene.sh_degree);
    h[13] = uint8_t(bits);
    if (!gz.write(h, kHeaderBytes)) return fail(file, ": write failed");
    std::vector<uint8_t> buf(kChunk * std::max<size_t>(9, 3 * sh_dim));
    auto each = [&](size_t bytes, auto&& encode) -> bool {
      for (size_t first = 0; first < n && bytes > 0; first += kChunk) {
        const size_t m = std::min(kChunk, n - first);
        for (size_t j = 0; j < m; ++j) encode(first + j, buf.data() + j * bytes);
        if (!gz.write(buf.data(), m * bytes)) return false;
      }
      return true;
    };
    const double scale = std::ldexp(1.0, bits);
    bool ok = each(9, [&](size_t i, uint8_t* b) {
      for (int a = 0; a < 3; ++a) {
        const double p = a == 0 ? scene.positions[3 * i] : -double(scene.positions[3 * i + a]);  // RDF -> RUB
        const uint32_t v = uint32_t(int32_t(std::lround(p * scale)));
        for (int k = 0; k < 3; ++k) b[3 * a + k] = uint8_t(v >> (8 * k));
      }
    });
    ok = ok && each(1, [&](size_t i, uint8_t* b) { b[0] = to_byte(sigmoid(scene.opacity_logits[i]) * 255.0); });
    ok = ok && each(3, [&](size_t i, uint8_t* b) {
      for (int c = 0; c < 3; ++c) b[c] = to_byte(scene.sh[(3 * i + c) * K] * kColorScale * 255.0 + 127.5);
    });
    ok = ok && each(3, [&](size_t i, uint8_t* b) {
      for (int a = 0; a < 3; ++a) b[a] = to_byte((scene.log_scales[3 * i + a] + 10.0) * 16.0);
    });
    ok = ok && each(4, [&](size_t i, uint8_t* b) { pack_smallest_three(&scene.rotations[4 * i], b); });
    ok = ok && each(3 * sh_dim, [&](size_t i, uint8_t* b) {
      for (size_t k = 1; k < K; ++k)
        for (int c = 0; c < 3; ++c)
          b[3 * (k - 1) + c] = quantize_sh(scene.sh[(3 * i + c) * K + k] * kShFlip[k - 1], k <= 3 ? kSh1Bits : kShRestBits);
    });
    if (!ok || !gz.finish()) return fail(file, ": write failed (gzip compression or the disk)");
    return ok_status();
  });
}

}  // namespace cine
