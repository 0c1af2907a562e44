#include "cine/physics/model_estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "cine/physics/cluster_order.h"
#include "cine/physics/loop.h"
#include "cine/physics/pose_update.h"

namespace cine {
namespace {

using Frames = std::vector<std::vector<float>>;

Result<Frames> pilot_frames(const ModelPilot& pilot, const ModelInputs& inputs, int frames, size_t* clusters = nullptr) {
  auto model = build_physics_model(pilot.scene, inputs);
  if (!model) return model.error();
  if (clusters) *clusters = model->cluster_count();
  auto traj = simulate_loop(*model, LoopParams{frames, 24.0, LoopMode::forward});
  if (!traj) return traj.error();
  const size_t m = pilot.scene.size();
  Frames out(traj->poses.size(), std::vector<float>(3 * m));
  std::vector<float> rot(4 * m);
  for (size_t f = 0; f < traj->poses.size(); ++f)
    apply_cluster_poses_reference(m, pilot.scene.positions.data(), pilot.scene.rotations.data(),
                                  model->clustering.label.data(), traj->poses[f].data(), out[f].data(), rot.data());
  return out;
}

double rms_difference(const Frames& a, const Frames& b) {
  double sum = 0;
  size_t count = 0;
  for (size_t f = 0; f < std::min(a.size(), b.size()); ++f) {
    for (size_t i = 0; i < a[f].size(); ++i) sum += double(a[f][i] - b[f][i]) * double(a[f][i] - b[f][i]);
    count += a[f].size() / 3;
  }
  return count ? std::sqrt(sum / double(count)) : 0.0;
}

// The pilot's inputs: the project's, on the subsample, every Gaussian its own body; the anchor
// mask carried over to the subsample, cluster pins dropped (their ids are the full model's).
ModelInputs pilot_inputs(const ModelInputs& in, const std::vector<uint32_t>& keep, size_t n) {
  ModelInputs p = in;
  p.per_gaussian = true;
  p.clustering.voxel_size = 0;
  p.clustering.adaptive = false;
  p.pinned_clusters.clear();
  p.adaptive_strain.clear();
  std::vector<uint8_t> masked(n, 0), sub(keep.size(), 0);
  if (!in.anchor_mask.empty() && size_t(in.anchor_mask.gaussians) == n) mark_anchored(in.anchor_mask, masked);
  for (size_t j = 0; j < keep.size(); ++j) sub[j] = masked[keep[j]];
  p.anchor_mask = AnchorMask{int(keep.size()), ranges_of(sub)};
  return p;
}

uint64_t cell_key(const float* p, const Eigen::Vector3f& lo, double cell) {
  auto c = [&](int a) { return uint64_t(int64_t(std::floor((p[a] - lo[a]) / cell)) + (1 << 20)) & 0x1FFFFF; };
  return (c(0) << 42) | (c(1) << 21) | c(2);
}

// Clusters the scene at voxel v would have: its occupied voxels (anchored and moving apart).
size_t occupied_voxels(const SplatScene& scene, const std::vector<uint8_t>& anchored, double v) {
  const Eigen::Vector3f lo = scene.bounds().min;
  std::unordered_set<uint64_t> cells;
  cells.reserve(scene.size() / 4 + 16);
  for (size_t i = 0; i < scene.size(); ++i)
    cells.insert(cell_key(&scene.positions[3 * i], lo, v) * 2 + (anchored.empty() ? 0 : anchored[i]));
  return cells.size();
}

double diagonal(const SplatScene& s) { return std::max(1e-9, double(s.bounds().size().norm())); }

struct ResolutionPoint {
  double error = 0;
  size_t pilot_clusters = 0;
};

Result<ResolutionPoint> measured_resolution_error(const ModelPilot& pilot, const ModelInputs& inputs, double voxel,
                                                  const EstimateParams& ep) {
  ModelInputs in = pilot.inputs;
  in.per_gaussian = false;
  in.clustering = inputs.clustering;
  in.clustering.voxel_size = voxel;
  in.physics.steps_per_frame = pilot.base_steps;
  if (in.clustering.adaptive) in.adaptive_strain = pilot.strain;  // the pilot's own: no pilot of the pilot
  ResolutionPoint r;
  auto frames = pilot_frames(pilot, in, ep.frames, &r.pilot_clusters);
  if (!frames) return frames.error();
  r.error = ep.resolution_factor * rms_difference(*frames, pilot.fine) / std::max(1e-30, pilot.motion);
  return r;
}

// E_res at voxel v: measured where the pilot resolves it (at least 2 pilot Gaussians per cluster),
// else from the power law through the two finest resolved voxels (v doubled until resolved).
Result<ErrorEstimate> resolution_estimate(const ModelPilot& pilot, const ModelInputs& inputs, double voxel,
                                          const EstimateParams& ep) {
  ErrorEstimate e;
  if (inputs.per_gaussian) return e;
  const size_t m = pilot.scene.size();
  auto r = measured_resolution_error(pilot, inputs, voxel, ep);
  if (!r) return r.error();
  if (2 * r->pilot_clusters <= m) {
    e.resolution = r->error;
    return e;
  }
  double v1 = voxel;
  Result<ResolutionPoint> r1 = r;
  for (int i = 0; i < 12 && 2 * r1->pilot_clusters > m; ++i) {
    v1 *= 2;
    r1 = measured_resolution_error(pilot, inputs, v1, ep);
    if (!r1) return r1.error();
  }
  auto r2 = measured_resolution_error(pilot, inputs, 2 * v1, ep);
  if (!r2) return r2.error();
  const double p = (r1->error > 0 && r2->error > r1->error) ? std::clamp(std::log2(r2->error / r1->error), 0.5, 2.0) : 1.0;
  e.resolution = r1->error * std::pow(voxel / v1, p);
  e.extrapolated = true;
  return e;
}

}  // namespace

double ErrorEstimate::total() const { return std::hypot(resolution, time); }

double time_error_at(const ModelPilot& pilot, int steps, const EstimateParams& ep) {
  const double s0 = pilot.base_steps;
  return pilot.time_error * s0 * std::max(0.0, 1.0 / std::max(1, steps) - 1.0 / std::max(1, ep.reference_steps));
}

Result<ModelPilot> make_model_pilot(const SplatScene& scene, const ModelInputs& inputs, const EstimateParams& ep) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = scene.size();
  if (n == 0) return fail("model estimate: the scene has no Gaussians");
  const size_t stride = std::max<size_t>(1, n / std::max<size_t>(1, ep.pilot_gaussians));
  std::vector<uint32_t> keep;
  for (size_t i = 0; i < n; i += stride) keep.push_back(uint32_t(i));
  ModelPilot pilot;
  pilot.scene = gathered(scene, keep);
  pilot.inputs = pilot_inputs(inputs, keep, n);
  pilot.base_steps = inputs.physics.steps_per_frame;
  auto fine = pilot_frames(pilot, pilot.inputs, ep.frames);
  if (!fine) return fail("model estimate: the pilot (", keep.size(), " Gaussians): ", fine.message());
  ModelInputs finer = pilot.inputs;
  finer.physics.steps_per_frame = 2 * pilot.base_steps;
  auto half = pilot_frames(pilot, finer, ep.frames);
  if (!half) return fail("model estimate: the pilot at ", finer.physics.steps_per_frame, " sub-steps: ", half.message());
  pilot.fine = std::move(*fine);
  const size_t m = pilot.scene.size();
  double sum = 0;
  for (const auto& f : pilot.fine)
    for (size_t i = 0; i < 3 * m; ++i) sum += double(f[i] - pilot.scene.positions[i]) * double(f[i] - pilot.scene.positions[i]);
  pilot.motion = std::sqrt(sum / double(m * pilot.fine.size()));
  pilot.time_error = ep.time_factor * rms_difference(pilot.fine, *half) / std::max(1e-30, pilot.motion);
  // Strain: the RMS over frames and kNN pairs of |u_a - u_b| / |r_ab| (u the displacement from rest).
  const Graph pairs = gaussian_graph(pilot.scene, 8, 0.0, 1.0);
  std::vector<double> acc(m, 0.0), cnt(m, 0.0);
  const float* r = pilot.scene.positions.data();
  for (const GraphEdge& g : pairs.edges) {
    double len2 = 0;
    for (int c = 0; c < 3; ++c) len2 += double(r[3 * g.a + c] - r[3 * g.b + c]) * double(r[3 * g.a + c] - r[3 * g.b + c]);
    if (!(len2 > 0)) continue;
    double s = 0;
    for (const auto& f : pilot.fine)
      for (int c = 0; c < 3; ++c) {
        const double du = double(f[3 * g.a + c] - r[3 * g.a + c]) - double(f[3 * g.b + c] - r[3 * g.b + c]);
        s += du * du;
      }
    s /= len2 * double(pilot.fine.size());
    acc[g.a] += s, acc[g.b] += s, cnt[g.a] += 1, cnt[g.b] += 1;
  }
  pilot.strain.resize(m);
  for (size_t i = 0; i < m; ++i) pilot.strain[i] = cnt[i] > 0 ? float(std::sqrt(acc[i] / cnt[i])) : 0.f;
  pilot.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pilot;
}

