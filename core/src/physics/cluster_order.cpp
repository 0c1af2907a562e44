#include "cine/physics/cluster_order.h"

#include <algorithm>
#include <cstring>

namespace cine {

ClusterOrder order_by_cluster(const std::vector<int>& label, size_t cluster_count) {
  std::vector<size_t> start(cluster_count + 1, 0);
  for (int k : label) ++start[size_t(k) + 1];
  for (size_t k = 0; k < cluster_count; ++k) start[k + 1] += start[k];
  ClusterOrder o;
  o.source.resize(label.size());
  o.cluster_of.resize(label.size());
  for (size_t i = 0; i < label.size(); ++i) {
    const size_t j = start[size_t(label[i])]++;
    o.source[j] = uint32_t(i);
    o.cluster_of[j] = label[i];
  }
  return o;
}

namespace {
// dst block j = src block source[j], blocks of `width` floats.
void gather_blocks(const std::vector<float>& src, std::vector<float>& dst, const std::vector<uint32_t>& source, size_t width) {
  dst.resize(source.size() * width);
  for (size_t j = 0; j < source.size(); ++j)
    std::memcpy(&dst[j * width], &src[size_t(source[j]) * width], width * sizeof(float));
}
}  // namespace

SplatScene gathered(const SplatScene& scene, const std::vector<uint32_t>& source) {
  SplatScene out;
  out.sh_degree = scene.sh_degree;
  gather_blocks(scene.positions, out.positions, source, 3);
  gather_blocks(scene.log_scales, out.log_scales, source, 3);
  gather_blocks(scene.rotations, out.rotations, source, 4);
  gather_blocks(scene.opacity_logits, out.opacity_logits, source, 1);
  gather_blocks(scene.sh, out.sh, source, 3 * size_t(scene.sh_per_channel()));
  return out;
}

void scatter_pose(const std::vector<uint32_t>& source, const SplatScene& playback, SplatScene& scene_order) {
  for (size_t j = 0; j < source.size(); ++j) {
    const size_t i = source[j];
    std::memcpy(&scene_order.positions[3 * i], &playback.positions[3 * j], 3 * sizeof(float));
    std::memcpy(&scene_order.rotations[4 * i], &playback.rotations[4 * j], 4 * sizeof(float));
  }
}

}  // namespace cine
