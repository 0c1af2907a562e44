// The CPU reference renderer against closed forms: every expected value below is computed from
// the 3DGS formulas (EWA projection, +0.3 dilation, alpha = min(0.99, o exp(power)), ...) in double
// precision inside the test, independently of the implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/LU>
#include <cstring>

#include "cine/render/raster_cpu.h"
#include "cine/sh.h"

namespace cine {
namespace {

// Camera at the origin looking down +z (OpenCV axes), square image of `size` pixels.
Camera axis_camera(int size, float f, float c) {
  Camera cam;
  cam.width = cam.height = size;
  cam.fx = cam.fy = f;
  cam.cx = cam.cy = c;
  return cam;
}

// Appends one SH-degree-0 Gaussian with the given colour (after SH: rgb = C0 dc + 0.5).
void add_splat(SplatScene& s, Eigen::Vector3f pos, Eigen::Vector3f scale, float opacity,
               Eigen::Vector3f rgb, Eigen::Vector4f quat = Eigen::Vector4f(1, 0, 0, 0)) {
  const size_t i = s.size();
  s.resize(i + 1, s.sh_degree);
  for (int k = 0; k < 3; ++k) {
    s.positions[3 * i + k] = pos[k];
    s.log_scales[3 * i + k] = std::log(scale[k]);
  }
  quat.normalize();
  for (int k = 0; k < 4; ++k) s.rotations[4 * i + k] = quat[k];
  s.opacity_logits[i] = std::log(opacity / (1.f - opacity));
  const int K = s.sh_per_channel();
  for (int c = 0; c < 3; ++c) s.sh[(i * 3 + c) * K] = float((double(rgb[c]) - 0.5) / cine::kShC0Double);
}

// A single isotropic Gaussian on the optical axis: 65 x 65 image, cx = 32.5 (the image centre in
// Camera's convention) so the centre lands on pixel (32, 32). Its 2D variance is
// (f sigma / z)^2 + 0.3 = 3.7 + 0.3 = 4 px^2, so 1 sigma is exactly 2 pixels.
struct SingleSplat {
  SplatScene scene;
  Camera camera = axis_camera(65, 100.f, 32.5f);
  float z = 5.f, opacity = 0.8f;
  Eigen::Vector3f rgb{0.9f, 0.5f, 0.2f};
  SingleSplat() {
    const float sigma = float(std::sqrt(3.7) * 5.0 / 100.0);
    add_splat(scene, {0, 0, z}, Eigen::Vector3f::Constant(sigma), opacity, rgb);
  }
};

TEST(RasterCpu, ProjectsOpticalAxisToReferencePixelCentre) {
  SingleSplat t;
  const ProjectedSplat p = project_splat(t.scene, 0, t.camera);
  ASSERT_TRUE(p.visible());
  EXPECT_FLOAT_EQ(p.mean2d[0], 32.f);  // = ndc2Pix(0, 65) = (65 - 1) / 2
  EXPECT_FLOAT_EQ(p.mean2d[1], 32.f);
  EXPECT_NEAR(p.cov2d[0], 4.0, 1e-5);
  EXPECT_NEAR(p.cov2d[1], 0.0, 1e-6);
  EXPECT_NEAR(p.cov2d[2], 4.0, 1e-5);
  EXPECT_NEAR(p.conic[0], 0.25, 1e-6);
  EXPECT_NEAR(p.conic[2], 0.25, 1e-6);
  // lambda = mid + sqrt(max(0.1, mid^2 - det)) = 4 + sqrt(0.1): radius ceil(3 * 2.0777) = 7, not 6.
  EXPECT_EQ(p.radius, 7);
  EXPECT_FLOAT_EQ(p.depth, 5.f);
  EXPECT_NEAR(p.opacity, 0.8, 1e-6);
  // Tiles: x in [(32 - 7) / 16, (32 + 7 + 15) / 16) = [1, 3), clamped to the 5 x 5 grid.
  EXPECT_EQ(p.tile_min[0], 1);
  EXPECT_EQ(p.tile_max[0], 3);
  // Half a pixel off-centre principal point (cx = W/2 on an even image) as the reference does it:
  const Camera even = axis_camera(64, 100.f, 32.f);
  EXPECT_FLOAT_EQ(project_splat(t.scene, 0, even).mean2d[0], 31.5f);  // ((0 + 1) 64 - 1) / 2
}

TEST(RasterCpu, SingleIsotropicGaussianCentreAndOneSigma) {
  SingleSplat t;
  RenderOptions opt;
  opt.background = {0.1f, 0.2f, 0.3f};
  const RenderResult r = render_cpu(t.scene, t.camera, opt);
  const double a0 = 0.8;                    // centre: power 0
  const double a1 = 0.8 * std::exp(-0.5);   // 1 sigma = 2 px along x: power = -0.5 * 4 / 4
  const double ad = 0.8 * std::exp(-0.25);  // (1, 1) off: power = -0.5 (1 + 1) / 4
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(r.color.at(32, 32, c), t.rgb[c] * a0 + (1 - a0) * opt.background[c], 1e-6);
    EXPECT_NEAR(r.color.at(34, 32, c), t.rgb[c] * a1 + (1 - a1) * opt.background[c], 1e-6);
    EXPECT_NEAR(r.color.at(32, 30, c), t.rgb[c] * a1 + (1 - a1) * opt.background[c], 1e-6);
    EXPECT_NEAR(r.color.at(33, 33, c), t.rgb[c] * ad + (1 - ad) * opt.background[c], 1e-6);
  }
  EXPECT_NEAR(r.alpha.at(32, 32, 0), a0, 1e-6);
  EXPECT_NEAR(r.alpha.at(34, 32, 0), a1, 1e-6);
  EXPECT_NEAR(r.depth.at(32, 32, 0), 5.0 * a0, 1e-5);  // sum z alpha T
  // Far corner: nothing, exactly the background.
  EXPECT_EQ(r.color.at(0, 0, 2), opt.background[2]);
  EXPECT_EQ(r.alpha.at(0, 0, 0), 0.f);

