// .spz (cine/io/spz.h): our writer -> our reader within the format's quantisation, hand-made
// version 2 and 3 files decoded value by value, version 4 (zstd) files made here from the same
// bytes, files written by splat-transform (v3 and v4), and the bounds.
#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cmath>
#include <cstring>

#include "cine/io/splat_io.h"
#include "cine/io/spz.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"

namespace cine {
namespace {

// The quantisation steps of version 3 as we write it (docs/formats.md states the same).
constexpr float kPositionTol = 0.5f / 4096 + 1e-6f;   // 12 fractional bits
constexpr float kLogScaleTol = 0.5f / 16 + 1e-6f;     // (log + 10) * 16 in a byte
constexpr float kAlphaTol = 0.5f / 255 + 1e-6f;       // sigmoid * 255
constexpr float kDcTol = 0.5f / 255 / 0.15f + 1e-5f;  // f_dc * 0.15 * 255 + 127.5
constexpr float kSh1Tol = 4.5f / 128 + 1e-6f;         // 5 bits: buckets of 8/128, plus the 8-bit rounding
constexpr float kShRestTol = 8.5f / 128 + 1e-6f;      // 4 bits: buckets of 16/128

std::string gzip(const std::string& raw) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 1, Z_DEFLATED, 16 + MAX_WBITS, 9, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, uLong(raw.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = uInt(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

// Inflates a whole gzip file (a .spz of any size).
std::string gunzip(const std::string& gz) {
  z_stream zs{};
  EXPECT_EQ(inflateInit2(&zs, 16 + MAX_WBITS), Z_OK);
  std::string out;
  char buf[1 << 16];
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  zs.avail_in = uInt(gz.size());
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    rc = inflate(&zs, Z_NO_FLUSH);
    out.append(buf, sizeof buf - zs.avail_out);
  }
  EXPECT_EQ(rc, Z_STREAM_END);
  inflateEnd(&zs);
  return out;
}

std::string header(uint32_t version, uint32_t count, uint8_t degree, uint8_t bits, uint8_t flags = 0) {
  std::string h(16, '\0');
  const uint32_t v[3] = {0x5053474e, version, count};
  std::memcpy(h.data(), v, 12);
  h[12] = char(degree);
  h[13] = char(bits);
  h[14] = char(flags);
  return h;
}

std::string zstd(const std::string& raw) {
  std::string out(ZSTD_compressBound(raw.size()), '\0');
  const size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
  EXPECT_FALSE(ZSTD_isError(n));
  out.resize(n);
  return out;
}

// A version 4 file from the sections of a v2/v3 body (positions, alphas, colours, scales,
// rotations, SH: `sections` cut in that order), each its own zstd stream; `zone` goes between the
// header and the table (extension records, with flag 2).
std::string v4_file(uint32_t count, uint8_t degree, const std::vector<std::string>& sections, uint8_t flags = 0,
                    const std::string& zone = "") {
  std::string h = header(4, count, degree, 12, flags) + std::string(16, '\0');
  h[15] = char(sections.size());
  const uint32_t toc = uint32_t(32 + zone.size());
  std::memcpy(h.data() + 16, &toc, 4);
  std::string table, streams;
  for (const std::string& raw : sections) {
    const std::string z = zstd(raw);
    const uint64_t sizes[2] = {z.size(), raw.size()};
    table.append(reinterpret_cast<const char*>(sizes), 16);
    streams += z;
  }
  return h + zone + table + streams;
}

// Cuts a v2/v3 body (after the 16-byte header) into its sections for `count` Gaussians.
std::vector<std::string> sections_of(const std::string& body, size_t count, int degree, size_t rotation_bytes = 4) {
  const size_t sh = 3 * size_t((degree + 1) * (degree + 1) - 1);
  std::vector<std::string> out;
  size_t at = 0;
  for (size_t bytes : {size_t(9), size_t(1), size_t(3), size_t(3), rotation_bytes, sh}) {
    if (bytes == 0) continue;
    out.push_back(body.substr(at, bytes * count));
    at += bytes * count;
  }
  return out;
}

void expect_within_quantisation(const SplatScene& s, const SplatScene& r) {
  ASSERT_EQ(r.size(), s.size());
  ASSERT_EQ(r.sh_degree, s.sh_degree);
  const int K = s.sh_per_channel();
  for (size_t i = 0; i < s.size(); ++i) {
    SCOPED_TRACE(i);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(r.positions[3 * i + a], s.positions[3 * i + a], kPositionTol);
      EXPECT_NEAR(r.log_scales[3 * i + a], s.log_scales[3 * i + a], kLogScaleTol);
    }
    EXPECT_NEAR(sigmoid(r.opacity_logits[i]), sigmoid(s.opacity_logits[i]), kAlphaTol);
    // 9 bits per smallest component: the rotation is the same up to the sign of q.
    EXPECT_GT(std::abs(r.rotation(i).dot(s.rotation(i))), 0.99999f);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(r.sh_of(i)[c * K], s.sh_of(i)[c * K], kDcTol);
      for (int k = 1; k < K; ++k) EXPECT_NEAR(r.sh_of(i)[c * K + k], s.sh_of(i)[c * K + k], k <= 3 ? kSh1Tol : kShRestTol);
    }
  }
}

TEST(Spz, RoundTripWithinQuantisationAtEveryDegree) {
  const auto dir = test::scratch_dir("spz_rt");
  for (int degree = 0; degree <= 3; ++degree) {
    SCOPED_TRACE(degree);
    const SplatScene s = test::random_scene(300, degree, 11 + uint32_t(degree));
    const std::string tag = std::to_string(degree);  // (a literal + to_string trips GCC 12's -Wrestrict)
    const auto path = dir / ("d" + tag + ".spz");
    ASSERT_TRUE(write_splat_file(path, s).ok());
    SplatFileInfo info;
    auto r = read_splat_file(path, &info);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(info.format, "spz");
    EXPECT_EQ(info.encoding, "gzip, version 3");
    expect_within_quantisation(s, *r);
    // A second trip changes nothing: every stored value sits on the format's grid already.
    const auto again = dir / ("again" + tag + ".spz");
    ASSERT_TRUE(write_spz(again, *r).ok());
    auto r2 = read_spz(again);
    ASSERT_TRUE(r2.ok()) << r2.message();
    EXPECT_TRUE(test::bitwise_equal(r2->positions, r->positions));
    EXPECT_TRUE(test::bitwise_equal(r2->log_scales, r->log_scales));
    EXPECT_TRUE(test::bitwise_equal(r2->opacity_logits, r->opacity_logits));
    EXPECT_TRUE(test::bitwise_equal(r2->sh, r->sh));
    for (size_t i = 0; i < r->size(); ++i) EXPECT_GT(std::abs(r2->rotation(i).dot(r->rotation(i))), 0.999999f);
  }
}

TEST(Spz, WideScenesUseFewerFractionalBits) {
  SplatScene s = test::random_scene(10, 0);
  s.positions[4] = 100000.f;  // past 2^23 / 2^12 = 2048: needs 6 fractional bits at most
  const auto dir = test::scratch_dir("spz_wide");
  ASSERT_TRUE(write_spz(dir / "w.spz", s).ok());
  SpzReadInfo info;
  auto r = read_spz(dir / "w.spz", &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.fractional_bits, 6);
  EXPECT_NEAR(r->positions[4], 100000.f, 1.f / 64);
  s.positions[4] = 1e8f;
  const Status st = write_spz(dir / "too_wide.spz", s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("does not fit .spz's 24-bit fixed point"), std::string::npos) << st.message();
}

// Bytes set by hand from the format's description: checks the layout, the RUB -> RDF axes and both
// rotation codings independently of our writer.
TEST(Spz, HandMadeVersion2And3FilesDecodeValueByValue) {
  const auto dir = test::scratch_dir("spz_hand");
  std::string body;
  body += std::string("\x00\x10\x00" "\x00\xf0\xff" "\x00\x08\x00", 9);  // x = 1, y = -1, z = 0.5 (in RUB)
  body += char(255 * 3 / 4);                                              // alpha 191/255
  body += std::string("\x80\x80\xb0", 3);                                 // colours: f_dc 0.0196 0.0196 1.2745
  body += std::string("\xa0\x90\x80", 3);                                 // log scales 0, -1, -2
  const std::string sh(9, char(0x90));                                    // band 1: (144 - 128) / 128 = 0.125
  {  // version 2: x y z as q * 127.5 + 127.5, here (0, 0, 0) in the file -> w = 1
    const std::string raw = header(2, 1, 1, 12) + body + std::string("\x80\x80\x80", 3) + sh;
    test::write_bytes(dir / "v2.spz", gzip(raw));
    SpzReadInfo info;
    auto r = read_spz(dir / "v2.spz", &info);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(info.version, 2u);
    EXPECT_FLOAT_EQ(r->positions[0], 1.f);
    EXPECT_FLOAT_EQ(r->positions[1], 1.f);  // RUB y = -1 is RDF y = 1
    EXPECT_FLOAT_EQ(r->positions[2], -0.5f);
    EXPECT_NEAR(sigmoid(r->opacity_logits[0]), 191.f / 255, 1e-6f);
    EXPECT_NEAR(r->sh[2 * 4], (176.f / 255 - 0.5f) / 0.15f, 1e-5f);  // blue DC (K = 4 per channel)
    EXPECT_FLOAT_EQ(r->log_scales[0], 0.f);
    EXPECT_FLOAT_EQ(r->log_scales[1], -1.f);
    EXPECT_FLOAT_EQ(r->log_scales[2], -2.f);
    EXPECT_NEAR(r->rotations[0], 1.f, 1e-4f);  // w, with x y z = (128 / 127.5 - 1) = 0.0039
    // Band 1 = (y, z, x): y and z change sign from RUB to RDF, x does not.
    EXPECT_FLOAT_EQ(r->sh[1], -0.125f);
    EXPECT_FLOAT_EQ(r->sh[2], -0.125f);
    EXPECT_FLOAT_EQ(r->sh[3], 0.125f);
  }
  {  // version 3: the largest component is y (index 1), x = -0.5 (sign bit), z = 0, w = 0.5
    const uint32_t mag = uint32_t(std::lround(0.5 / 0.70710678118654752 * 511));
    const uint32_t comp = 1u << 30 | (1u << 9 | mag) << 20 | 0u << 10 | mag;
    std::string rot(4, '\0');
    std::memcpy(rot.data(), &comp, 4);
    const std::string raw = header(3, 1, 1, 12) + body + rot + sh;
    test::write_bytes(dir / "v3.spz", gzip(raw));
    auto r = read_spz(dir / "v3.spz");
    ASSERT_TRUE(r.ok()) << r.message();
    // File (x y z w) = (-0.5, 0.707, 0, 0.5) in RUB -> ours (w x y z) = (0.5, -0.5, -0.707, 0) in RDF.
    EXPECT_NEAR(r->rotations[0], 0.5f, 2e-3f);
    EXPECT_NEAR(r->rotations[1], -0.5f, 2e-3f);
    EXPECT_NEAR(r->rotations[2], -0.70710678f, 2e-3f);
    EXPECT_NEAR(r->rotations[3], 0.f, 1e-6f);
  }
}

TEST(Spz, BoundsAndBadFilesGiveClearErrors) {
  const auto dir = test::scratch_dir("spz_bad");
  auto expect_error = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    test::expect_read_error(dir / name, bytes, part);
  };
  // 2^32 - 1 Gaussians claimed by a file of a few dozen bytes: refused before any allocation.
  expect_error("huge_count.spz", gzip(header(3, 0xffffffffu, 3, 12)), "more than a");
  expect_error("v1.spz", gzip(header(1, 1, 0, 12) + std::string(64, '\0')), "version 1");
  expect_error("degree5.spz", gzip(header(3, 1, 5, 12) + std::string(64, '\0')), "SH degree 5, expected 0..4");
  expect_error("nomagic.spz", gzip(std::string(32, 'x')), "magic");
  expect_error("notgzip.spz", "hello, world", "expected a gzip stream");
  expect_error("empty.spz", gzip(header(3, 0, 0, 12)), "holds no Gaussians");
  // Fewer bytes than the count needs: gzip's trailer says so before anything is allocated ...
  const std::string short_gz = gzip(header(3, 100, 0, 12) + std::string(900 + 50, '\0'));
  expect_error("short.spz", short_gz, "the gzip trailer says the stream inflates to 966 bytes");
  // ... and where the trailer lies, the stream's end names the attribute and the Gaussians of the
  // piece being inflated.
  std::string lying = short_gz;
  const uint32_t claimed = 16 + 100 * 20;
  std::memcpy(lying.data() + lying.size() - 4, &claimed, 4);
  expect_error("lying_trailer.spz", lying, "alpha of Gaussian 0..99: inflated byte 966 of 2016");
  // A bomb: a header for one Gaussian and then 16 MiB of zeros (16 KiB compressed); reading stops
  // one byte after what the header needs.
  expect_error("bomb.spz", gzip(header(3, 1, 0, 12) + std::string(20, '\0') + std::string(16 << 20, '\0')),
               "more data than the header's 1 Gaussians need");

