#include "cine/physics/cluster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cine/physics/mass.h"
#include "cine/parallel.h"
#include "cine/sh.h"

namespace cine {
namespace {

// Dense uniform grid over a box (cell = voxel size); indices clamped into range.
struct Grid {
  Eigen::Vector3d origin;
  double cell = 1.0;
  int nx = 1, ny = 1, nz = 1;
  size_t cells() const { return size_t(nx) * ny * nz; }
  Eigen::Vector3i coord(const float* p) const {
    Eigen::Vector3i c;
    const int dims[3] = {nx, ny, nz};
    for (int a = 0; a < 3; ++a) {
      const int v = int(std::floor((double(p[a]) - origin[a]) / cell));
      c[a] = std::clamp(v, 0, dims[a] - 1);
    }
    return c;
  }
  size_t index(const Eigen::Vector3i& c) const { return (size_t(c.z()) * ny + c.y()) * nx + c.x(); }
};

// 21 bits per axis, offset so that negative cells are fine.
uint64_t pack_key(int64_t x, int64_t y, int64_t z) {
  const int64_t o = 1 << 20;
  return (uint64_t(x + o) << 42) | (uint64_t(y + o) << 21) | uint64_t(z + o);
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {  // the smaller index becomes the root: deterministic
    a = find(a), b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a; else parent[a] = b;
  }
};

// The Gaussians sorted by (label, cell of the connectivity grid, index), and the runs of one
// (label, cell) in that order, grouped by label.
struct LabelCells {
  struct Item { int label; uint64_t key; uint32_t index; };
  struct Cell { int label; uint64_t key; uint32_t begin, end; };  // items [begin, end)
  std::vector<Item> items;
  std::vector<Cell> cells;
  std::vector<uint32_t> label_cells_start;  // cells of the g-th label present: [start[g], start[g + 1])
};

// Key of the cell (dx, dy, dz) away: pack_key is linear in each coordinate.
uint64_t neighbour_key(uint64_t key, int dx, int dy, int dz) {
  return key + (uint64_t(int64_t(dx)) << 42) + (uint64_t(int64_t(dy)) << 21) + uint64_t(int64_t(dz));
}

LabelCells label_cells(const SplatScene& scene, const std::vector<int>& label, double h) {
  const size_t n = scene.size();
  const Eigen::Vector3f lo = scene.bounds().min;
  LabelCells lc;
  auto& items = lc.items;
  items.resize(n);
  parallel_for(n, 16384, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const float* p = &scene.positions[3 * i];
      items[i] = {label[i],
                  pack_key(int64_t(std::floor((p[0] - lo.x()) / h)), int64_t(std::floor((p[1] - lo.y()) / h)),
                           int64_t(std::floor((p[2] - lo.z()) / h))),
                  uint32_t(i)};
    }
  });
  std::sort(items.begin(), items.end(), [](const LabelCells::Item& a, const LabelCells::Item& b) {
    return a.label != b.label ? a.label < b.label : a.key != b.key ? a.key < b.key : a.index < b.index;
  });
  for (uint32_t i = 0; i < n;) {
    uint32_t j = i;
    while (j < n && items[j].label == items[i].label && items[j].key == items[i].key) ++j;
    lc.cells.push_back({items[i].label, items[i].key, i, j});
    i = j;
  }
  for (uint32_t c = 0; c < lc.cells.size(); ++c)
    if (c == 0 || lc.cells[c].label != lc.cells[c - 1].label) lc.label_cells_start.push_back(c);
  lc.label_cells_start.push_back(uint32_t(lc.cells.size()));
  return lc;
}