  opt.normalize_depth = true;
  const RenderResult n = render_cpu(t.scene, t.camera, opt);
  EXPECT_NEAR(n.depth.at(34, 32, 0), 5.0, 1e-5);
  EXPECT_EQ(n.depth.at(0, 0, 0), 0.f);
}

// Hand-built J W Sigma W^T J^T for a rotated, anisotropic, off-axis Gaussian seen by a rotated camera.
TEST(RasterCpu, RotatedAnisotropicCovarianceIsJWSigmaWtJt) {
  const Camera cam = Camera::look_at({0.5f, -4.f, 1.f}, {0.2f, 0.3f, 0.1f}, {0, 0, 1}, 50.f, 96, 80);
  SplatScene s;
  const Eigen::Vector3f pos(0.4f, 0.5f, 0.3f), scale(0.3f, 0.05f, 0.12f);
  // 40 degrees about the axis (1, 2, 3) / |.|.
  const double th = 40.0 * M_PI / 180.0, n = std::sqrt(14.0);
  const Eigen::Vector4f q(float(std::cos(th / 2)), float(std::sin(th / 2) / n), float(2 * std::sin(th / 2) / n),
                          float(3 * std::sin(th / 2) / n));
  add_splat(s, pos, scale, 0.7f, {0.3f, 0.6f, 0.9f}, q);
  const ProjectedSplat p = project_splat(s, 0, cam);
  ASSERT_TRUE(p.visible());

  using M3 = Eigen::Matrix3d;
  // Rotation matrix of (w, x, y, z), written out.
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  M3 Rq;
  Rq << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z),
      1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  const Eigen::Vector3d sd = scale.cast<double>();
  const M3 Sigma = Rq * sd.cwiseProduct(sd).asDiagonal() * Rq.transpose();
  const M3 W = cam.R.cast<double>();
  const Eigen::Vector3d t = W * pos.cast<double>() + cam.t.cast<double>();
  Eigen::Matrix<double, 2, 3> J;
  J << cam.fx / t.z(), 0, -cam.fx * t.x() / (t.z() * t.z()), 0, cam.fy / t.z(), -cam.fy * t.y() / (t.z() * t.z());
  Eigen::Matrix2d cov = J * W * Sigma * W.transpose() * J.transpose();
  cov(0, 0) += 0.3;
  cov(1, 1) += 0.3;
  EXPECT_NEAR(p.cov2d[0], cov(0, 0), 1e-4 * cov(0, 0));
  EXPECT_NEAR(p.cov2d[1], cov(0, 1), 1e-4 * cov(0, 0));
  EXPECT_NEAR(p.cov2d[2], cov(1, 1), 1e-4 * cov(1, 1));
  EXPECT_GT(std::abs(cov(0, 1)), 0.1 * std::sqrt(cov(0, 0) * cov(1, 1)));  // really anisotropic + rotated
  const Eigen::Matrix2d conic = cov.inverse();
  EXPECT_NEAR(p.conic[0], conic(0, 0), 1e-4 * conic(0, 0));
  EXPECT_NEAR(p.conic[1], conic(0, 1), 1e-4 * conic(0, 0));
  EXPECT_NEAR(p.conic[2], conic(1, 1), 1e-4 * conic(1, 1));
  const double u = cam.fx * t.x() / t.z() + cam.cx - 0.5, v = cam.fy * t.y() / t.z() + cam.cy - 0.5;
  EXPECT_NEAR(p.mean2d[0], u, 1e-4);
  EXPECT_NEAR(p.mean2d[1], v, 1e-4);
  const double mid = 0.5 * (cov(0, 0) + cov(1, 1)), det = cov.determinant();
  EXPECT_EQ(p.radius, int(std::ceil(3 * std::sqrt(mid + std::sqrt(std::max(0.1, mid * mid - det))))));

