#include "cine/recon/densify.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cine::recon {
namespace {

// Per-Gaussian block sizes shared by SplatScene and SplatGradients. Ranges are taken from data():
// `&v[n]` with n == size() (the last Gaussian's end) is out of bounds, and the checked builds stop.
template <class S>
void append_from(S& dst, const S& src, size_t i, size_t K) {
  auto append = [](std::vector<float>& to, const std::vector<float>& from, size_t first, size_t count) {
    to.insert(to.end(), from.data() + first, from.data() + first + count);
  };
  append(dst.positions, src.positions, 3 * i, 3);
  append(dst.log_scales, src.log_scales, 3 * i, 3);
  append(dst.rotations, src.rotations, 4 * i, 4);
  dst.opacity_logits.push_back(src.opacity_logits[i]);
  append(dst.sh, src.sh, 3 * K * i, 3 * K);
}

template <class S>
void append_zero(S& dst, size_t K) {
  dst.positions.resize(dst.positions.size() + 3, 0.f);
  dst.log_scales.resize(dst.log_scales.size() + 3, 0.f);
  dst.rotations.resize(dst.rotations.size() + 4, 0.f);
  dst.opacity_logits.push_back(0.f);
  dst.sh.resize(dst.sh.size() + 3 * K, 0.f);
}

template <class S>
void clear_arrays(S& s) {
  s.positions.clear(), s.log_scales.clear(), s.rotations.clear(), s.opacity_logits.clear(), s.sh.clear();
}

float max_scale(const SplatScene& s, size_t i) {
  const float* l = &s.log_scales[3 * i];
  return std::exp(std::max(l[0], std::max(l[1], l[2])));
}

// Rebuilds params and moments: kept originals, then `extra` new Gaussians (copies of their source,
// moments zero); `edit` adjusts the new Gaussian j (its index in the output) after the copy.
template <class Edit>
void rebuild(SplatScene& params, AdamState& adam, const std::vector<uint8_t>& keep, const std::vector<uint32_t>& extra,
             Edit&& edit) {
  const size_t K = size_t(params.sh_per_channel());
  SplatScene out;
  out.sh_degree = params.sh_degree;
  SplatGradients m, v;
  for (size_t i = 0; i < params.size(); ++i)
    if (keep[i]) append_from(out, params, i, K), append_from(m, adam.m, i, K), append_from(v, adam.v, i, K);
  for (size_t j = 0; j < extra.size(); ++j) {
    append_from(out, params, extra[j], K), append_zero(m, K), append_zero(v, K);
    edit(out, out.size() - 1, j);
  }
  params = std::move(out);
  adam.m = std::move(m);
  adam.v = std::move(v);
}

}  // namespace

void DensifyStats::add_view(const std::vector<float>& g, const std::vector<int32_t>& radii, int width, int height) {
  const size_t n = radii.size();
  const float sx = 0.5f * float(width), sy = 0.5f * float(height);  // pixels -> NDC gradient scale
  for (size_t i = 0; i < n; ++i) {
    if (radii[i] <= 0) continue;
    const float gx = g[2 * i] * sx, gy = g[2 * i + 1] * sy;
    grad_accum[i] += std::sqrt(gx * gx + gy * gy);
    denom[i] += 1.f;
    max_radii[i] = std::max(max_radii[i], float(radii[i]));
  }
}