// The 26-connected components of each label's cells: the piece of every cell, pieces numbered in
// cell order. Labels are independent (each unites within its own cell range), so they run in parallel.
std::vector<int> connected_pieces(const LabelCells& lc, int& pieces) {
  const auto& cells = lc.cells;
  const size_t groups = lc.label_cells_start.size() - 1;
  UnionFind uf(cells.size());
  parallel_for(groups, 16, [&](size_t gb, size_t ge) {
    for (size_t g = gb; g < ge; ++g) {
      const uint32_t cb = lc.label_cells_start[g], ce = lc.label_cells_start[g + 1];
      auto find_cell = [&](uint64_t key) -> int {
        auto it = std::lower_bound(cells.begin() + cb, cells.begin() + ce, key,
                                   [](const LabelCells::Cell& c, uint64_t k) { return c.key < k; });
        return (it != cells.begin() + ce && it->key == key) ? int(it - cells.begin()) : -1;
      };
      for (uint32_t c = cb; c < ce; ++c) {
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              const int other = find_cell(neighbour_key(cells[c].key, dx, dy, dz));
              // unite within the group only (indices lie in [cb, ce)): roots stay in the group
              if (other >= 0) {
                int a = int(c), b = other;
                while (uf.parent[a] != a) a = uf.parent[a];
                while (uf.parent[b] != b) b = uf.parent[b];
                if (a != b) { if (a < b) uf.parent[b] = a; else uf.parent[a] = b; }
              }
            }
      }
    }
  });
  std::vector<int> piece_of_cell(cells.size());
  std::vector<int> piece_id(cells.size(), -1);
  pieces = 0;
  for (size_t c = 0; c < cells.size(); ++c) {
    const int r = uf.find(int(c));
    if (piece_id[r] < 0) piece_id[r] = pieces++;
    piece_of_cell[c] = piece_id[r];
  }
  return piece_of_cell;
}

// Merges every piece smaller than min_size (smallest first) into the adjacent piece of the same
// anchor flag that it touches with the most cells (ties: the lower root); isolated pieces stay.
// Returns the merge forest over pieces: find(p) is the piece p ends up in.
UnionFind merge_small_pieces(const LabelCells& lc, const std::vector<int>& piece_of_cell, int pieces,
                             const std::vector<uint8_t>& flag, int min_size) {
  const auto& cells = lc.cells;
  std::vector<int64_t> piece_size(pieces, 0);
  std::vector<uint8_t> piece_flag(pieces, 0);
  std::vector<std::vector<uint32_t>> piece_cells(pieces);
  for (size_t c = 0; c < cells.size(); ++c) {
    const int p = piece_of_cell[c];
    piece_size[p] += cells[c].end - cells[c].begin;
    piece_flag[p] = flag[lc.items[cells[c].begin].index];
    piece_cells[p].push_back(uint32_t(c));
  }
  // Global table key -> pieces, for adjacency between different labels.
  std::vector<std::pair<uint64_t, int>> table(cells.size());
  for (size_t c = 0; c < cells.size(); ++c) table[c] = {cells[c].key, piece_of_cell[c]};
  std::sort(table.begin(), table.end());

  UnionFind merged(pieces);
  std::vector<int64_t> root_size = piece_size;
  std::vector<int> order(pieces);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return piece_size[a] < piece_size[b]; });
  std::vector<std::vector<int>> root_members(pieces);
  for (int p = 0; p < pieces; ++p) root_members[p] = {p};
  for (int p : order) {
    const int root = merged.find(p);
    if (root_size[root] >= min_size) continue;
    // Count touching cells per adjacent root.
    std::vector<std::pair<int, int>> touch;  // (root, count)
    for (int member : root_members[root])
      for (uint32_t c : piece_cells[member])
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const uint64_t k = neighbour_key(cells[c].key, dx, dy, dz);
              auto range = std::equal_range(table.begin(), table.end(), std::make_pair(k, std::numeric_limits<int>::min()),
                                            [](const auto& a, const auto& b) { return a.first < b.first; });
              for (auto it = range.first; it != range.second; ++it) {
                const int other = merged.find(it->second);
                if (other == root || piece_flag[other] != piece_flag[root]) continue;
                auto t = std::find_if(touch.begin(), touch.end(), [&](const auto& x) { return x.first == other; });
                if (t == touch.end()) touch.push_back({other, 1}); else ++t->second;
              }
            }
    if (touch.empty()) continue;  // isolated: stays a (connected) cluster of its own
    auto best = touch[0];
    for (const auto& t : touch)
      if (t.second > best.second || (t.second == best.second && t.first < best.first)) best = t;
    const int target = best.first;
    const int new_root = std::min(root, target), old_root = std::max(root, target);
    merged.parent[old_root] = new_root;
    root_size[new_root] += root_size[old_root];
    auto& dst = root_members[new_root];
    dst.insert(dst.end(), root_members[old_root].begin(), root_members[old_root].end());
    root_members[old_root].clear();
    piece_flag[new_root] = piece_flag[old_root];
  }
  return merged;
}

