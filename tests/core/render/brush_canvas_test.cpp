// A brush stroke projects the scene once (brush_canvas) and dabs on it: each dab selects what
// brush_select selects for the same disc, and a stroke's dabs select the union, with and without
// `through`. A blob of 3,000 Gaussians seen from a 3/4 view.
#include <gtest/gtest.h>

#include "cine/render/pick.h"
#include "core/physics/physics_scenes.h"

namespace {

std::vector<uint32_t> listed(const std::vector<uint8_t>& chosen) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < chosen.size(); ++i)
    if (chosen[i]) out.push_back(uint32_t(i));
  return out;
}

TEST(BrushCanvas, DabsSelectWhatBrushSelectSelects) {
  const auto scene = cine::test::blob_scene(3000, 11, {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, -3.5f);
  const auto cam = cine::Camera::look_at({1.8f, 1.4f, 1.2f}, {0, 0, 0}, {0, 0, 1}, 40.f, 160, 120);
  for (bool through : {false, true}) {
    cine::BrushOptions o;
    o.through = through;
    const cine::BrushCanvas canvas = cine::brush_canvas(scene, cam, o);
    std::vector<uint8_t> stroke(scene.size(), 0);
    std::vector<uint32_t> united;
    const float discs[][3] = {{80, 60, 6}, {95, 52, 10.5f}, {20, 20, 4}, {150, 110, 30}, {2, 118, 1}};
    for (const auto& d : discs) {
      std::vector<uint8_t> one(scene.size(), 0);
      cine::brush_dab(canvas, d[0], d[1], d[2], one);
      const auto expect = cine::brush_select(scene, cam, d[0], d[1], d[2], o);
      EXPECT_EQ(listed(one), expect) << "disc " << d[0] << "," << d[1] << " r " << d[2] << " through " << through;
      cine::brush_dab(canvas, d[0], d[1], d[2], stroke);
      united.insert(united.end(), expect.begin(), expect.end());
    }
    std::sort(united.begin(), united.end());
    united.erase(std::unique(united.begin(), united.end()), united.end());
    EXPECT_EQ(listed(stroke), united);
    EXPECT_GT(united.size(), 20u);  // the discs over the blob select something
  }
}

}  // namespace