  const SplatScene s = test::random_scene(50, 1);
  ASSERT_TRUE(write_spz(dir / "good.spz", s).ok());
  std::string bytes = test::read_bytes(dir / "good.spz");
  // Cut in half, the trailer of the whole file kept: the attribute where the stream breaks is named.
  expect_error("truncated.spz", bytes.substr(0, bytes.size() / 2) + bytes.substr(bytes.size() - 8), " of Gaussian ");
  bytes[bytes.size() - 6] ^= 0x55;  // the CRC-32 in gzip's trailer
  expect_error("bad_crc.spz", bytes, "corrupt");
}

// Version 4 made here: our own v3 file's inflated bytes re-packed as zstd streams decode to the same
// scene (at degree 0 and 3, so with and without the SH stream), extension records between the
// header and the table are skipped, and every bound is checked before allocating.
TEST(Spz, Version4FilesDecodeAsTheirVersion3Bytes) {
  const auto dir = test::scratch_dir("spz_v4");
  for (int degree : {0, 3}) {
    SCOPED_TRACE(degree);
    const SplatScene s = test::random_scene(70000, degree, 5);  // more than one 65536-Gaussian chunk
    const std::string tag = std::to_string(degree);
    ASSERT_TRUE(write_spz(dir / ("v3_" + tag + ".spz"), s).ok());
    auto v3 = read_spz(dir / ("v3_" + tag + ".spz"));
    ASSERT_TRUE(v3.ok()) << v3.message();
    const std::string raw = gunzip(test::read_bytes(dir / ("v3_" + tag + ".spz")));
    const auto sections = sections_of(raw.substr(16), s.size(), degree);
    for (bool with_zone : {false, true}) {
      // An extension record of an unknown type (flag 2): 8 bytes of type and length, 4 of payload.
      const std::string zone = with_zone ? std::string("\x01\x00\xbe\xad\x04\x00\x00\x00" "abcd", 12) : "";
      const auto path = dir / ("v4_" + tag + (with_zone ? "z" : "") + ".spz");
      test::write_bytes(path, v4_file(uint32_t(s.size()), uint8_t(degree), sections, with_zone ? 2 : 0, zone));
      SpzReadInfo info;
      auto v4 = read_spz(path, &info);
      ASSERT_TRUE(v4.ok()) << v4.message();
      EXPECT_EQ(info.version, 4u);
      EXPECT_EQ(info.fractional_bits, 12);
      EXPECT_TRUE(test::bitwise_equal(v4->positions, v3->positions));
      EXPECT_TRUE(test::bitwise_equal(v4->rotations, v3->rotations));
      EXPECT_TRUE(test::bitwise_equal(v4->log_scales, v3->log_scales));
      EXPECT_TRUE(test::bitwise_equal(v4->opacity_logits, v3->opacity_logits));
      EXPECT_TRUE(test::bitwise_equal(v4->sh, v3->sh));
    }
  }
}