  // A pixel 2 px right and 1 px down of the centre: alpha = 0.7 exp(-0.5 d^T conic d), d = mean - pixel.
  const RenderResult r = render_cpu(s, cam);
  const int px = int(std::lround(u)) + 2, py = int(std::lround(v)) + 1;
  const Eigen::Vector2d d(u - px, v - py);
  const double alpha = 0.7 * std::exp(-0.5 * d.dot(conic * d));
  ASSERT_GT(alpha, 1.0 / 255);
  EXPECT_NEAR(r.color.at(px, py, 1), 0.6 * alpha, 2e-5);
  EXPECT_NEAR(r.alpha.at(px, py, 0), alpha, 2e-5);
}

TEST(RasterCpu, JacobianUsesFrustumClampedMean) {
  // x/z = 0.6 is beyond 1.3 tan(fov_x / 2) = 1.3 * 32 / 100 = 0.416: J is taken at x/z = 0.416,
  // the centre still projects where it is (off-screen; the Gaussian is big enough to reach in).
  const Camera cam = axis_camera(64, 100.f, 32.f);
  SplatScene s;
  add_splat(s, {0.6f * 5, 0.f, 5.f}, {0.8f, 0.3f, 1.2f}, 0.9f, {1, 1, 1});
  const ProjectedSplat p = project_splat(s, 0, cam);
  ASSERT_TRUE(p.visible());
  EXPECT_NEAR(p.mean2d[0], 100.0 * 0.6 + 31.5, 1e-4);
  const double z = 5, tx = 0.416 * z, sx = 0.8, sz = 1.2, f = 100;
  const double j00 = f / z, j02 = -f * tx / (z * z);
  const double expected_xx = j00 * j00 * sx * sx + j02 * j02 * sz * sz + 0.3;
  EXPECT_NEAR(p.cov2d[0], expected_xx, 1e-4 * expected_xx);
  const double unclamped = j00 * j00 * sx * sx + std::pow(f * 0.6 * z / (z * z), 2) * sz * sz + 0.3;
  EXPECT_GT(std::abs(p.cov2d[0] - unclamped), 10.0);
}

TEST(RasterCpu, NearCullAndBehindCamera) {
  const Camera cam = axis_camera(32, 50.f, 16.f);
  SplatScene s;
  add_splat(s, {0, 0, 0.2f}, Eigen::Vector3f::Constant(0.01f), 0.9f, {1, 0, 0});   // z = 0.2: culled
  add_splat(s, {0, 0, -3.f}, Eigen::Vector3f::Constant(0.5f), 0.9f, {1, 0, 0});    // behind
  add_splat(s, {0, 0, 0.21f}, Eigen::Vector3f::Constant(0.01f), 0.9f, {1, 0, 0});  // just in front
  EXPECT_FALSE(project_splat(s, 0, cam).visible());
  EXPECT_FALSE(project_splat(s, 1, cam).visible());
  EXPECT_TRUE(project_splat(s, 2, cam).visible());
}