// Splits every cluster into its 26-connected pieces on a grid of width h, then merges pieces
// smaller than min_size into the adjacent piece they touch most (same anchor flag). Labels are
// compacted in piece order.
std::vector<int> enforce_connectivity(const SplatScene& scene, const std::vector<int>& label,
                                      const std::vector<uint8_t>& flag, double h, int min_size) {
  const LabelCells lc = label_cells(scene, label, h);
  int pieces = 0;
  const std::vector<int> piece_of_cell = connected_pieces(lc, pieces);
  UnionFind merged = merge_small_pieces(lc, piece_of_cell, pieces, flag, min_size);
  std::vector<int> compact(pieces, -1);
  int count = 0;
  for (int p = 0; p < pieces; ++p) {
    const int r = merged.find(p);
    if (compact[r] < 0) compact[r] = count++;
  }
  std::vector<int> out(scene.size());
  for (size_t c = 0; c < lc.cells.size(); ++c) {
    const int l = compact[merged.find(piece_of_cell[c])];
    for (uint32_t j = lc.cells[c].begin; j < lc.cells[c].end; ++j) out[lc.items[j].index] = l;
  }
  return out;
}

}  // namespace

void build_cluster_members(Clustering& c) {
  const size_t n = c.label.size();
  c.member_start.assign(size_t(c.cluster_count) + 1, 0);
  for (int l : c.label) ++c.member_start[l + 1];
  for (int k = 0; k < c.cluster_count; ++k) c.member_start[k + 1] += c.member_start[k];
  c.members.resize(n);
  std::vector<uint32_t> fill(c.member_start.begin(), c.member_start.end() - 1);
  for (size_t i = 0; i < n; ++i) c.members[fill[c.label[i]]++] = uint32_t(i);
}

Eigen::Vector3f base_color(const SplatScene& scene, size_t i) {
  const int K = scene.sh_per_channel();
  Eigen::Vector3f c;
  for (int ch = 0; ch < 3; ++ch)
    c[ch] = std::clamp(float(0.5 + kShC0Double * scene.sh[(i * 3 + ch) * K]), 0.f, 1.f);
  return c;
}

Clustering singleton_clustering(size_t n) {
  Clustering c;
  c.cluster_count = int(n);
  c.label.resize(n);
  std::iota(c.label.begin(), c.label.end(), 0);
  build_cluster_members(c);
  return c;
}