TEST(Spz, Version4BoundsAndBadFilesGiveClearErrors) {
  const auto dir = test::scratch_dir("spz_v4_bad");
  auto expect_error = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    test::expect_read_error(dir / name, bytes, part);
  };
  const std::vector<std::string> one = {std::string(9, '\1'), "\x80", "\x80\x80\x80", "\xa0\xa0\xa0", std::string(4, '\0')};
  test::write_bytes(dir / "ok.spz", v4_file(1, 0, one));
  ASSERT_TRUE(read_spz(dir / "ok.spz").ok());  // the files below break this one in one way each
  // 2^32 - 1 Gaussians claimed, the table saying so, in a few hundred bytes: refused before allocating.
  {
    std::vector<std::string> huge = one;
    std::string f = v4_file(0xffffffffu, 0, huge);
    const uint64_t sizes[5] = {9ull * 0xffffffffu, 0xffffffffu, 3ull * 0xffffffffu, 3ull * 0xffffffffu, 4ull * 0xffffffffu};
    for (int a = 0; a < 5; ++a) std::memcpy(f.data() + 32 + 16 * a + 8, &sizes[a], 8);
    expect_error("huge_count.spz", f, "bytes of zstd data can hold");
  }
  // The table's inflated size is not what the count needs.
  expect_error("table_mismatch.spz", v4_file(2, 0, one), "bytes inflated, but 2 Gaussians need");
  // The stream count does not fit the SH degree; the table lies past the end; a stream runs past it.
  expect_error("stream_count.spz", v4_file(1, 1, one), "5 zstd streams, expected 6 for SH degree 1");
  std::string far = v4_file(1, 0, one);
  const uint32_t past = 1u << 20;
  std::memcpy(far.data() + 16, &past, 4);
  expect_error("table_outside.spz", far, "lies outside the");
  const std::string good = v4_file(1, 0, one);
  expect_error("truncated.spz", good.substr(0, good.size() - 5), "run past the");
  // A stream's bytes corrupted: zstd says so, naming the attribute.
  std::string corrupt = good;
  corrupt[32 + 5 * 16 + 4] ^= 0x7f;  // inside the positions stream's frame header
  expect_error("corrupt.spz", corrupt, "position of Gaussian 0..0");
  // More data in a stream than the count needs (the table claiming the right size): refused.
  {
    std::vector<std::string> more = one;
    more[1] = std::string(1 << 16, '\x80');
    std::string f = v4_file(1, 0, more);
    const uint64_t claimed = 1;
    std::memcpy(f.data() + 32 + 16 + 8, &claimed, 8);
    expect_error("more_data.spz", f, "alpha stream holds more data");
  }
  expect_error("v5.spz", header(5, 1, 0, 12) + std::string(16, '\0'), "version 5 in a plain");
  expect_error("short_v4.spz", header(4, 1, 0, 12), "32-byte header");
}

