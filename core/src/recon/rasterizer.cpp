#include "cine/recon/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <bit>
#include <cstring>

#include "cine/parallel.h"
#include "cine/recon/sh_gradients.h"
#include "cine/render/splat_constants.h"

namespace cine::recon {
namespace {

constexpr int kTilePixels = kTileSize * kTileSize;
constexpr int kEntryGrad = 9;  // dmx dmy dA dB dC dopacity dr dg db

struct Rot {
  float m[3][3];
};

// Rotation of the normalised quaternion (w x y z) and the norm used.
Rot quat_rotation(const float* q, float* norm_out) {
  const float n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const float w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  if (norm_out) *norm_out = n;
  return Rot{{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
              {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
              {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

// M = J·W (2x3) for camera-space centre t, with the reference's clamping of x/z and y/z.
struct Projection {
  float M[2][3];
  float u, v;          // clamped x/z, y/z
  bool clamp_u, clamp_v;
};

Projection projection(const float t[3], const Camera& cam, const Mat3f& W) {
  const float tan_x = 0.5f * float(cam.width) / cam.fx, tan_y = 0.5f * float(cam.height) / cam.fy;
  const float lim_x = kFrustumClampFactor * tan_x, lim_y = kFrustumClampFactor * tan_y;
  Projection p;
  const float txtz = t[0] / t[2], tytz = t[1] / t[2];
  p.u = std::min(lim_x, std::max(-lim_x, txtz));
  p.v = std::min(lim_y, std::max(-lim_y, tytz));
  p.clamp_u = p.u != txtz;
  p.clamp_v = p.v != tytz;
  const float J00 = cam.fx / t[2], J02 = -cam.fx * p.u / t[2];
  const float J11 = cam.fy / t[2], J12 = -cam.fy * p.v / t[2];
  for (int c = 0; c < 3; ++c) {
    p.M[0][c] = J00 * W(0, c) + J02 * W(2, c);
    p.M[1][c] = J11 * W(1, c) + J12 * W(2, c);
  }
  return p;
}

// Stable LSD radix sort of (key << 32 | index) by the high 32 bits; ties keep index order.
void radix_sort(std::vector<uint64_t>& keys, std::vector<uint64_t>& tmp) {
  tmp.resize(keys.size());
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = 32 + 8 * pass;
    uint32_t count[257] = {0};
    for (uint64_t k : keys) ++count[((k >> shift) & 0xff) + 1];
    for (int i = 0; i < 256; ++i) count[i + 1] += count[i];
    for (uint64_t k : keys) tmp[count[(k >> shift) & 0xff]++] = k;
    keys.swap(tmp);
  }
}

// Taylor polynomial of exp(r) for |r| <= ln2/2 (degree 6), shared by the scalar and the 4-lane
// path so both do the same operation sequence.
template <class T>
inline T exp_poly(T r) {
  T p = T{} + 1.f / 720.f;
  p = p * r + 1.f / 120.f;
  p = p * r + 1.f / 24.f;
  p = p * r + 1.f / 6.f;
  p = p * r + 0.5f;
  p = p * r + 1.f;
  return p * r + 1.f;
}

// exp for x <= 0 with ~1 ulp error, written so loops over pixels vectorise (no libm call).
inline float fast_exp(float x) {
  x = std::min(std::max(x, -87.f), 0.f);
  const float t = x * 1.44269504088896341f;
  const float n = (t + 12582912.f) - 12582912.f;  // round to nearest integer
  const float r = (x - n * 0.693145751953125f) - n * 1.428606765330187045e-06f;
  const float p = exp_poly(r);
  const int32_t bits = (int32_t(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}

// 4-lane vectors (GCC/Clang vector extensions; SSE2 on any x86-64, NEON on arm64). Every lane
// does exactly the scalar operation sequence, so results do not depend on the lane a pixel falls in.
typedef float f8 __attribute__((vector_size(16)));
typedef int32_t i8 __attribute__((vector_size(16)));
constexpr int kLanes = 4;
inline f8 load8(const float* p) { f8 v; std::memcpy(&v, p, sizeof v); return v; }
inline void store8(float* p, f8 v) { std::memcpy(p, &v, sizeof v); }
inline f8 splat8(float x) { return f8{x, x, x, x}; }
inline float sum8(f8 v) {
  float s = 0.f;
  for (int j = 0; j < kLanes; ++j) s += v[j];
  return s;
}
inline f8 select8(i8 m, f8 a, f8 b) { return m ? a : b; }
inline f8 fast_exp8(f8 x) {
  x = select8(x < -87.f, splat8(-87.f), x);
  x = select8(x > 0.f, splat8(0.f), x);
  const f8 t = x * 1.44269504088896341f;
  const f8 n = (t + 12582912.f) - 12582912.f;
  const f8 r = (x - n * 0.693145751953125f) - n * 1.428606765330187045e-06f;
  const f8 p = exp_poly(r);
  const i8 bits = (__builtin_convertvector(n, i8) + 127) << 23;
  return p * std::bit_cast<f8>(bits);
}
const f8 kIota = {0, 1, 2, 3};

// Pixels of row y (inclusive range) where the splat's ½dᵀQd <= tau (its 1/255 ellipse), widened by
// a hair so float rounding never drops a pixel the reference would blend; intersected with [lo, hi].
inline bool row_span(const PackedSplat& e, float tau, int y, int lo, int hi, int& x0, int& x1) {
  const float dy = e.my - float(y);
  const float disc = e.B * e.B * dy * dy - e.A * (e.C * dy * dy - 2.f * tau);
  if (disc < 0.f) return false;
  const float root = std::sqrt(disc);
  const float dx_lo = (-e.B * dy - root) / e.A, dx_hi = (-e.B * dy + root) / e.A;  // d = centre - pixel
  x0 = std::max(lo, int(std::ceil(e.mx - dx_hi - 0.01f)));
  x1 = std::min(hi, int(std::floor(e.mx - dx_lo + 0.01f)));
  return x0 <= x1;
}

inline void tile_bounds(const ForwardState& st, int tile, int& tx0, int& ty0, int& tx1, int& ty1) {
  tx0 = (tile % st.tiles_x) * kTileSize;
  ty0 = (tile / st.tiles_x) * kTileSize;
  tx1 = std::min(tx0 + kTileSize, st.width) - 1;
  ty1 = std::min(ty0 + kTileSize, st.height) - 1;
}

}  // namespace

void render_forward(const SplatScene& scene, const Camera& camera, const RasterSettings& settings,
                    ForwardState& st) {
  const size_t n = scene.size();
  const int K = scene.sh_per_channel();
  const int degree = settings.sh_degree < 0 ? scene.sh_degree : std::min(settings.sh_degree, scene.sh_degree);
  st.width = camera.width;
  st.height = camera.height;
  st.sh_degree = degree;
  st.tiles_x = (camera.width + kTileSize - 1) / kTileSize;
  st.tiles_y = (camera.height + kTileSize - 1) / kTileSize;
  const int tiles = st.tiles_x * st.tiles_y;
  st.cam.resize(3 * n);
  st.mean2d.resize(2 * n);
  st.cov2d.resize(3 * n);
  st.conic.resize(3 * n);
  st.opacity.resize(n);
  st.color.resize(3 * n);
  st.clamped.resize(3 * n);
  st.dir.resize(3 * n);
  st.radius.resize(n);
  st.depth.resize(n);
  st.rect.resize(4 * n);
  st.box.resize(4 * n);
  st.gauss_offsets.resize(n + 1);

  const Mat3f W = camera.R;
  const Vec3f campos = camera.center();

  // 1. Per-Gaussian projection (independent per index).
  parallel_for(n, 1024, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      st.radius[i] = 0;
      st.gauss_offsets[i + 1] = 0;
      const float* p = &scene.positions[3 * i];
      float* t = &st.cam[3 * i];
      for (int r = 0; r < 3; ++r) t[r] = W(r, 0) * p[0] + W(r, 1) * p[1] + W(r, 2) * p[2] + camera.t[r];
      if (t[2] <= kNearCull) continue;
      // 3D covariance Σ = N Nᵀ, N = R·diag(s).
      const Rot R = quat_rotation(&scene.rotations[4 * i], nullptr);
      float N[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) N[a][b] = R.m[a][b] * std::exp(scene.log_scales[3 * i + b]);
      float S[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) S[a][b] = N[a][0] * N[b][0] + N[a][1] * N[b][1] + N[a][2] * N[b][2];
      const Projection pr = projection(t, camera, W);
      float MS[2][3];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 3; ++b) MS[a][b] = pr.M[a][0] * S[0][b] + pr.M[a][1] * S[1][b] + pr.M[a][2] * S[2][b];
      const float ca = MS[0][0] * pr.M[0][0] + MS[0][1] * pr.M[0][1] + MS[0][2] * pr.M[0][2] + kCov2dDilation;
      const float cb = MS[0][0] * pr.M[1][0] + MS[0][1] * pr.M[1][1] + MS[0][2] * pr.M[1][2];
      const float cc = MS[1][0] * pr.M[1][0] + MS[1][1] * pr.M[1][1] + MS[1][2] * pr.M[1][2] + kCov2dDilation;
      const float det = ca * cc - cb * cb;
      if (det == 0.f) continue;
      const float det_inv = 1.f / det;
      const float A = cc * det_inv, B = -cb * det_inv, C = ca * det_inv;
      const float mid = 0.5f * (ca + cc);
      const float disc = std::sqrt(std::max(kEigenvalueFloor, mid * mid - det));
      const float lambda1 = mid + disc, lambda2 = mid - disc;
      const int radius = int(std::ceil(kRadiusSigmas * std::sqrt(std::max(lambda1, lambda2))));
      const float mx = camera.fx * t[0] / t[2] + camera.cx - 0.5f;
      const float my = camera.fy * t[1] / t[2] + camera.cy - 0.5f;
      int32_t* rc = &st.rect[4 * i];
      rc[0] = std::min(st.tiles_x, std::max(0, int((mx - float(radius)) / kTileSize)));
      rc[1] = std::min(st.tiles_y, std::max(0, int((my - float(radius)) / kTileSize)));
      rc[2] = std::min(st.tiles_x, std::max(0, int((mx + float(radius) + kTileSize - 1) / kTileSize)));
      rc[3] = std::min(st.tiles_y, std::max(0, int((my + float(radius) + kTileSize - 1) / kTileSize)));
      const int touched = (rc[2] - rc[0]) * (rc[3] - rc[1]);
      if (touched == 0) continue;
      const float op = sigmoid(scene.opacity_logits[i]);
      // Pixel box where op·G >= 1/255 is possible: ½ dᵀQd <= ln(255·op)  =>  |dx| <= sqrt(2 ln(255 op)·a).
      const float tau = std::log(255.f * op);
      if (!(tau > 0.f)) continue;  // never reaches 1/255 anywhere: contributes nothing
      const float ex = std::sqrt(2.f * tau * ca) * 1.001f + 0.01f;
      const float ey = std::sqrt(2.f * tau * cc) * 1.001f + 0.01f;
      const int bx0 = std::max(0, int(std::ceil(mx - ex))), bx1 = std::min(camera.width - 1, int(std::floor(mx + ex)));
      const int by0 = std::max(0, int(std::ceil(my - ey))), by1 = std::min(camera.height - 1, int(std::floor(my + ey)));
      if (bx0 > bx1 || by0 > by1) continue;
      int16_t* bx = &st.box[4 * i];
      bx[0] = int16_t(bx0), bx[1] = int16_t(bx1), bx[2] = int16_t(by0), bx[3] = int16_t(by1);
      // Colour from SH in the view direction.
      float dir[3] = {p[0] - campos.x(), p[1] - campos.y(), p[2] - campos.z()};
      const float len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (float& d : dir) d /= len;
      float rgb[3];
      sh_color(degree, scene.sh_of(i), K, dir, rgb);
      for (int c = 0; c < 3; ++c) {
        st.clamped[3 * i + c] = rgb[c] < 0.f;
        st.color[3 * i + c] = std::max(rgb[c], 0.f);
        st.dir[3 * i + c] = dir[c];
      }
      st.mean2d[2 * i] = mx, st.mean2d[2 * i + 1] = my;
      st.cov2d[3 * i] = ca, st.cov2d[3 * i + 1] = cb, st.cov2d[3 * i + 2] = cc;
      st.conic[3 * i] = A, st.conic[3 * i + 1] = B, st.conic[3 * i + 2] = C;
      st.opacity[i] = op;
      st.depth[i] = t[2];
      st.radius[i] = radius;
      st.gauss_offsets[i + 1] = uint32_t(touched);
    }
  });

  // 2. Depth order of the rendered Gaussians (ties by index), then tile lists in that order.
  st.sort_keys.clear();
  st.gauss_offsets[0] = 0;
  for (size_t i = 0; i < n; ++i) {
    st.gauss_offsets[i + 1] += st.gauss_offsets[i];
    if (st.radius[i] > 0) {
      uint32_t bits;
      std::memcpy(&bits, &st.depth[i], 4);  // positive floats order like their bit patterns
      st.sort_keys.push_back((uint64_t(bits) << 32) | uint64_t(i));
    }
  }
  radix_sort(st.sort_keys, st.sort_tmp);
  const uint32_t total = st.gauss_offsets[n];
  st.tile_offsets.assign(tiles + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    if (st.radius[i] <= 0) continue;
    const int32_t* rc = &st.rect[4 * i];
    for (int ty = rc[1]; ty < rc[3]; ++ty)
      for (int tx = rc[0]; tx < rc[2]; ++tx) ++st.tile_offsets[ty * st.tiles_x + tx + 1];
  }
  for (int t = 0; t < tiles; ++t) st.tile_offsets[t + 1] += st.tile_offsets[t];
  st.cursor.assign(st.tile_offsets.begin(), st.tile_offsets.end() - 1);
  st.entries.resize(total);
  st.entry_gaussian.resize(total);
  st.gauss_entries.resize(total);
  for (uint64_t key : st.sort_keys) {
    const uint32_t i = uint32_t(key & 0xffffffffu);
    const int32_t* rc = &st.rect[4 * i];
    PackedSplat ps;
    ps.mx = st.mean2d[2 * i], ps.my = st.mean2d[2 * i + 1];
    ps.A = st.conic[3 * i], ps.B = st.conic[3 * i + 1], ps.C = st.conic[3 * i + 2];
    ps.opacity = st.opacity[i];
    ps.r = st.color[3 * i], ps.g = st.color[3 * i + 1], ps.b = st.color[3 * i + 2];
    ps.tau = std::log(255.f * ps.opacity) * 1.001f + 1e-4f;
    ps.x0 = st.box[4 * i], ps.x1 = st.box[4 * i + 1], ps.y0 = st.box[4 * i + 2], ps.y1 = st.box[4 * i + 3];
    uint32_t j = st.gauss_offsets[i];
    for (int ty = rc[1]; ty < rc[3]; ++ty)
      for (int tx = rc[0]; tx < rc[2]; ++tx) {
        const uint32_t pos = st.cursor[ty * st.tiles_x + tx]++;
        st.entries[pos] = ps;
        st.entry_gaussian[pos] = i;
        st.gauss_entries[j++] = pos;
      }
  }

  // 3. Front-to-back compositing per tile. Splat-outer, pixel-inner: each pixel still sees the
  // splats in depth order and stops exactly where the reference stops.
  const size_t npix = size_t(camera.width) * camera.height;
  st.final_T.resize(npix);
  st.n_contrib.resize(npix);
  if (st.image.width != camera.width || st.image.height != camera.height || st.image.channels != 3)
    st.image = Image(camera.width, camera.height, 3);
  const Vec3f bg = settings.background;
  parallel_for(size_t(tiles), 1, [&](size_t tb, size_t te) {
    for (size_t tile = tb; tile < te; ++tile) {
      int tx0, ty0, tx1, ty1;
      tile_bounds(st, int(tile), tx0, ty0, tx1, ty1);
      // Padded by one vector so a row's last chunk may read/write (unchanged) lanes past its end.
      constexpr int kPad = kTilePixels + kLanes;
      alignas(64) float T[kPad], Cr[kPad], Cg[kPad], Cb[kPad], done[kPad];
      alignas(64) int32_t last[kPad];
      for (int p = 0; p < kPad; ++p) T[p] = 1.f, Cr[p] = Cg[p] = Cb[p] = 0.f, last[p] = 0, done[p] = 0.f;
      const int valid = (tx1 - tx0 + 1) * (ty1 - ty0 + 1);
      int ndone = 0;
      const uint32_t e0 = st.tile_offsets[tile], e1 = st.tile_offsets[tile + 1];
      for (uint32_t k = e0; k < e1 && ndone < valid; ++k) {
        const PackedSplat& e = st.entries[k];
        const int xl = std::max<int>(e.x0, tx0), xh = std::min<int>(e.x1, tx1);
        const int y0 = std::max<int>(e.y0, ty0), y1 = std::min<int>(e.y1, ty1);
        const int32_t kv = int32_t(k - e0 + 1);
        const i8 kk = {kv, kv, kv, kv};
        for (int y = y0; y <= y1; ++y) {
          int x0, x1;
          if (!row_span(e, e.tau, y, xl, xh, x0, x1)) continue;
          const float dy = e.my - float(y);
          const f8 ddy = splat8(dy);
          const int row = (y - ty0) * kTileSize - tx0;
          for (int xc = x0; xc <= x1; xc += kLanes) {
            const int p = row + xc;
            const f8 xs = float(xc) + kIota;
            const f8 dx = e.mx - xs;
            const f8 power = -0.5f * (e.A * dx * dx + e.C * ddy * ddy) - e.B * dx * ddy;
            f8 alpha = e.opacity * fast_exp8(power);
            alpha = select8(alpha > kMaxAlpha, splat8(kMaxAlpha), alpha);
            const f8 t = load8(T + p), d = load8(done + p);
            const i8 live = (xs <= float(x1)) & (d == 0.f) & (power <= 0.f) & (alpha >= kMinAlpha);
            const f8 test_T = t * (1.f - alpha);
            const i8 stop = live & (test_T < kTransmittanceStop);
            const i8 blend = live & ~stop;
            const f8 w = select8(blend, alpha * t, splat8(0.f));
            store8(Cr + p, load8(Cr + p) + e.r * w);
            store8(Cg + p, load8(Cg + p) + e.g * w);
            store8(Cb + p, load8(Cb + p) + e.b * w);
            store8(T + p, select8(blend, test_T, t));
            store8(done + p, select8(stop, splat8(1.f), d));
            i8 l;
            std::memcpy(&l, last + p, sizeof l);
            l = blend ? kk : l;
            std::memcpy(last + p, &l, sizeof l);
            for (int j = 0; j < kLanes; ++j) ndone += stop[j] != 0;
          }
        }
      }
      for (int y = ty0; y <= ty1; ++y)
        for (int x = tx0; x <= tx1; ++x) {
          const int p = (y - ty0) * kTileSize + (x - tx0);
          const size_t pix = size_t(y) * camera.width + x;
          st.final_T[pix] = T[p];
          st.n_contrib[pix] = last[p];
          float* out = &st.image.pixels[3 * pix];
          out[0] = Cr[p] + T[p] * bg.x();
          out[1] = Cg[p] + T[p] * bg.y();
          out[2] = Cb[p] + T[p] * bg.z();
        }
    }
  });
}

void render_backward(const SplatScene& scene, const Camera& camera, const RasterSettings& settings,
                     ForwardState& st, const std::vector<float>& dl_dimage, SplatGradients& grads,
                     std::vector<float>* mean2d_grad) {
  const size_t n = scene.size();
  const int K = scene.sh_per_channel();
  const int tiles = st.tiles_x * st.tiles_y;
  const Vec3f bg = settings.background;
  st.entry_grads.resize(size_t(st.tile_offsets[tiles]) * kEntryGrad);

  // 1. Back-to-front per tile, as renderCUDA's backward: each (splat, tile) pair gets its partials.
  parallel_for(size_t(tiles), 1, [&](size_t tb, size_t te) {
    for (size_t tile = tb; tile < te; ++tile) {
      int tx0, ty0, tx1, ty1;
      tile_bounds(st, int(tile), tx0, ty0, tx1, ty1);
      const uint32_t e0 = st.tile_offsets[tile], e1 = st.tile_offsets[tile + 1];
      std::fill(st.entry_grads.begin() + size_t(e0) * kEntryGrad, st.entry_grads.begin() + size_t(e1) * kEntryGrad, 0.f);
      constexpr int kPad = kTilePixels + kLanes;  // a row's last chunk may touch lanes past its end
      alignas(64) float T[kPad], Tf[kPad], acc[3][kPad], last_alpha[kPad], last_c[3][kPad];
      alignas(64) float dpix[3][kPad], bg_dot[kPad];
      alignas(64) int32_t ncon[kPad];
      int32_t max_contrib = 0;
      for (int p = 0; p < kPad; ++p) {
        ncon[p] = 0;
        T[p] = Tf[p] = 1.f, last_alpha[p] = 0.f, bg_dot[p] = 0.f;
        for (int c = 0; c < 3; ++c) acc[c][p] = last_c[c][p] = dpix[c][p] = 0.f;
      }
      for (int y = ty0; y <= ty1; ++y)
        for (int x = tx0; x <= tx1; ++x) {
          const int p = (y - ty0) * kTileSize + (x - tx0);
          const size_t pix = size_t(y) * st.width + x;
          ncon[p] = int32_t(st.n_contrib[pix]);
          max_contrib = std::max(max_contrib, ncon[p]);
          T[p] = Tf[p] = st.final_T[pix];
          for (int c = 0; c < 3; ++c) dpix[c][p] = dl_dimage[3 * pix + c];
          bg_dot[p] = bg.x() * dpix[0][p] + bg.y() * dpix[1][p] + bg.z() * dpix[2][p];
        }
      for (int32_t kk = max_contrib; kk-- > 0;) {
        const uint32_t k = e0 + uint32_t(kk);
        const PackedSplat& e = st.entries[k];
        const int xl = std::max<int>(e.x0, tx0), xh = std::min<int>(e.x1, tx1);
        const int y0 = std::max<int>(e.y0, ty0), y1 = std::min<int>(e.y1, ty1);
        // Lane-wise partial sums, reduced in lane order at the end (fixed order: deterministic).
        const f8 z = splat8(0.f);
        f8 vmx = z, vmy = z, vA = z, vB = z, vC = z, vop = z, vr = z, vg = z, vb = z;
        const i8 kkv = {int32_t(kk), int32_t(kk), int32_t(kk), int32_t(kk)};
        for (int y = y0; y <= y1; ++y) {
          int sx0, sx1;
          if (!row_span(e, e.tau, y, xl, xh, sx0, sx1)) continue;
          const f8 dy = splat8(e.my - float(y));
          const int row = (y - ty0) * kTileSize - tx0;
          for (int xc = sx0; xc <= sx1; xc += kLanes) {
            const int p = row + xc;
            const f8 xs = float(xc) + kIota;
            const f8 dx = e.mx - xs;
            const f8 power = -0.5f * (e.A * dx * dx + e.C * dy * dy) - e.B * dx * dy;
            const f8 G = fast_exp8(power);
            const f8 raw = e.opacity * G;
            const f8 alpha = select8(raw > kMaxAlpha, splat8(kMaxAlpha), raw);
            i8 nc;
            std::memcpy(&nc, ncon + p, sizeof nc);
            const i8 live = (xs <= float(sx1)) & (kkv < nc) & (power <= 0.f) & (alpha >= kMinAlpha);
            const f8 one_minus = 1.f - alpha;
            const f8 t_old = load8(T + p);
            const f8 t = select8(live, t_old / one_minus, t_old);
            store8(T + p, t);
            const f8 w = alpha * t;
            const f8 la = load8(last_alpha + p);
            const f8 a0o = load8(acc[0] + p), a1o = load8(acc[1] + p), a2o = load8(acc[2] + p);
            const f8 a0 = select8(live, la * load8(last_c[0] + p) + (1.f - la) * a0o, a0o);
            const f8 a1 = select8(live, la * load8(last_c[1] + p) + (1.f - la) * a1o, a1o);
            const f8 a2 = select8(live, la * load8(last_c[2] + p) + (1.f - la) * a2o, a2o);
            store8(acc[0] + p, a0), store8(acc[1] + p, a1), store8(acc[2] + p, a2);
            const f8 d0 = load8(dpix[0] + p), d1 = load8(dpix[1] + p), d2 = load8(dpix[2] + p);
            f8 dl_dalpha = (e.r - a0) * d0 + (e.g - a1) * d1 + (e.b - a2) * d2;
            dl_dalpha = dl_dalpha * t;
            dl_dalpha = dl_dalpha + (-load8(Tf + p) / one_minus) * load8(bg_dot + p);
            store8(last_alpha + p, select8(live, alpha, la));
            store8(last_c[0] + p, select8(live, splat8(e.r), load8(last_c[0] + p)));
            store8(last_c[1] + p, select8(live, splat8(e.g), load8(last_c[1] + p)));
            store8(last_c[2] + p, select8(live, splat8(e.b), load8(last_c[2] + p)));
            // Where alpha is clamped at 0.99 it depends on neither opacity nor shape.
            const f8 shape = select8(live & (raw < kMaxAlpha), dl_dalpha, z);
            const f8 cw = select8(live, w, z);
            vr += cw * d0, vg += cw * d1, vb += cw * d2;
            vop += G * shape;
            const f8 dl_dG = e.opacity * shape;
            const f8 gdx = G * dx, gdy = G * dy;
            vmx += dl_dG * (-gdx * e.A - gdy * e.B);
            vmy += dl_dG * (-gdy * e.C - gdx * e.B);
            vA += -0.5f * gdx * dx * dl_dG;
            vB += -gdx * dy * dl_dG;
            vC += -0.5f * gdy * dy * dl_dG;
          }
        }
        const float gmx = sum8(vmx), gmy = sum8(vmy), gA = sum8(vA), gB = sum8(vB), gC = sum8(vC);
        const float gop = sum8(vop), gr = sum8(vr), gg = sum8(vg), gb = sum8(vb);
        float* g = &st.entry_grads[size_t(k) * kEntryGrad];
        g[0] = gmx, g[1] = gmy, g[2] = gA, g[3] = gB, g[4] = gC, g[5] = gop, g[6] = gr, g[7] = gg, g[8] = gb;
      }
    }
  });

  // 2. Per Gaussian: sum its tiles' partials in tile order, then the chain rule back to parameters.
  grads.reset_like(scene);
  if (mean2d_grad) mean2d_grad->assign(2 * n, 0.f);
  const Mat3f W = camera.R;
  const int degree = st.sh_degree;
  parallel_for(n, 512, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      if (st.radius[i] <= 0) continue;
      float g[kEntryGrad] = {0};
      for (uint32_t j = st.gauss_offsets[i]; j < st.gauss_offsets[i + 1]; ++j) {
        const float* eg = &st.entry_grads[size_t(st.gauss_entries[j]) * kEntryGrad];
        for (int c = 0; c < kEntryGrad; ++c) g[c] += eg[c];
      }
      if (mean2d_grad) (*mean2d_grad)[2 * i] = g[0], (*mean2d_grad)[2 * i + 1] = g[1];
      const float* t = &st.cam[3 * i];
      float dt[3] = {0, 0, 0};
      float dpos[3] = {0, 0, 0};
      // Colour -> SH coefficients and view direction.
      float dcol[3];
      for (int c = 0; c < 3; ++c) dcol[c] = st.clamped[3 * i + c] ? 0.f : g[6 + c];
      float ddir[3] = {0, 0, 0};
      const float* dir = &st.dir[3 * i];
      sh_color_backward(degree, scene.sh_of(i), K, dir, dcol, &grads.sh[i * 3 * K], ddir);
      {
        const float* p = &scene.positions[3 * i];
        const Vec3f cp = camera.center();
        const float v[3] = {p[0] - cp.x(), p[1] - cp.y(), p[2] - cp.z()};
        const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        const float dot = ddir[0] * dir[0] + ddir[1] * dir[1] + ddir[2] * dir[2];
        for (int a = 0; a < 3; ++a) dpos[a] += (ddir[a] - dir[a] * dot) / len;
      }
      // Opacity.
      const float op = st.opacity[i];
      grads.opacity_logits[i] = g[5] * op * (1.f - op);
      // Centre in pixels -> camera space.
      dt[0] += g[0] * camera.fx / t[2];
      dt[1] += g[1] * camera.fy / t[2];
      dt[2] += -g[0] * camera.fx * t[0] / (t[2] * t[2]) - g[1] * camera.fy * t[1] / (t[2] * t[2]);
      // Conic -> dilated 2D covariance: dV = -Q·G·Q with G = [[dA, dB/2], [dB/2, dC]].
      const float A = st.conic[3 * i], B = st.conic[3 * i + 1], C = st.conic[3 * i + 2];
      const float G00 = g[2], G01 = 0.5f * g[3], G11 = g[4];
      const float QG00 = A * G00 + B * G01, QG01 = A * G01 + B * G11;
      const float QG10 = B * G00 + C * G01, QG11 = B * G01 + C * G11;
      const float dV[2][2] = {{-(QG00 * A + QG01 * B), -(QG00 * B + QG01 * C)},
                              {-(QG10 * A + QG11 * B), -(QG10 * B + QG11 * C)}};
      // V = M Σ Mᵀ: dΣ = Mᵀ dV M, dM = 2 dV M Σ.
      float norm;
      const Rot R = quat_rotation(&scene.rotations[4 * i], &norm);
      float s[3], N[3][3], S[3][3];
      for (int b = 0; b < 3; ++b) s[b] = std::exp(scene.log_scales[3 * i + b]);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) N[a][b] = R.m[a][b] * s[b];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) S[a][b] = N[a][0] * N[b][0] + N[a][1] * N[b][1] + N[a][2] * N[b][2];
      const Projection pr = projection(t, camera, W);
      float dVM[2][3];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 3; ++b) dVM[a][b] = dV[a][0] * pr.M[0][b] + dV[a][1] * pr.M[1][b];
      float dS[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) dS[a][b] = pr.M[0][a] * dVM[0][b] + pr.M[1][a] * dVM[1][b];
      float dM[2][3];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 3; ++b) dM[a][b] = 2.f * (dVM[a][0] * S[0][b] + dVM[a][1] * S[1][b] + dVM[a][2] * S[2][b]);
      // M = J W, J = [[fx/z, 0, -fx u/z], [0, fy/z, -fy v/z]].
      float dJ00 = 0, dJ02 = 0, dJ11 = 0, dJ12 = 0;
      for (int b = 0; b < 3; ++b) {
        dJ00 += dM[0][b] * W(0, b);
        dJ02 += dM[0][b] * W(2, b);
        dJ11 += dM[1][b] * W(1, b);
        dJ12 += dM[1][b] * W(2, b);
      }
      const float z = t[2], z2 = z * z;
      dt[2] += -camera.fx / z2 * dJ00 + camera.fx * pr.u / z2 * dJ02 - camera.fy / z2 * dJ11 + camera.fy * pr.v / z2 * dJ12;
      const float du = -camera.fx / z * dJ02, dv = -camera.fy / z * dJ12;
      if (!pr.clamp_u) dt[0] += du / z, dt[2] += -du * t[0] / z2;
      if (!pr.clamp_v) dt[1] += dv / z, dt[2] += -dv * t[1] / z2;
      // Camera space -> world.
      for (int a = 0; a < 3; ++a) dpos[a] += W(0, a) * dt[0] + W(1, a) * dt[1] + W(2, a) * dt[2];
      for (int a = 0; a < 3; ++a) grads.positions[3 * i + a] = dpos[a];
      // Σ = N Nᵀ: dN = 2 dΣ N (dΣ symmetric); N = R diag(s).
      float dN[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          dN[a][b] = (dS[a][0] + dS[0][a]) * N[0][b] + (dS[a][1] + dS[1][a]) * N[1][b] + (dS[a][2] + dS[2][a]) * N[2][b];
      float dR[3][3];
      for (int b = 0; b < 3; ++b) {
        float ds = 0.f;
        for (int a = 0; a < 3; ++a) ds += R.m[a][b] * dN[a][b], dR[a][b] = dN[a][b] * s[b];
        grads.log_scales[3 * i + b] = ds * s[b];
      }
      // R(q) for unit q, then the normalisation.
      const float* qr = &scene.rotations[4 * i];
      const float w = qr[0] / norm, x = qr[1] / norm, y = qr[2] / norm, zq = qr[3] / norm;
      const float dw = 2.f * (-zq * dR[0][1] + y * dR[0][2] + zq * dR[1][0] - x * dR[1][2] - y * dR[2][0] + x * dR[2][1]);
      const float dx = 2.f * (y * dR[0][1] + zq * dR[0][2] + y * dR[1][0] - 2.f * x * dR[1][1] - w * dR[1][2] +
                              zq * dR[2][0] + w * dR[2][1] - 2.f * x * dR[2][2]);
      const float dy = 2.f * (-2.f * y * dR[0][0] + x * dR[0][1] + w * dR[0][2] + x * dR[1][0] + zq * dR[1][2] -
                              w * dR[2][0] + zq * dR[2][1] - 2.f * y * dR[2][2]);
      const float dz = 2.f * (-2.f * zq * dR[0][0] - w * dR[0][1] + x * dR[0][2] + w * dR[1][0] - 2.f * zq * dR[1][1] +
                              y * dR[1][2] + x * dR[2][0] + y * dR[2][1]);
      const float qn[4] = {w, x, y, zq}, dq[4] = {dw, dx, dy, dz};
      const float qdot = w * dw + x * dx + y * dy + zq * dz;
      for (int a = 0; a < 4; ++a) grads.rotations[4 * i + a] = (dq[a] - qn[a] * qdot) / norm;
    }
  });
}

}  // namespace cine::recon