namespace {

// The seed grid over the scene's bounds: cell params.voxel_size, or bounds diagonal / 20 when it
// is 0. Fails when the grid would hold more than max(1e6, 4 n) cells.
Result<Grid> seed_grid(const SplatScene& scene, const ClusterParams& params) {
  const size_t n = scene.size();
  const Aabb box = scene.bounds();
  const Eigen::Vector3d size = box.size().cast<double>();
  double s = params.voxel_size;
  if (!(s > 0)) s = std::max(1e-6, size.norm() / 20.0);
  if (!std::isfinite(s)) return fail("clustering voxel_size: expected a finite number, found ", s);
  Grid grid;
  grid.cell = s;
  grid.origin = box.min.cast<double>();
  const double cells = (std::floor(size.x() / s) + 1) * (std::floor(size.y() / s) + 1) * (std::floor(size.z() / s) + 1);
  const double max_cells = std::max(1.0e6, 4.0 * double(n));
  if (cells > max_cells)
    return fail("clustering voxel_size: ", s, " is too small for a scene of size ", size.x(), " x ", size.y(), " x ",
                size.z(), " (", cells, " voxels; at most ", max_cells, " allowed): expected at least ",
                std::cbrt(size.x() * size.y() * size.z() / max_cells));
  grid.nx = int(std::floor(size.x() / s)) + 1;
  grid.ny = int(std::floor(size.y() / s)) + 1;
  grid.nz = int(std::floor(size.z() / s)) + 1;
  return grid;
}

// Cluster centres (position, colour, anchor flag) of the assignment rounds; dead ones lost every member.
struct Centres {
  std::vector<float> pos, col;  // (k x 3)
  std::vector<uint8_t> flag;    // (k)
  std::vector<uint8_t> alive;   // (k)
  int count() const { return int(flag.size()); }
};

// One centre per (voxel, anchor flag) that holds a Gaussian: the Gaussian nearest the voxel centre
// (ties: lowest index). Writes each Gaussian's initial label (the seed of its voxel and flag).
Centres seed_centres(const SplatScene& scene, const Grid& grid, const std::vector<uint8_t>& flag,
                     const std::vector<float>& color, const std::vector<uint32_t>& cell_of, std::vector<int>& label) {
  const size_t n = scene.size();
  const double s = grid.cell;
  const size_t slots = 2 * grid.cells();
  std::vector<float> best_d(slots, std::numeric_limits<float>::infinity());
  std::vector<int> best_i(slots, -1);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i c = grid.coord(&scene.positions[3 * i]);
    float d = 0;
    for (int a = 0; a < 3; ++a) {
      const float centre = float(grid.origin[a] + (c[a] + 0.5) * s);
      d += (scene.positions[3 * i + a] - centre) * (scene.positions[3 * i + a] - centre);
    }
    const size_t slot = 2 * size_t(cell_of[i]) + flag[i];
    if (d < best_d[slot]) best_d[slot] = d, best_i[slot] = int(i);
  }
  std::vector<int> seed_of_slot(slots, -1);
  Centres centres;
  int k = 0;
  for (size_t slot = 0; slot < slots; ++slot) {
    if (best_i[slot] < 0) continue;
    const size_t i = size_t(best_i[slot]);
    for (int a = 0; a < 3; ++a) centres.pos.push_back(scene.positions[3 * i + a]), centres.col.push_back(color[3 * i + a]);
    centres.flag.push_back(flag[i]);
    seed_of_slot[slot] = k++;
  }
  centres.alive.assign(k, 1);
  label.resize(n);
  for (size_t i = 0; i < n; ++i) label[i] = seed_of_slot[2 * size_t(cell_of[i]) + flag[i]];
  return centres;
}

