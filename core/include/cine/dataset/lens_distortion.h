#pragma once
// Lens distortion of real captures and its removal: an image taken through a distorted lens is
// resampled once, at load, into a pinhole camera that the renderers and the trainer understand.
//
// Models (all in normalised camera coordinates x = X/Z, y = Y/Z):
//   radial-tangential (OpenCV; COLMAP SIMPLE_RADIAL, RADIAL, OPENCV, FULL_OPENCV; transforms k1..k4 p1 p2)
//     r² = x² + y²,  s = (1 + k1 r² + k2 r⁴ + k3 r⁶ + k4 r⁸) / (1 + d1 r² + d2 r⁴ + d3 r⁶)
//     x_d = x s + 2 p1 x y + p2 (r² + 2 x²),   y_d = y s + p1 (r² + 2 y²) + 2 p2 x y
//     (FULL_OPENCV's k4 k5 k6 are the denominator d1 d2 d3; nerfstudio's k4 is the r⁸ term)
//   fisheye (OpenCV fisheye; COLMAP OPENCV_FISHEYE, SIMPLE_RADIAL_FISHEYE, RADIAL_FISHEYE;
//            transforms with is_fisheye or camera_model OPENCV_FISHEYE)
//     θ = atan(r),  θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),  (x_d, y_d) = (θ_d / r) (x, y)
// Pixels: u = fx x_d + cx, v = fy y_d + cy in the continuous convention of camera.h (the upper-left
// pixel's centre is (0.5, 0.5)), as COLMAP and OpenCV use.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "cine/image.h"

namespace cine {

struct LensDistortion {
  enum class Kind { none, radial_tangential, fisheye };
  Kind kind = Kind::none;
  std::array<double, 4> k = {0, 0, 0, 0};  // radial: r² .. r⁸ (radial-tangential) or θ² .. θ⁸ (fisheye)
  std::array<double, 3> d = {0, 0, 0};     // radial-tangential only: the rational denominator r² .. r⁶
  double p1 = 0, p2 = 0;                   // radial-tangential only: tangential
  bool is_identity() const;
  bool operator==(const LensDistortion&) const = default;
};

struct Intrinsics {
  int width = 0, height = 0;             // pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  bool operator==(const Intrinsics&) const = default;
};

struct DistortedCamera {
  Intrinsics intrinsics;
  LensDistortion lens;
  bool operator==(const DistortedCamera&) const = default;
};

// The model's forward formula: undistorted normalised coordinates to distorted ones.
Eigen::Vector2d distort(const LensDistortion& lens, const Eigen::Vector2d& undistorted);

// The inverse, solved by damped Newton iterations (fisheye: in θ) until the forward formula
// reproduces `distorted` to 1e-12; nullopt where it does not converge within 100 iterations or the
// model is not invertible there (beyond the point where it folds back, or θ ≥ 90°).
std::optional<Eigen::Vector2d> undistort(const LensDistortion& lens, const Eigen::Vector2d& distorted);

// The pinhole camera of the same size that the undistorted image uses: the pixel centres along
// each border of the distorted image are undistorted and the largest axis-aligned rectangle inside
// them (at most ±75° from the axis) is mapped onto the whole image, so the border of the
// undistorted image is the border of the photo and no pixel of it lies outside the photo.
// nullopt when the border does not undistort (the model does not invert at the image's edges).
std::optional<Intrinsics> undistorted_intrinsics(const DistortedCamera& camera);

// Resamples `image` (taken by `camera`, of its size) into the pinhole camera `pinhole` (bilinear;
// each output pixel's centre goes through the forward formula). Output pixels whose source lies
// outside the photo (or beyond a fold of the model) are 0 and get 0 in `valid` (1 channel, 1 elsewhere)
// when it is given. Any channel count.
Image undistort_image(const Image& image, const DistortedCamera& camera, const Intrinsics& pinhole,
                      Image* valid = nullptr);

}  // namespace cine