TEST(RasterCpu, FrontSplatDominatesRegardlessOfArrayOrder) {
  const Camera cam = axis_camera(33, 60.f, 16.5f);
  const float o_front = 0.7f, o_back = 0.9f;
  SplatScene front_first, back_first;
  const Eigen::Vector3f red(1, 0, 0), green(0, 1, 0);
  add_splat(front_first, {0, 0, 3}, Eigen::Vector3f::Constant(0.1f), o_front, red);
  add_splat(front_first, {0, 0, 6}, Eigen::Vector3f::Constant(0.2f), o_back, green);
  add_splat(back_first, {0, 0, 6}, Eigen::Vector3f::Constant(0.2f), o_back, green);
  add_splat(back_first, {0, 0, 3}, Eigen::Vector3f::Constant(0.1f), o_front, red);
  const RenderResult a = render_cpu(front_first, cam), b = render_cpu(back_first, cam);
  EXPECT_EQ(std::memcmp(a.color.pixels.data(), b.color.pixels.data(), a.color.pixels.size() * sizeof(float)), 0);
  // Centre pixel (16, 16): red alpha 0.7 first, green 0.9 behind it.
  EXPECT_NEAR(a.color.at(16, 16, 0), o_front, 1e-6);
  EXPECT_NEAR(a.color.at(16, 16, 1), o_back * (1 - o_front), 1e-6);
  EXPECT_NEAR(a.depth.at(16, 16, 0), 3 * o_front + 6 * o_back * (1 - o_front), 1e-5);
}

TEST(RasterCpu, AlphaClampMinimumAndEarlyStop) {
  const Camera cam = axis_camera(17, 40.f, 8.5f);  // centre pixel (8, 8)
  const Eigen::Vector3f bg(0.25f, 0.5f, 0.75f);
  RenderOptions opt;
  opt.background = bg;
  opt.keep_intermediates = true;
  {  // 0.99 clamp
    SplatScene s;
    add_splat(s, {0, 0, 2}, Eigen::Vector3f::Constant(0.05f), 0.9999f, {1, 1, 1});
    const RenderResult r = render_cpu(s, cam, opt);
    EXPECT_NEAR(r.alpha.at(8, 8, 0), 0.99, 1e-6);
    EXPECT_NEAR(r.color.at(8, 8, 0), 0.99 + 0.01 * bg[0], 1e-6);
  }
  {  // opacity below 1/255 never blends; just above it does at the centre only
    SplatScene s;
    add_splat(s, {0, 0, 2}, Eigen::Vector3f::Constant(0.05f), 1.f / 255 * 0.99f, {1, 1, 1});
    const RenderResult r = render_cpu(s, cam, opt);
    EXPECT_EQ(r.alpha.at(8, 8, 0), 0.f);
    EXPECT_EQ(r.color.at(8, 8, 1), bg[1]);
    SplatScene s2;
    add_splat(s2, {0, 0, 2}, Eigen::Vector3f::Constant(0.05f), 1.f / 255 * 1.01f, {1, 1, 1});
    const RenderResult r2 = render_cpu(s2, cam, opt);
    EXPECT_NEAR(r2.alpha.at(8, 8, 0), 1.01 / 255, 1e-7);
    EXPECT_EQ(r2.alpha.at(9, 8, 0), 0.f);  // exp(-0.5 / var) pushes it below 1/255
  }
  {  // five layers of alpha 0.95: T = 0.05, 0.0025, 1.25e-4, then 6.25e-6 < 1e-4 stops the pixel
    SplatScene s;
    const Eigen::Vector3f colours[5] = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {0, 0, 1}};
    for (int k = 0; k < 5; ++k) add_splat(s, {0, 0, 2.f + float(k)}, Eigen::Vector3f::Constant(0.05f * float(k + 1)), 0.95f, colours[k]);
    const RenderResult r = render_cpu(s, cam, opt);
    double T = 1, expected[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) expected[c] += colours[k][c] * 0.95 * T;
      T *= 0.05;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.color.at(8, 8, c), expected[c] + T * bg[c], 1e-6) << c;
    EXPECT_NEAR(r.final_t.at(8, 8, 0), 1.25e-4, 1e-9);
    EXPECT_EQ(r.last_contributor[8 * 17 + 8], 3u);  // the blue layers were never blended
  }
}

TEST(RasterCpu, EmptySceneIsBackground) {
  const Camera cam = axis_camera(20, 30.f, 10.f);
  RenderOptions opt;
  opt.background = {0.2f, 0.4f, 0.6f};
  const RenderResult r = render_cpu(SplatScene{}, cam, opt);
  ASSERT_EQ(r.color.width, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(r.color.at(x, y, c), opt.background[c]);
      ASSERT_EQ(r.alpha.at(x, y, 0), 0.f);
    }
}

