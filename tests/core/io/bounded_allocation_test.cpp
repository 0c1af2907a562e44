// No reader allocates more than its file can hold: a header or count that promises more than the
// file's bytes is refused, with a message naming the file, before anything of that size is
// allocated (were it allocated, the plain build would throw std::bad_alloc and the ASan build would
// abort on the allocation size, failing the test either way).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "cine/dataset/colmap.h"
#include "cine/image.h"
#include "cine/io/ply.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

template <class T>
std::string le(T v) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  return s;
}

std::string be32(uint32_t v) {
  return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

// A PNG chunk (length, type, data, CRC; the CRC is left zero: the header is refused before it counts).
std::string png_chunk(const std::string& type, const std::string& data) {
  return be32(uint32_t(data.size())) + type + data + be32(0);
}

constexpr uint64_t k2to40 = uint64_t(1) << 40;

std::string ply_header(const std::string& format, uint64_t vertices) {
  std::string h = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) + "\n";
  for (const char* p : {"x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1", "scale_2",
                        "rot_0", "rot_1", "rot_2", "rot_3"})
    h += std::string("property float ") + p + "\n";
  return h + "end_header\n";
}

TEST(BoundedAllocation, PlyHeaderClaiming2To40VerticesIsRefused) {
  const fs::path dir = cine::test::scratch_dir("bounded_ply");
  for (const std::string format : {"binary_little_endian", "binary_big_endian", "ascii"}) {
    const fs::path path = dir / (format + ".ply");
    write(path, ply_header(format, k2to40) + std::string(56, '\0'));
    auto scene = cine::read_splat_ply(path);
    ASSERT_FALSE(scene) << format;
    EXPECT_NE(scene.message().find(path.string()), std::string::npos) << scene.message();
    EXPECT_NE(scene.message().find("promises 1099511627776 rows"), std::string::npos) << scene.message();
  }
}

TEST(BoundedAllocation, ColmapCountsPastTheFileEndAreRefused) {
  const fs::path dir = cine::test::scratch_dir("bounded_colmap");
  // cameras.bin claiming 2^40 cameras, with one camera's bytes behind the count.
  write(dir / "cameras.bin", le(k2to40) + le<uint32_t>(1) + le<int32_t>(1) + le<uint64_t>(64) + le<uint64_t>(48) +
                                 std::string(32, '\0'));
  write(dir / "images.bin", le<uint64_t>(0));
  write(dir / "points3D.bin", le<uint64_t>(0));
  auto model = cine::read_colmap_model(dir);
  ASSERT_FALSE(model);
  EXPECT_NE(model.message().find((dir / "cameras.bin").string()), std::string::npos) << model.message();
  EXPECT_NE(model.message().find("1099511627776 cameras are declared"), std::string::npos) << model.message();

  // A valid camera, then points3D.bin claiming 2^40 points.
  write(dir / "cameras.bin", le<uint64_t>(1) + le<uint32_t>(1) + le<int32_t>(1) + le<uint64_t>(64) +
                                 le<uint64_t>(48) + std::string(32, '\0'));
  write(dir / "points3D.bin", le(k2to40) + std::string(64, '\0'));
  model = cine::read_colmap_model(dir);
  ASSERT_FALSE(model);
  EXPECT_NE(model.message().find((dir / "points3D.bin").string()), std::string::npos) << model.message();
  EXPECT_NE(model.message().find("1099511627776 points are declared"), std::string::npos) << model.message();
}

TEST(BoundedAllocation, ImageClaimingAMillionByAMillionPixelsIsRefused) {
  const fs::path dir = cine::test::scratch_dir("bounded_image");
  const fs::path path = dir / "huge.png";
  // IHDR: 1e6 x 1e6, 8-bit RGB; a token IDAT.
  const std::string ihdr = be32(1000000) + be32(1000000) + std::string{8, 2, 0, 0, 0};
  write(path, std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", std::string(16, '\0')) +
                  png_chunk("IEND", ""));
  auto image = cine::read_image(path);
  ASSERT_FALSE(image);
  EXPECT_NE(image.message().find(path.string()), std::string::npos) << image.message();
  EXPECT_NE(image.message().find("1000000 x 1000000 pixels"), std::string::npos) << image.message();

  // The bound is the file's: a real image of its size still loads.
  cine::Image small(64, 32, 3, 0.5f);
  ASSERT_TRUE(cine::write_png(dir / "small.png", small));
  auto back = cine::read_image(dir / "small.png");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->width, 64);
  EXPECT_EQ(back->height, 32);
}

}  // namespace

namespace {

// Found by fuzz_image (tests/data/fuzz/image/idat_claims_600mb.png): a valid 3 x 2 PNG header, then
// an IDAT chunk whose length says 637,534,225 bytes in a 180-byte file; stb sized its buffer from
// that length before reading. Now refused from the chunk list before stb runs.
TEST(ImageFuzzRegression, PngChunkClaimingMoreThanTheFileIsRefused) {
  const auto path = cine::test::source_path("tests/data/fuzz/image/idat_claims_600mb.png");
  auto image = cine::read_image(path);
  ASSERT_FALSE(image);
  EXPECT_NE(image.message().find(path.string()), std::string::npos) << image.message();
  EXPECT_NE(image.message().find("PNG chunk 'IDAT' claims 637534225 bytes"), std::string::npos) << image.message();
}

}  // namespace
