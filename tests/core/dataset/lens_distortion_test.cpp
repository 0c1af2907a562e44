#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "cine/dataset/colmap.h"
#include "cine/dataset/lens_distortion.h"

namespace cine {
namespace {

using Kind = LensDistortion::Kind;

// A COLMAP camera of `model` with its parameters, 640 x 480.
ColmapCamera colmap_camera(const std::string& model, std::vector<double> params) {
  ColmapCamera c;
  c.id = 1, c.model = model, c.width = 640, c.height = 480, c.params = std::move(params);
  return c;
}

// Each model's distortion as COLMAP's models.h writes it (normalised coordinates in, distorted out).
Eigen::Vector2d colmap_formula(const ColmapCamera& c, Eigen::Vector2d u) {
  const auto& p = c.params;
  const double x = u.x(), y = u.y(), r2 = x * x + y * y, r = std::sqrt(r2);
  auto fisheye = [&](double k1, double k2, double k3, double k4) {
    const double th = std::atan(r), t2 = th * th;
    const double thd = th * (1 + k1 * t2 + k2 * t2 * t2 + k3 * t2 * t2 * t2 + k4 * t2 * t2 * t2 * t2);
    return Eigen::Vector2d(x * thd / r, y * thd / r);
  };
  if (c.model == "SIMPLE_RADIAL") return u * (1 + p[3] * r2);
  if (c.model == "RADIAL") return u * (1 + p[3] * r2 + p[4] * r2 * r2);
  if (c.model == "OPENCV" || c.model == "FULL_OPENCV") {
    const double k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7];
    double radial = 1 + k1 * r2 + k2 * r2 * r2;
    if (c.model == "FULL_OPENCV")
      radial = (radial + p[8] * r2 * r2 * r2) / (1 + p[9] * r2 + p[10] * r2 * r2 + p[11] * r2 * r2 * r2);
    return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + 2 * p2 * x * y + p1 * (r2 + 2 * y * y)};
  }
  if (c.model == "OPENCV_FISHEYE") return fisheye(p[4], p[5], p[6], p[7]);
  if (c.model == "SIMPLE_RADIAL_FISHEYE") return fisheye(p[3], 0, 0, 0);
  if (c.model == "RADIAL_FISHEYE") return fisheye(p[3], p[4], 0, 0);
  return u;
}

std::vector<ColmapCamera> distorted_cameras() {
  return {colmap_camera("SIMPLE_RADIAL", {500, 320, 240, -0.12}),
          colmap_camera("RADIAL", {520, 318, 243, -0.2, 0.05}),
          colmap_camera("OPENCV", {510, 505, 322, 238, -0.25, 0.08, 0.001, -0.0015}),
          colmap_camera("FULL_OPENCV", {510, 505, 322, 238, 0.1, -0.05, 0.0005, 0.001, 0.01, 0.2, -0.02, 0.005}),
          colmap_camera("OPENCV_FISHEYE", {300, 300, 320, 240, 0.02, -0.01, 0.003, -0.0005}),
          colmap_camera("SIMPLE_RADIAL_FISHEYE", {300, 320, 240, -0.03}),
          colmap_camera("RADIAL_FISHEYE", {310, 320, 240, -0.02, 0.004})};
}

TEST(LensDistortion, ColmapModelsMatchTheirForwardFormulas) {
  for (const ColmapCamera& c : distorted_cameras()) {
    auto lens = colmap_lens(c);
    ASSERT_TRUE(lens.ok()) << lens.message();
    EXPECT_FALSE(lens->lens.is_identity()) << c.model;
    for (double x = -0.6; x <= 0.6; x += 0.15)
      for (double y = -0.45; y <= 0.45; y += 0.15) {
        const Eigen::Vector2d want = colmap_formula(c, {x, y});
        EXPECT_LT((distort(lens->lens, {x, y}) - want).norm(), 1e-12) << c.model << " at " << x << ", " << y;
      }
  }
  auto pinhole = colmap_lens(colmap_camera("PINHOLE", {500, 501, 320, 240}));
  ASSERT_TRUE(pinhole.ok());
  EXPECT_TRUE(pinhole->lens.is_identity());
  auto fov = colmap_lens(colmap_camera("FOV", {500, 500, 320, 240, 0.9}));
  ASSERT_FALSE(fov.ok());
  EXPECT_NE(fov.message().find("camera 1 uses the camera model FOV, which is not supported"), std::string::npos)
      << fov.message();
}

// Every pixel centre of a grid undistorts and distorts back to itself, and undistorted points
// distort and undistort back, to 1e-6 px.
TEST(LensDistortion, PointsRoundTripToAMicroPixel) {
  for (const ColmapCamera& c : distorted_cameras()) {
    auto cam = colmap_lens(c);
    ASSERT_TRUE(cam.ok()) << cam.message();
    const Intrinsics& in = cam->intrinsics;
    double worst = 0;
    for (double v = 0.5; v < c.height; v += 16)
      for (double u = 0.5; u < c.width; u += 16) {
        const Eigen::Vector2d xd((u - in.cx) / in.fx, (v - in.cy) / in.fy);
        const auto x = undistort(cam->lens, xd);
        ASSERT_TRUE(x.has_value()) << c.model << " pixel " << u << ", " << v;
        const Eigen::Vector2d back = distort(cam->lens, *x);
        worst = std::max(worst, std::hypot(in.fx * (back.x() - xd.x()), in.fy * (back.y() - xd.y())));
        const auto again = undistort(cam->lens, distort(cam->lens, *x));
        ASSERT_TRUE(again.has_value());
        worst = std::max(worst, std::hypot(in.fx * (again->x() - x->x()), in.fy * (again->y() - x->y())));
      }
    EXPECT_LT(worst, 1e-6) << c.model;
  }
}