TEST(RasterCpu, ShDegreeThreeColourUsesDirectionFromCameraCentre) {
  const Camera cam = Camera::look_at({1, -3, 2}, {0.2f, 0.1f, 0.3f}, {0, 0, 1}, 45.f, 40, 40);
  SplatScene s;
  s.sh_degree = 3;
  const Eigen::Vector3f pos(0.2f, 0.1f, 0.3f);  // on the optical axis: centre pixel (19.5, 19.5)
  add_splat(s, pos, Eigen::Vector3f::Constant(0.2f), 0.6f, {0.5f, 0.5f, 0.5f});
  for (int c = 0; c < 3; ++c)
    for (int k = 1; k < 16; ++k) s.sh[c * 16 + k] = 0.05f * float(((k + c) % 7) - 3);
  // Expected colour: basis written out for dir = normalize(pos - eye).
  const Eigen::Vector3d dir = (pos.cast<double>() - Eigen::Vector3d(1, -3, 2)).normalized();
  const double x = dir.x(), y = dir.y(), z = dir.z();
  const double basis[16] = {cine::kShC0Double, -0.4886025119029199 * y, 0.4886025119029199 * z, -0.4886025119029199 * x,
                            1.0925484305920792 * x * y, -1.0925484305920792 * y * z,
                            0.31539156525252005 * (2 * z * z - x * x - y * y), -1.0925484305920792 * x * z,
                            0.5462742152960396 * (x * x - y * y), -0.5900435899266435 * y * (3 * x * x - y * y),
                            2.890611442640554 * x * y * z, -0.4570457994644658 * y * (4 * z * z - x * x - y * y),
                            0.3731763325901154 * z * (2 * z * z - 3 * x * x - 3 * y * y),
                            -0.4570457994644658 * x * (4 * z * z - x * x - y * y), 1.445305721320277 * z * (x * x - y * y),
                            -0.5900435899266435 * x * (x * x - 3 * y * y)};
  const ProjectedSplat p = project_splat(s, 0, cam);
  RenderOptions opt;
  opt.background = {1, 1, 1};
  const RenderResult r = render_cpu(s, cam, opt);
  for (int c = 0; c < 3; ++c) {
    double v = 0.5;
    for (int k = 0; k < 16; ++k) v += basis[k] * s.sh[c * 16 + k];
    v = std::max(0.0, v);
    EXPECT_NEAR(p.rgb[c], v, 1e-6) << c;
    // 4 pixels around the centre (19.5, 19.5) share the same weight.
    // d = (-0.5, -0.5): power = -0.5 (a + c) / 4 - b / 4.
    const double alpha = 0.6 * std::exp(-0.125 * (p.conic[0] + p.conic[2]) - 0.25 * p.conic[1]);
    EXPECT_NEAR(r.color.at(20, 20, c), v * alpha + (1 - alpha), 2e-6) << c;
  }
}

TEST(RasterCpu, NonFiniteGaussiansAreCulledNotDrawn) {
  const Camera cam = axis_camera(33, 60.f, 16.5f);
  SplatScene s;
  add_splat(s, {0, 0, 3}, Eigen::Vector3f::Constant(0.1f), 0.7f, {1, 0, 0});  // the good one
  add_splat(s, {0, 0, 2}, Eigen::Vector3f::Constant(0.1f), 0.7f, {0, 1, 0});
  s.positions[3 * 1] = std::nanf("");
  add_splat(s, {0, 0, 2}, Eigen::Vector3f::Constant(0.1f), 0.7f, {0, 1, 0});
  s.log_scales[3 * 2] = 1e30f;  // exp overflows to inf
  add_splat(s, {0, 0, 2}, Eigen::Vector3f::Constant(0.1f), 0.7f, {0, 1, 0});
  s.opacity_logits[3] = std::nanf("");
  for (size_t i = 1; i < 4; ++i) EXPECT_FALSE(project_splat(s, i, cam).visible()) << i;
  const RenderResult r = render_cpu(s, cam);
  EXPECT_NEAR(r.color.at(16, 16, 0), 0.7, 1e-6);
  EXPECT_EQ(r.color.at(16, 16, 1), 0.f);
  for (float v : r.color.pixels) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace cine