// Assignment: each Gaussian moves to the live centre of its own anchor flag, among those in its 27
// neighbouring voxels, with the least D^2 = |dp|^2 / s^2 + color_weight^2 |dc|^2 (ties: lowest id;
// none in reach: it keeps its label).
void assign_to_centres(const SplatScene& scene, const Grid& grid, const std::vector<float>& color,
                       const std::vector<uint8_t>& flag, const Centres& centres, double color_weight,
                       std::vector<int>& label) {
  const size_t n = scene.size();
  const int k = centres.count();
  const double s = grid.cell;
  const double inv_s2 = 1.0 / (s * s), w2 = color_weight * color_weight;
  // Centre grid (CSR by cell), ids ascending within a cell.
  std::vector<uint32_t> grid_start(grid.cells() + 1, 0), grid_ids;
  std::vector<uint32_t> centre_cell(k);
  for (int c = 0; c < k; ++c) {
    if (!centres.alive[c]) continue;
    centre_cell[c] = uint32_t(grid.index(grid.coord(&centres.pos[3 * c])));
    ++grid_start[centre_cell[c] + 1];
  }
  for (size_t c = 0; c < grid.cells(); ++c) grid_start[c + 1] += grid_start[c];
  grid_ids.resize(grid_start.back());
  {
    std::vector<uint32_t> fill(grid_start.begin(), grid_start.end() - 1);
    for (int c = 0; c < k; ++c)
      if (centres.alive[c]) grid_ids[fill[centre_cell[c]]++] = uint32_t(c);
  }
  parallel_for(n, 4096, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const float* p = &scene.positions[3 * i];
      const float* col = &color[3 * i];
      const Eigen::Vector3i c = grid.coord(p);
      double best = std::numeric_limits<double>::infinity();
      int best_c = label[i];
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = c.z() + dz;
        if (z < 0 || z >= grid.nz) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = c.y() + dy;
          if (y < 0 || y >= grid.ny) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = c.x() + dx;
            if (x < 0 || x >= grid.nx) continue;
            const size_t cell = (size_t(z) * grid.ny + y) * grid.nx + x;
            for (uint32_t j = grid_start[cell]; j < grid_start[cell + 1]; ++j) {
              const uint32_t cc = grid_ids[j];
              if (centres.flag[cc] != flag[i]) continue;
              const float* q = &centres.pos[3 * cc];
              const float* qc = &centres.col[3 * cc];
              double ds = 0, dc = 0;
              for (int a = 0; a < 3; ++a) {
                ds += double(p[a] - q[a]) * double(p[a] - q[a]);
                dc += double(col[a] - qc[a]) * double(col[a] - qc[a]);
              }
              const double d = ds * inv_s2 + w2 * dc;
              if (d < best || (d == best && int(cc) < best_c)) best = d, best_c = int(cc);
            }
          }
        }
      }
      label[i] = best_c;
    }
  });
}

// Centre update: each centre moves to the mean position and colour of its members (summed in
// index order: deterministic); a centre without members dies.
void update_centres(const SplatScene& scene, const std::vector<float>& color, const std::vector<int>& label,
                    Centres& centres) {
  const int k = centres.count();
  std::vector<double> sum(6 * size_t(k), 0.0);
  std::vector<int> cnt(k, 0);
  for (size_t i = 0; i < scene.size(); ++i) {
    const int l = label[i];
    ++cnt[l];
    for (int a = 0; a < 3; ++a) sum[6 * l + a] += scene.positions[3 * i + a], sum[6 * l + 3 + a] += color[3 * i + a];
  }
  for (int c = 0; c < k; ++c) {
    if (cnt[c] == 0) { centres.alive[c] = 0; continue; }
    for (int a = 0; a < 3; ++a)
      centres.pos[3 * c + a] = float(sum[6 * c + a] / cnt[c]), centres.col[3 * c + a] = float(sum[6 * c + 3 + a] / cnt[c]);
  }
}

}  // namespace

Result<Clustering> cluster_gaussians(const SplatScene& scene, const ClusterParams& params,
                                     const std::vector<uint8_t>* anchored) {
  const size_t n = scene.size();
  if (auto st = check_cluster_params(params); !st) return st.error();
  if (anchored && anchored->size() != n) return fail("anchor mask: expected ", n, " entries, found ", anchored->size());
  Clustering out;
  if (n == 0) { build_cluster_members(out); return out; }
  auto grid = seed_grid(scene, params);
  if (!grid) return grid.error();
  out.voxel_size = grid->cell;
  out.connect_cell_size = params.connect_cell * grid->cell;

  std::vector<uint8_t> flag(n, 0);
  if (anchored) for (size_t i = 0; i < n; ++i) flag[i] = (*anchored)[i] ? 1 : 0;
  std::vector<float> color(3 * n);
  std::vector<uint32_t> cell_of(n);
  parallel_for(n, 16384, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const Eigen::Vector3f c = base_color(scene, i);
      for (int a = 0; a < 3; ++a) color[3 * i + a] = c[a];
      cell_of[i] = uint32_t(grid->index(grid->coord(&scene.positions[3 * i])));
    }
  });
  std::vector<int> label;
  Centres centres = seed_centres(scene, *grid, flag, color, cell_of, label);
  for (int it = 0; it < params.iterations; ++it) {
    assign_to_centres(scene, *grid, color, flag, centres, params.color_weight, label);
    update_centres(scene, color, label, centres);
  }
  out.label = enforce_connectivity(scene, label, flag, out.connect_cell_size, params.min_cluster_size);
  out.cluster_count = 0;
  for (int l : out.label) out.cluster_count = std::max(out.cluster_count, l + 1);
  build_cluster_members(out);
  return out;
}