Result<ErrorEstimate> estimate_error(const ModelPilot& pilot, const ModelInputs& inputs, int steps, const EstimateParams& ep) {
  const double voxel = inputs.clustering.voxel_size > 0 ? inputs.clustering.voxel_size : diagonal(pilot.scene) / 20.0;
  auto e = resolution_estimate(pilot, inputs, voxel, ep);
  if (!e) return e.error();
  e->time = time_error_at(pilot, steps, ep);
  return e;
}

Result<AutoChoice> choose_auto_model(const SplatScene& scene, const ModelInputs& inputs, const ModelPilot& pilot,
                                     const EstimateParams& ep) {
  AutoChoice out;
  out.tolerance = inputs.clustering.auto_tolerance;
  const double bound = ep.margin * out.tolerance;
  std::vector<uint8_t> anchored(scene.size(), 0);
  for (size_t i = 0; i < scene.size(); ++i) {
    const Vec3d p = scene.position(i).cast<double>();
    for (const auto& a : inputs.anchors)
      if (a.contains(p)) { anchored[i] = 1; break; }
  }
  if (!inputs.anchor_mask.empty() && size_t(inputs.anchor_mask.gaussians) == scene.size()) mark_anchored(inputs.anchor_mask, anchored);
  const double diag = diagonal(scene);
  const int s0 = pilot.base_steps;
  auto candidate = [&](double voxel, bool per_gaussian) -> Result<AutoCandidate> {
    AutoCandidate c;
    c.voxel_size = voxel;
    c.per_gaussian = per_gaussian;
    ModelInputs in = inputs;
    in.per_gaussian = per_gaussian;
    in.clustering.voxel_size = voxel;
    auto e = resolution_estimate(pilot, in, voxel, ep);
    if (!e) return e.error();
    c.estimate = *e;
    c.clusters = per_gaussian ? scene.size() : occupied_voxels(scene, anchored, voxel);
    c.steps = 0;  // 0: no sub-step count reaches the bound (E_res alone is over it)
    if (c.estimate.resolution < bound) {
      // The fewest s with time_error_at(s) <= allowed: 1/s <= allowed / (E s0) + 1/s_ref.
      const double allowed = std::sqrt(bound * bound - c.estimate.resolution * c.estimate.resolution);
      const double inv = allowed / std::max(1e-300, pilot.time_error * double(s0)) + 1.0 / std::max(1, ep.reference_steps);
      c.steps = std::clamp(int(std::ceil(1.0 / inv - 1e-9)), s0, 10000);
      while (c.steps > s0 && time_error_at(pilot, c.steps - 1, ep) <= allowed) --c.steps;
      while (c.steps < 10000 && time_error_at(pilot, c.steps, ep) > allowed) ++c.steps;
      c.estimate.time = time_error_at(pilot, c.steps, ep);
      c.cost = double(c.clusters) * double(c.steps);
    }
    return c;
  };
  for (double d : {3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 13.0, 16.0, 20.0, 25.0, 32.0, 40.0, 50.0, 64.0, 80.0, 100.0, 128.0, 160.0, 200.0}) {
    auto c = candidate(diag / d, false);
    if (!c) return c.error();
    out.candidates.push_back(*c);
    if (c->clusters >= scene.size() / 2) break;  // finer voxels hold about one Gaussian: per Gaussian next
  }
  auto pg = candidate(0.0, true);
  if (!pg) return pg.error();
  out.candidates.push_back(*pg);
  const AutoCandidate* best = nullptr;
  for (const AutoCandidate& c : out.candidates)
    if (c.steps > 0 && (!best || c.cost < best->cost)) best = &c;
  if (!best) return fail("clustering voxel_size \"auto\": no model reaches auto_tolerance ", out.tolerance);
  out.chosen = *best;
  return out;
}