DensifyReport densify_and_prune(SplatScene& params, AdamState& adam, DensifyStats& stats, const DensifyConfig& cfg,
                                Rng& rng) {
  const size_t n = params.size();
  DensifyReport report;
  // Candidates, strongest first (ties by index), limited by the cap.
  std::vector<uint32_t> cand;
  std::vector<float> grad(n, 0.f);
  for (size_t i = 0; i < n; ++i) {
    grad[i] = stats.denom[i] > 0.f ? stats.grad_accum[i] / stats.denom[i] : 0.f;
    if (grad[i] >= cfg.grad_threshold) cand.push_back(uint32_t(i));
  }
  std::sort(cand.begin(), cand.end(), [&](uint32_t a, uint32_t b) { return grad[a] != grad[b] ? grad[a] > grad[b] : a < b; });
  const size_t budget = cfg.max_gaussians > n ? cfg.max_gaussians - n : 0;
  if (cand.size() > budget) cand.resize(budget);
  std::sort(cand.begin(), cand.end());
  const float dense = cfg.percent_dense * cfg.extent;
  std::vector<uint8_t> is_split(n, 0);
  std::vector<uint32_t> clones, splits;
  for (uint32_t i : cand) (max_scale(params, i) <= dense ? clones : splits).push_back(i);
  for (uint32_t i : splits) is_split[i] = 1;
  auto transparent = [&](size_t i) { return sigmoid(params.opacity_logits[i]) < cfg.min_opacity; };
  auto too_big = [&](float scale, float radius) {
    return cfg.max_screen_size > 0.f && (radius > cfg.max_screen_size || scale > cfg.max_world_scale * cfg.extent);
  };
  std::vector<uint8_t> keep(n);
  for (size_t i = 0; i < n; ++i) {
    const bool prune = transparent(i) || too_big(max_scale(params, i), stats.max_radii[i]);
    keep[i] = !is_split[i] && !prune;
    if (!is_split[i] && prune) ++report.pruned;
  }
  // New Gaussians: clones (exact copies), then two samples per split Gaussian; both pass the same
  // pruning test (with no screen radius yet), as 3DGS prunes after densifying.
  std::vector<uint32_t> extra;
  for (uint32_t i : clones)
    if (!transparent(i) && !too_big(max_scale(params, i), 0.f)) extra.push_back(i); else ++report.pruned;
  report.cloned = clones.size();
  const size_t n_clone_extra = extra.size();
  std::vector<float> offsets;  // (2·splits x 3) world offsets of the split samples
  std::vector<uint32_t> split_extra;
  const float shrink = std::log(0.8f * 2.f);
  for (uint32_t i : splits) {
    const Mat3f R = quat_to_matrix(params.rotation(i).normalized());
    for (int copy = 0; copy < 2; ++copy) {
      Vec3f sample;
      for (int a = 0; a < 3; ++a) sample[a] = float(rng.normal()) * std::exp(params.log_scales[3 * i + a]);
      const Vec3f off = R * sample;
      const float new_scale = max_scale(params, i) / 1.6f;
      if (transparent(i) || too_big(new_scale, 0.f)) { ++report.pruned; continue; }
      offsets.insert(offsets.end(), {off.x(), off.y(), off.z()});
      split_extra.push_back(i);
    }
  }
  report.split = splits.size();
  extra.insert(extra.end(), split_extra.begin(), split_extra.end());
  rebuild(params, adam, keep, extra, [&](SplatScene& out, size_t o, size_t j) {
    if (j < n_clone_extra) return;
    const size_t s = j - n_clone_extra;
    for (int a = 0; a < 3; ++a) {
      out.positions[3 * o + a] += offsets[3 * s + a];
      out.log_scales[3 * o + a] -= shrink;
    }
  });
  stats.reset(params.size());
  return report;
}

size_t prune_transparent(SplatScene& params, AdamState& adam, DensifyStats& stats, float min_opacity) {
  std::vector<uint8_t> keep(params.size());
  size_t pruned = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    keep[i] = sigmoid(params.opacity_logits[i]) >= min_opacity;
    pruned += !keep[i];
  }
  if (pruned == 0) return 0;
  rebuild(params, adam, keep, {}, [](SplatScene&, size_t, size_t) {});
  stats.reset(params.size());
  return pruned;
}

void reset_opacity(SplatScene& params, AdamState& adam, float max_opacity) {
  const float cap = logit(max_opacity);
  for (size_t i = 0; i < params.size(); ++i) {
    params.opacity_logits[i] = std::min(params.opacity_logits[i], cap);
    adam.m.opacity_logits[i] = 0.f;
    adam.v.opacity_logits[i] = 0.f;
  }
}

}  // namespace cine::recon