ClusterBodies cluster_bodies(const SplatScene& scene, const std::vector<double>& masses, const Clustering& clustering,
                             double confidence, bool own_inertia) {
  const int K = clustering.cluster_count;
  ClusterBodies b;
  b.mass.assign(K, 0.0);
  b.com.assign(K, Eigen::Vector3d::Zero());
  b.inertia.assign(K, Eigen::Matrix3d::Zero());
  b.count.assign(K, 0.0);
  b.offset_sum.assign(K, Eigen::Vector3d::Zero());
  b.offset_moment.assign(K, Eigen::Matrix3d::Zero());
  b.mass_offset_sum.assign(K, Eigen::Vector3d::Zero());
  b.mass_offset_moment.assign(K, Eigen::Matrix3d::Zero());
  b.radius.assign(K, 0.0);
  const double q = chi2_3_quantile(confidence);
  parallel_for(size_t(K), 64, [&](size_t kb, size_t ke) {
    for (size_t k = kb; k < ke; ++k) {
      double m_sum = 0;
      Eigen::Vector3d mp = Eigen::Vector3d::Zero();
      for (uint32_t j = clustering.member_start[k]; j < clustering.member_start[k + 1]; ++j) {
        const uint32_t i = clustering.members[j];
        m_sum += masses[i];
        mp += masses[i] * scene.position(i).cast<double>();
      }
      const Eigen::Vector3d com = m_sum > 0 ? Eigen::Vector3d(mp / m_sum) : Eigen::Vector3d::Zero();
      Eigen::Matrix3d I = Eigen::Matrix3d::Zero(), S = Eigen::Matrix3d::Zero(), mS = Eigen::Matrix3d::Zero();
      Eigen::Vector3d s = Eigen::Vector3d::Zero(), ms = Eigen::Vector3d::Zero();
      double radius = 0;
      for (uint32_t j = clustering.member_start[k]; j < clustering.member_start[k + 1]; ++j) {
        const uint32_t i = clustering.members[j];
        const Eigen::Vector3d r = scene.position(i).cast<double>() - com;
        const Eigen::Matrix3d rr = r * r.transpose();
        I += masses[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - rr);
        const Eigen::Vector3d sc = scene.log_scale(i).cast<double>().array().exp();
        if (own_inertia) {
          const Eigen::Matrix3d cov = covariance(scene, i).cast<double>();
          I += masses[i] * (q / 5.0) * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
        }
        s += r;
        S += rr;
        ms += masses[i] * r;
        mS += masses[i] * rr;
        radius = std::max(radius, r.norm() + std::sqrt(q) * sc.maxCoeff());
      }
      b.mass[k] = m_sum;
      b.com[k] = com;
      b.inertia[k] = I;
      b.count[k] = double(clustering.size_of(int(k)));
      b.offset_sum[k] = s;
      b.offset_moment[k] = S;
      b.mass_offset_sum[k] = ms;
      b.mass_offset_moment[k] = mS;
      b.radius[k] = radius;
    }
  });
  return b;
}

}  // namespace cine