TEST(LensDistortion, InverseFailsBeyondTheFold) {
  LensDistortion barrel;
  barrel.kind = Kind::radial_tangential;
  barrel.k[0] = -0.5;  // r (1 - r²/2) peaks at r = sqrt(2/3), r_d = 0.544: nothing maps beyond it
  EXPECT_TRUE(undistort(barrel, {0.5, 0}).has_value());
  EXPECT_FALSE(undistort(barrel, {0.6, 0}).has_value());
  LensDistortion fisheye;
  fisheye.kind = Kind::fisheye;
  EXPECT_TRUE(undistort(fisheye, {1.4, 0}).has_value());    // θ = 1.4 rad: in front of the camera
  EXPECT_FALSE(undistort(fisheye, {1.7, 0}).has_value());   // θ > 90°: behind it, no pinhole ray
}

// A colour pattern on the plane z = 1 (normalised coordinates), what a pinhole would see: a period
// of about 30 pixels at the photo's focal length `f` (less where a fisheye compresses its border),
// so that bilinear resampling is visibly inexact but good.
float pattern(double x, double y, int c, double f) {
  const double w = 0.2 * f;
  return float(0.5 + 0.4 * std::sin(w * x + 2.0 * c) * std::cos(0.9 * w * y - 1.0 * c) + 0.1 * std::sin(0.2 * w * x * y));
}

// The photo a distorted camera takes of the pattern: each pixel centre undistorted, then sampled.
Image photo(const DistortedCamera& cam) {
  const Intrinsics& in = cam.intrinsics;
  Image im(in.width, in.height, 3);
  for (int py = 0; py < in.height; ++py)
    for (int px = 0; px < in.width; ++px) {
      const auto x = undistort(cam.lens, {(px + 0.5 - in.cx) / in.fx, (py + 0.5 - in.cy) / in.fy});
      for (int c = 0; c < 3; ++c) im.at(px, py, c) = x ? pattern(x->x(), x->y(), c, in.fx) : 0.f;
    }
  return im;
}

// PSNR of `image` against the pattern seen by the pinhole `in`, over pixels with valid = 1.
double psnr_against_pattern(const Image& image, const Intrinsics& in, double f, const Image* valid,
                            double* valid_fraction) {
  double se = 0;
  size_t n = 0;
  for (int py = 0; py < in.height; ++py)
    for (int px = 0; px < in.width; ++px) {
      if (valid && valid->at(px, py, 0) < 1.f) continue;
      const double x = (px + 0.5 - in.cx) / in.fx, y = (py + 0.5 - in.cy) / in.fy;
      for (int c = 0; c < 3; ++c) se += std::pow(image.at(px, py, c) - pattern(x, y, c, f), 2);
      ++n;
    }
  if (valid_fraction) *valid_fraction = double(n) / (double(in.width) * in.height);
  return -10 * std::log10(se / (3.0 * std::max<size_t>(n, 1)));
}

TEST(LensDistortion, UndistortedImageMatchesThePinholeView) {
  for (const ColmapCamera& c : distorted_cameras()) {
    auto cam = colmap_lens(c);
    ASSERT_TRUE(cam.ok()) << cam.message();
    const Image distorted = photo(*cam);
    const auto pinhole = undistorted_intrinsics(*cam);
    ASSERT_TRUE(pinhole.has_value()) << c.model;
    EXPECT_EQ(pinhole->width, c.width);
    Image valid;
    const auto t0 = std::chrono::steady_clock::now();
    const Image undistorted = undistort_image(distorted, *cam, *pinhole, &valid);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double fraction = 0;
    const double score = psnr_against_pattern(undistorted, *pinhole, cam->intrinsics.fx, &valid, &fraction);
    // The new intrinsics keep the photo's border as the image border: (almost) nothing is invalid.
    EXPECT_GT(fraction, 0.995) << c.model;
    EXPECT_GT(score, 35.0) << c.model;
    // Reading the photo as if it were the pinhole image is far off: the comparison can fail.
    EXPECT_LT(psnr_against_pattern(distorted, *pinhole, cam->intrinsics.fx, nullptr, nullptr), score - 10) << c.model;
    std::printf("%-22s PSNR %.1f dB over %.2f%% valid pixels, undistort %.1f ms at %dx%d\n", c.model.c_str(), score,
                100 * fraction, ms, c.width, c.height);
  }
}

TEST(LensDistortion, PixelsOutsideThePhotoAreInvalid) {
  auto cam = colmap_lens(colmap_camera("OPENCV", {510, 505, 322, 238, -0.25, 0.08, 0.001, -0.0015}));
  ASSERT_TRUE(cam.ok());
  // A pinhole wider than the inner rectangle: its corners see past the photo's border.
  Intrinsics wide = *undistorted_intrinsics(*cam);
  wide.fx *= 0.7, wide.fy *= 0.7, wide.cx = 320, wide.cy = 240;
  Image valid;
  const Image out = undistort_image(photo(*cam), *cam, wide, &valid);
  EXPECT_EQ(valid.at(0, 0, 0), 0.f);
  EXPECT_EQ(out.at(0, 0, 1), 0.f);
  EXPECT_EQ(valid.at(320, 240, 0), 1.f);
  double fraction = 0;
  EXPECT_GT(psnr_against_pattern(out, wide, cam->intrinsics.fx, &valid, &fraction), 35.0);
  EXPECT_LT(fraction, 0.99);
  EXPECT_GT(fraction, 0.5);
}

}  // namespace
}  // namespace cine
