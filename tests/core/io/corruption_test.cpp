// Readers under damaged input: every truncation and many random byte changes of small valid files
// must give either a scene or an error naming the file, never a crash or a huge allocation.
// (Run under -fsanitize=address,undefined to catch what does not crash outright.)
#include <gtest/gtest.h>

#include <random>

#include "cine/dataset/colmap.h"
#include "cine/dataset/dataset.h"
#include "cine/log.h"
#include "cine/io/splat_io.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"

namespace cine {
namespace {

namespace fs = std::filesystem;

void expect_named_error_or_ok(const Result<SplatScene>& r, const std::string& name) {
  if (!r.ok()) {
    EXPECT_NE(r.message().find(name), std::string::npos) << r.message();
  }
}

std::string mutate(std::string bytes, std::mt19937& rng, size_t skip_prefix) {
  std::uniform_int_distribution<size_t> pos(skip_prefix, bytes.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), count(1, 4);
  for (int k = count(rng); k > 0; --k) bytes[pos(rng)] = char(byte(rng));
  return bytes;
}

TEST(Corruption, PlyTruncationsAndMutations) {
  const auto dir = test::scratch_dir("corrupt_ply");
  log::set_level(log::Level::quiet);
  const SplatScene s = test::random_scene(5, 1);
  std::mt19937 rng(11);
  for (const char* format : {"binary_little_endian", "binary_big_endian", "ascii"}) {
    // Faces before the vertices; nothing after them, so every binary prefix must fail. (An ASCII
    // prefix that cuts the last number short is still a valid file.)
    test::PlyLayout layout{format, false, true, true, true, false};
    const bool ascii = std::string(format) == "ascii";
    const std::string good = test::write_test_ply(s, layout);
    const fs::path p = dir / (std::string(format) + ".ply");
    for (size_t n = 0; n < good.size(); n += 1 + n % 5) {  // most prefixes, fewer reads
      test::write_bytes(p, good.substr(0, n));
      auto r = read_splat_file(p);
      if (!ascii || n < good.find("end_header") + 11) {
        EXPECT_FALSE(r.ok()) << format << " prefix " << n;
      }
      expect_named_error_or_ok(r, p.filename().string());
    }
    for (int i = 0; i < 300; ++i) {
      test::write_bytes(p, mutate(good, rng, 0));
      expect_named_error_or_ok(read_splat_file(p), p.filename().string());
    }
  }
  log::set_level(log::Level::info);
}

TEST(Corruption, CompressedAndDotSplatMutations) {
  CINE_REQUIRE_SHARED(guitar, "ply/guitar.compressed.ply");
  const auto dir = test::scratch_dir("corrupt_compressed");
  log::set_level(log::Level::quiet);
  // The header and the first chunks and vertices of the real file: a small compressed PLY.
  std::string bytes = test::read_bytes(guitar);
  const size_t header = bytes.find("end_header\n") + 11;
  std::string small = test::replace_first(
      test::replace_first(bytes.substr(0, header), "element chunk 355", "element chunk 1"), "element vertex 90854",
      "element vertex 200");
  small += bytes.substr(header, 18 * 4) + bytes.substr(header + 355 * 18 * 4, 200 * 16);
  const fs::path p = dir / "small.compressed.ply";
  test::write_bytes(p, small);
  auto ok = read_splat_file(p);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(ok->size(), 200u);
  std::mt19937 rng(5);
  for (int i = 0; i < 300; ++i) {
    test::write_bytes(p, mutate(small, rng, 0));
    expect_named_error_or_ok(read_splat_file(p), "small.compressed.ply");
  }
  const fs::path q = dir / "s.splat";
  ASSERT_TRUE(write_splat_file(q, test::random_scene(8, 0)).ok());
  const std::string splat = test::read_bytes(q);
  for (int i = 0; i < 300; ++i) {
    test::write_bytes(q, mutate(splat, rng, 0).substr(0, size_t(rng() % 300)));
    expect_named_error_or_ok(read_splat_file(q), "s.splat");
  }
  log::set_level(log::Level::info);
}

TEST(Corruption, ColmapTruncationsAndMutations) {
  CINE_REQUIRE_SHARED(root, "colmap/house23");
  const auto dir = test::scratch_dir("corrupt_colmap");
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) fs::copy_file(root / "sparse/0" / f, dir / f);
  std::mt19937 rng(3);
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    const std::string good = test::read_bytes(root / "sparse/0" / f);
    for (int i = 0; i < 25; ++i) {
      test::write_bytes(dir / f, good.substr(0, size_t(rng() % good.size())));
      auto m = read_colmap_model(dir);
      ASSERT_FALSE(m.ok()) << f;
      EXPECT_NE(m.message().find(f), std::string::npos) << m.message();
    }
    for (int i = 0; i < 25; ++i) {
      test::write_bytes(dir / f, mutate(good, rng, 0));
      auto m = read_colmap_model(dir);
      if (!m.ok()) {
        EXPECT_NE(m.message().find(f), std::string::npos) << m.message();
      }
    }
    test::write_bytes(dir / f, good);
  }
}

TEST(Corruption, TransformsJsonMutations) {
  const auto dir = test::scratch_dir("corrupt_json");
  log::set_level(log::Level::quiet);
  const std::string good = R"({"fl_x": 10, "w": 8, "h": 6, "frames": [
    {"file_path": "a.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]}]})";
  ASSERT_TRUE(write_png(dir / "a.png", Image(8, 6, 3, 0.5f)).ok());
  std::mt19937 rng(9);
  std::uniform_int_distribution<size_t> pos(0, good.size() - 1);
  const std::string alphabet = "{}[]\",:0123456789.-eE \nabcnulltrue";
  for (int i = 0; i < 300; ++i) {
    std::string j = good;
    j[pos(rng)] = alphabet[rng() % alphabet.size()];
    std::ofstream(dir / "transforms.json") << j;
    auto d = load_dataset(dir);
    if (!d.ok()) {
      EXPECT_NE(d.message().find("transforms.json"), std::string::npos) << d.message();
    }
  }
  log::set_level(log::Level::info);
}

}  // namespace
}  // namespace cine