std::vector<float> spread_pilot_strain(const SplatScene& scene, const ModelPilot& pilot) {
  const size_t m = pilot.scene.size();
  const Eigen::Vector3f lo = scene.bounds().min;
  // About 8 pilot Gaussians' spacing per cell on a surface-like scene.
  const double cell = std::max(1e-9, 2.0 * diagonal(scene) / std::sqrt(double(std::max<size_t>(1, m))));
  std::unordered_map<uint64_t, std::pair<double, int>> cells;
  for (size_t j = 0; j < m; ++j) {
    auto& c = cells[cell_key(&pilot.scene.positions[3 * j], lo, cell)];
    c.first += pilot.strain[j], c.second += 1;
  }
  std::vector<float> out(scene.size(), 0.f);
  for (size_t i = 0; i < scene.size(); ++i) {
    const uint64_t key = cell_key(&scene.positions[3 * i], lo, cell);
    if (auto it = cells.find(key); it != cells.end()) {
      out[i] = float(it->second.first / it->second.second);
      continue;
    }
    double sum = 0;
    int count = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const uint64_t k = key + (uint64_t(int64_t(dx)) << 42) + (uint64_t(int64_t(dy)) << 21) + uint64_t(int64_t(dz));
          if (auto it = cells.find(k); it != cells.end()) sum += it->second.first, count += it->second.second;
        }
    out[i] = count ? float(sum / count) : 0.f;
  }
  return out;
}

}  // namespace cine
