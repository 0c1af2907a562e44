// Masks (a masks/ folder in COLMAP's naming, a frame's mask_path) and alpha as loss weights or as
// the background; size mismatches name both files.
#include <gtest/gtest.h>

#include <fstream>

#include "cine/dataset/dataset.h"
#include "test_support.h"

namespace cine {
namespace {

namespace fs = std::filesystem;

// An instant-ngp folder with one 8x6 frame: colour (0.2, 0.4, 0.6), alpha 1 except its top row 0.
fs::path make_capture(const std::string& name, const std::string& frame_extra = "") {
  const fs::path dir = test::scratch_dir(name);
  fs::create_directories(dir / "images");
  Image im(8, 6, 4);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) {
      im.at(x, y, 0) = 0.2f, im.at(x, y, 1) = 0.4f, im.at(x, y, 2) = 0.6f;
      im.at(x, y, 3) = y == 0 ? 0.f : 1.f;
    }
  EXPECT_TRUE(write_png(dir / "images" / "a.png", im).ok());
  std::ofstream(dir / "transforms.json") << R"({"fl_x": 10.0, "w": 8, "h": 6, "frames": [{"file_path": "images/a.png", )"
                                         << frame_extra
                                         << R"("transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]}]})";
  return dir;
}

// A mask keeping the left half (x < 4) of an 8x6 image, grey, `w` x `h`.
void write_mask(const fs::path& path, int w = 8, int h = 6) {
  fs::create_directories(path.parent_path());
  Image m(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at(x, y, 0) = x < 4 ? 1.f : 0.f;
  ASSERT_TRUE(write_png(path, m).ok());
}

TEST(DatasetMasks, ColmapStyleMaskTakesNoLossAndAlphaIsComposited) {
  const fs::path dir = make_capture("masks_colmap");
  write_mask(dir / "masks" / "a.png.png");  // COLMAP: <image name>.png
  auto d = load_dataset(dir);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->views[0].mask_path, fs::absolute(dir / "masks" / "a.png.png").lexically_normal());
  auto v = load_view(*d, d->views[0]);
  ASSERT_TRUE(v.ok()) << v.message();
  ASSERT_EQ(v->weight.width, 8);
  EXPECT_EQ(v->weight.at(1, 3, 0), 1.f);
  EXPECT_EQ(v->weight.at(6, 3, 0), 0.f);
  EXPECT_EQ(v->weight.at(1, 0, 0), 1.f);                 // alpha 0, but alpha trains to the background by default
  EXPECT_NEAR(v->image.at(1, 0, 0), 1.f, 1e-6);          // ... so the top row is white
  EXPECT_NEAR(v->image.at(6, 3, 0), 0.2f, 3e-3);         // masked pixels keep their colour (it takes no loss)
}

TEST(DatasetMasks, BackgroundModeAndAlphaAsWeights) {
  const fs::path dir = make_capture("masks_background");
  write_mask(dir / "masks" / "a.png");  // nerfstudio: the image's stem
  DatasetOptions opt;
  opt.masks = MaskUse::background;
  opt.alpha = MaskUse::ignore;
  auto d = load_dataset(dir, opt);
  ASSERT_TRUE(d.ok()) << d.message();
  auto v = load_view(*d, d->views[0]);
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_NEAR(v->image.at(6, 3, 2), 1.f, 1e-6);   // masked out: trained to the (white) background
  EXPECT_NEAR(v->image.at(1, 3, 2), 0.6f, 3e-3);
  ASSERT_EQ(v->weight.width, 8);
  EXPECT_EQ(v->weight.at(6, 3, 0), 1.f);          // ... with full weight
  EXPECT_EQ(v->weight.at(1, 0, 0), 0.f);          // transparent: no loss
  EXPECT_EQ(v->weight.at(1, 1, 0), 1.f);
}

TEST(DatasetMasks, FrameMaskPathAndSizeMismatchNameTheFiles) {
  const fs::path dir = make_capture("masks_frame", R"("mask_path": "m/a_mask.png", )");
  write_mask(dir / "m" / "a_mask.png", 4, 3);
  auto d = load_dataset(dir);
  ASSERT_TRUE(d.ok()) << d.message();
  auto v = load_view(*d, d->views[0]);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.message().find("a_mask.png: mask is 4x3 but its image " + (dir / "images" / "a.png").string() + " is 8x6"),
            std::string::npos) << v.message();

  const fs::path missing = make_capture("masks_frame_missing", R"("mask_path": "m/none.png", )");
  auto m = load_dataset(missing);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.message().find("transforms.json: /frames/0/mask_path: mask "), std::string::npos) << m.message();
  EXPECT_NE(m.message().find("none.png does not exist"), std::string::npos) << m.message();
}

}  // namespace
}  // namespace cine