// A file written by another tool, committed (tests/data/spz/README.md says how it was made).
TEST(Spz, ReadsSplatTransformsFileOfTheSharedScene) {
  const auto path = test::source_path("tests/data/spz/train-1000.splat-transform-v3.spz");
  SpzReadInfo info;
  auto r = read_spz(path, &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.version, 3u);
  EXPECT_EQ(r->size(), 1000u);
  EXPECT_EQ(r->sh_degree, 3);
  // Its version 4 twin (zstd streams) decodes to the very same scene, bit for bit: the same
  // quantised bytes in another container.
  SplatFileInfo v4_info;
  auto v4 = read_splat_file(test::source_path("tests/data/spz/train-1000.splat-transform-v4.spz"), &v4_info);
  ASSERT_TRUE(v4.ok()) << v4.message();
  EXPECT_EQ(v4_info.encoding, "zstd, version 4");
  EXPECT_EQ(v4->sh_degree, 3);
  EXPECT_TRUE(test::bitwise_equal(v4->positions, r->positions));
  EXPECT_TRUE(test::bitwise_equal(v4->rotations, r->rotations));
  EXPECT_TRUE(test::bitwise_equal(v4->log_scales, r->log_scales));
  EXPECT_TRUE(test::bitwise_equal(v4->opacity_logits, r->opacity_logits));
  EXPECT_TRUE(test::bitwise_equal(v4->sh, r->sh));

  CINE_REQUIRE_SHARED(src, "ply/train-1000.ply");
  auto ply = read_splat_file(src);
  ASSERT_TRUE(ply.ok()) << ply.message();
  // splat-transform writes from RDF, as we do: the decoded scene is the PLY within quantisation
  // (their SH and colour clamps match ours; values past the byte ranges are clamped by both).
  SplatScene clamped = *ply;
  for (size_t i = 0; i < clamped.size(); ++i) {
    for (int a = 0; a < 3; ++a) clamped.log_scales[3 * i + a] = std::clamp(clamped.log_scales[3 * i + a], -10.f, 5.9375f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < clamped.sh_per_channel(); ++k) {
        float& v = clamped.sh_of(i)[c * clamped.sh_per_channel() + k];
        v = k == 0 ? std::clamp(v, -127.5f / 255 / 0.15f, 127.5f / 255 / 0.15f) : std::clamp(v, -1.f, 127.f / 128);
      }
  }
  expect_within_quantisation(clamped, *r);
  // And our own file of the same scene holds the very same bytes as theirs once inflated (the
  // compressed files are identical too with Debian's zlib 1.2.13, which depends on zlib's version).
  const auto dir = test::scratch_dir("spz_theirs");
  ASSERT_TRUE(write_spz(dir / "ours.spz", *ply).ok());
  const std::string ours = gunzip(test::read_bytes(dir / "ours.spz")), theirs = gunzip(test::read_bytes(path));
  ASSERT_EQ(ours.size(), 16u + 1000u * (9 + 1 + 3 + 3 + 4 + 45));
  EXPECT_TRUE(ours == theirs) << "our .spz of train-1000.ply differs from splat-transform's once inflated";
}

}  // namespace
}  // namespace cine
