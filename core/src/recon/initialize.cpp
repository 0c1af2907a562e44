#include "cine/recon/initialize.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "cine/parallel.h"
#include "cine/rng.h"
#include "cine/sh.h"

namespace cine::recon {
namespace {

struct Cloud {
  const std::vector<float>* p;
  size_t kdtree_get_point_count() const { return p->size() / 3; }
  float kdtree_get_pt(size_t i, size_t d) const { return (*p)[3 * i + d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

}  // namespace

SplatScene scene_from_points(const std::vector<float>& points, const std::vector<float>& colors, int sh_degree) {
  const size_t m = points.size() / 3;
  SplatScene s;
  s.resize(m, sh_degree);
  const int K = s.sh_per_channel();
  Cloud cloud{&points};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  parallel_for(m, 1024, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      uint32_t idx[4];
      float d2[4];
      const size_t found = tree.knnSearch(&points[3 * i], std::min<size_t>(4, m), idx, d2);
      double mean = 0;
      int used = 0;
      for (size_t k = 0; k < found; ++k)
        if (idx[k] != i && used < 3) mean += d2[k], ++used;
      mean = used ? mean / used : 1e-2;
      const float log_s = float(0.5 * std::log(std::max(mean, 1e-7)));
      for (int a = 0; a < 3; ++a) {
        s.positions[3 * i + a] = points[3 * i + a];
        s.log_scales[3 * i + a] = log_s;
        s.sh[(i * 3 + a) * K] = (colors[3 * i + a] - 0.5f) / kShC0;
      }
      s.rotations[4 * i] = 1.f;
      s.opacity_logits[i] = logit(0.1f);
    }
  });
  return s;
}

SplatScene random_scene_in_box(const Aabb& box, size_t count, int sh_degree, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> p(3 * count), c(3 * count);
  for (size_t i = 0; i < count; ++i)
    for (int a = 0; a < 3; ++a) {
      p[3 * i + a] = float(rng.uniform(box.min[a], box.max[a]));
      c[3 * i + a] = float(rng.uniform());
    }
  return scene_from_points(p, c, sh_degree);
}

}  // namespace cine::recon
