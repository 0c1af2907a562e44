#pragma once
// The in-memory 3D Gaussian Splatting scene: structure of arrays, float32, activations NOT applied
// (values are stored exactly as the 3DGS PLY stores them, so a load/save round trip is lossless).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cine {

using Vec3f = Eigen::Vector3f;
using Vec4f = Eigen::Vector4f;
using Mat3f = Eigen::Matrix3f;

// Number of SH coefficients per colour channel for a degree: (D+1)^2.
constexpr int sh_coeff_count(int degree) { return (degree + 1) * (degree + 1); }

struct Aabb {
  Vec3f min = Vec3f::Constant(0.f);  // metres (scene units)
  Vec3f max = Vec3f::Constant(0.f);
  Vec3f center() const { return 0.5f * (min + max); }
  Vec3f size() const { return max - min; }
};

struct SplatScene {
  int sh_degree = 0;                 // 0..3
  std::vector<float> positions;      // (n x 3) Gaussian centres, scene units
  std::vector<float> log_scales;     // (n x 3) log of the standard deviations along the local axes
  std::vector<float> rotations;      // (n x 4) unit quaternions, w x y z (normalised on load)
  std::vector<float> opacity_logits; // (n) logit of opacity; opacity = sigmoid(value)
  // (n x 3 x K), K = (D+1)^2, channel-major per Gaussian: sh[(i*3 + c)*K + k].
  // k = 0 is the DC term (PLY f_dc_c); k >= 1 are PLY f_rest_(c*(K-1) + k-1).
  std::vector<float> sh;

  size_t size() const { return opacity_logits.size(); }
  int sh_per_channel() const { return sh_coeff_count(sh_degree); }

  // Resizes every array for n Gaussians at the given SH degree (new entries zero, rotation identity).
  void resize(size_t n, int degree);

  Eigen::Map<Vec3f> position(size_t i) { return Eigen::Map<Vec3f>(&positions[3 * i]); }
  Eigen::Map<const Vec3f> position(size_t i) const { return Eigen::Map<const Vec3f>(&positions[3 * i]); }
  Eigen::Map<const Vec3f> log_scale(size_t i) const { return Eigen::Map<const Vec3f>(&log_scales[3 * i]); }
  Eigen::Map<const Vec4f> rotation(size_t i) const { return Eigen::Map<const Vec4f>(&rotations[4 * i]); }
  float* sh_of(size_t i) { return &sh[i * 3 * sh_per_channel()]; }
  const float* sh_of(size_t i) const { return &sh[i * 3 * sh_per_channel()]; }

  // Axis-aligned bounds of the centres.
  Aabb bounds() const;
  // A robust size of the scene: the radius of the sphere around the mean centre holding the centres,
  // as 3DGS uses for its learning-rate scaling ("cameras_extent") when no cameras are known.
  float extent() const;
  // True if all arrays have the sizes n and sh_degree imply.
  bool consistent() const;
};

// Activations of the stored values.
inline float sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }
inline float logit(float p) { return std::log(p / (1.f - p)); }

// Rotation matrix of a unit quaternion (w, x, y, z).
Mat3f quat_to_matrix(const Vec4f& q);
// 3D covariance R S S^T R^T of Gaussian i (activations applied).
Mat3f covariance(const SplatScene& scene, size_t i);

}  // namespace cine
