#include "cine/scene.h"

#include <cmath>

namespace cine {

void SplatScene::resize(size_t n, int degree) {
  const size_t old = size();
  sh_degree = degree;
  positions.resize(3 * n, 0.f);
  log_scales.resize(3 * n, 0.f);
  rotations.resize(4 * n, 0.f);
  for (size_t i = old; i < n; ++i) rotations[4 * i] = 1.f;
  opacity_logits.resize(n, 0.f);
  sh.resize(n * 3 * sh_coeff_count(degree), 0.f);
}

bool SplatScene::consistent() const {
  const size_t n = size();
  return sh_degree >= 0 && sh_degree <= 3 && positions.size() == 3 * n && log_scales.size() == 3 * n &&
         rotations.size() == 4 * n && sh.size() == n * 3 * size_t(sh_per_channel());
}

Aabb SplatScene::bounds() const {
  Aabb box;
  if (size() == 0) return box;
  box.min = box.max = position(0);
  for (size_t i = 1; i < size(); ++i) {
    box.min = box.min.cwiseMin(position(i));
    box.max = box.max.cwiseMax(position(i));
  }
  return box;
}

float SplatScene::extent() const {
  if (size() == 0) return 0.f;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < size(); ++i) mean += position(i).cast<double>();
  mean /= double(size());
  double r = 0;
  for (size_t i = 0; i < size(); ++i) r = std::max(r, (position(i).cast<double>() - mean).norm());
  return float(r);
}

Mat3f quat_to_matrix(const Vec4f& q) {
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3f R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

Mat3f covariance(const SplatScene& scene, size_t i) {
  const Mat3f R = quat_to_matrix(scene.rotation(i));
  const Vec3f s = scene.log_scale(i).array().exp();
  const Mat3f M = R * s.asDiagonal();
  return M * M.transpose();
}

}  // namespace cine
