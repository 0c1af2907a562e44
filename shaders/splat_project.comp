#version 450
// Per-splat projection, as the 3DGS reference forward pass (and cine's CPU reference renderer) does
// it: view-space cull at z <= near, 3D covariance R S S^T R^T, EWA Jacobian with the 1.3 * tan(fov)
// clamp, +0.3 dilation, conic, radius ceil(3 sqrt(lambda_max)), SH -> colour (+0.5, clamped at 0).
// Writes one record per splat, the depth sort key (float bits; culled = 0xffffffff) and its index,
// and counts the visible splats into the indirect draw command.
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer Positions { float positions[]; };  // (n x 3) dynamic
layout(std430, binding = 1) readonly buffer Rotations { vec4 rotations[]; };   // (n) w x y z, dynamic
layout(std430, binding = 2) readonly buffer LogScales { float log_scales[]; }; // (n x 3) static
layout(std430, binding = 3) readonly buffer Opacities { float opacity_logits[]; };  // (n) static
// SH per colour channel, (n x K) each: three buffers keep each under GL_MAX_SHADER_STORAGE_BLOCK_SIZE.
layout(std430, binding = 4) readonly buffer ShR { float sh_r[]; };
layout(std430, binding = 9) readonly buffer ShG { float sh_g[]; };
layout(std430, binding = 10) readonly buffer ShB { float sh_b[]; };

struct Projected {
  vec4 mean_radius_depth;  // pixel x, y (image row 0 = top), radius px, view depth
  vec4 conic_opacity;      // inverse 2D covariance (a, b, c) and opacity
  vec4 color;              // rgb
};
layout(std430, binding = 5) writeonly buffer ProjectedOut { Projected projected[]; };
layout(std430, binding = 6) writeonly buffer KeysOut { uint keys[]; };
layout(std430, binding = 7) writeonly buffer ValuesOut { uint values[]; };
// Two indirect draw commands: [0] instanced (4 vertices x visible instances), [1] expanded
// (6 vertices per visible splat, one instance).
layout(std430, binding = 8) buffer DrawCommands {
  uint instanced_vertex_count, instanced_instance_count, instanced_first, instanced_base;
  uint expanded_vertex_count, expanded_instance_count, expanded_first, expanded_base;
} cmd;

uniform uint count;
uniform mat3 view_rotation;   // world -> camera (OpenCV axes)
uniform vec3 view_translation;
uniform vec3 camera_center;   // world
uniform vec4 intrinsics;      // fx fy cx cy, pixels
uniform vec2 tan_fov;         // 0.5 W / fx, 0.5 H / fy
uniform vec2 image_size;
uniform int sh_degree;
uniform int sh_per_channel;   // K = (D+1)^2

const float C0 = 0.28209479177387814;
const float C1 = 0.4886025119029199;
const float C2[5] = float[](1.0925484305920792, -1.0925484305920792, 0.31539156525252005,
                            -1.0925484305920792, 0.5462742152960396);
const float C3[7] = float[](-0.5900435899266435, 2.890611442640554, -0.4570457994644658,
                            0.3731763325901154, -0.4570457994644658, 1.445305721320277,
                            -0.5900435899266435);

vec3 sh_coeff(uint i, int k) {
  uint at = i * uint(sh_per_channel) + uint(k);
  return vec3(sh_r[at], sh_g[at], sh_b[at]);
}

vec3 sh_to_color(uint i, vec3 dir) {
  vec3 result = C0 * sh_coeff(i, 0);
  if (sh_degree > 0) {
    float x = dir.x, y = dir.y, z = dir.z;
    result = result - C1 * y * sh_coeff(i, 1) + C1 * z * sh_coeff(i, 2) - C1 * x * sh_coeff(i, 3);
    if (sh_degree > 1) {
      float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
      result = result + C2[0] * xy * sh_coeff(i, 4) + C2[1] * yz * sh_coeff(i, 5) +
               C2[2] * (2.0 * zz - xx - yy) * sh_coeff(i, 6) + C2[3] * xz * sh_coeff(i, 7) +
               C2[4] * (xx - yy) * sh_coeff(i, 8);
      if (sh_degree > 2) {
        result = result + C3[0] * y * (3.0 * xx - yy) * sh_coeff(i, 9) + C3[1] * xy * z * sh_coeff(i, 10) +
                 C3[2] * y * (4.0 * zz - xx - yy) * sh_coeff(i, 11) +
                 C3[3] * z * (2.0 * zz - 3.0 * xx - 3.0 * yy) * sh_coeff(i, 12) +
                 C3[4] * x * (4.0 * zz - xx - yy) * sh_coeff(i, 13) + C3[5] * z * (xx - yy) * sh_coeff(i, 14) +
                 C3[6] * x * (xx - 3.0 * yy) * sh_coeff(i, 15);
      }
    }
  }
  return max(result + 0.5, vec3(0.0));
}

mat3 quat_to_matrix(vec4 q) {  // w x y z, unit; rows as written, stored column-major
  float r = q.x, x = q.y, y = q.z, z = q.w;
  return transpose(mat3(1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - r * z), 2.0 * (x * z + r * y),
                        2.0 * (x * y + r * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - r * x),
                        2.0 * (x * z - r * y), 2.0 * (y * z + r * x), 1.0 - 2.0 * (x * x + y * y)));
}

void cull(uint i) {
  keys[i] = 0xffffffffu;
  values[i] = i;
  projected[i].mean_radius_depth = vec4(0.0);
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  vec3 p = vec3(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
  vec3 v = view_rotation * p + view_translation;
  if (!(v.z > CINE_NEAR_CULL) || isnan(v.z)) { cull(i); return; }  // also drops NaN positions

  vec3 s = exp(vec3(log_scales[3u * i], log_scales[3u * i + 1u], log_scales[3u * i + 2u]));
  mat3 R = quat_to_matrix(rotations[i]);
  mat3 M = R * mat3(s.x, 0, 0, 0, s.y, 0, 0, 0, s.z);
  mat3 sigma = M * transpose(M);

  // EWA: Jacobian of the perspective projection at the (clamped) centre.
  float fx = intrinsics.x, fy = intrinsics.y;
  vec2 lim = CINE_FRUSTUM_CLAMP_FACTOR * tan_fov;
  float tx = clamp(v.x / v.z, -lim.x, lim.x) * v.z;
  float ty = clamp(v.y / v.z, -lim.y, lim.y) * v.z;
  // J is 2x3; as a mat3 with a zero third row. GLSL constructors are column-major.
  mat3 J = mat3(fx / v.z, 0.0, 0.0,
                0.0, fy / v.z, 0.0,
                -fx * tx / (v.z * v.z), -fy * ty / (v.z * v.z), 0.0);
  mat3 T = J * view_rotation;
  mat3 cov = T * sigma * transpose(T);
  float a = cov[0][0] + CINE_COV2D_DILATION, b = cov[1][0], c = cov[1][1] + CINE_COV2D_DILATION;
  float det = a * c - b * b;
  // Non-finite values are culled, as the CPU reference does (no undefined behaviour on bad input).
  if (det == 0.0 || isnan(det) || isinf(det)) { cull(i); return; }
  float det_inv = 1.0 / det;
  vec3 conic = vec3(c * det_inv, -b * det_inv, a * det_inv);
  if (any(isnan(conic)) || any(isinf(conic))) { cull(i); return; }
  float mid = 0.5 * (a + c);
  float lambda1 = mid + sqrt(max(CINE_EIGENVALUE_FLOOR, mid * mid - det));
  float lambda2 = mid - sqrt(max(CINE_EIGENVALUE_FLOOR, mid * mid - det));
  float radius = ceil(CINE_RADIUS_SIGMAS * sqrt(max(lambda1, lambda2)));
  // Pixel-index coordinates: pixel (px, py) is sampled at (px, py); Camera's cx, cy are in
  // continuous coordinates where pixel centres are at +0.5 (as the CPU reference, raster_cpu.h).
  vec2 mean = vec2(fx * (v.x / v.z), fy * (v.y / v.z)) + (intrinsics.zw - 0.5);
  if (any(isnan(mean)) || any(isinf(mean)) || isnan(radius) || isinf(radius)) { cull(i); return; }
  // Offscreen (no 16x16 tile touched, as the reference counts them): culled.
  const float tile = float(CINE_TILE_SIZE);
  ivec2 grid = ivec2((image_size + (tile - 1.0)) / tile);
  ivec2 rmin = min(grid, max(ivec2(0), ivec2((mean - radius) / tile)));
  ivec2 rmax = min(grid, max(ivec2(0), ivec2((mean + radius + (tile - 1.0)) / tile)));
  if ((rmax.x - rmin.x) * (rmax.y - rmin.y) == 0) { cull(i); return; }

  vec3 color = sh_to_color(i, normalize(p - camera_center));
  float opacity = 1.0 / (1.0 + exp(-opacity_logits[i]));
  if (isnan(opacity)) { cull(i); return; }  // before the key is written: nothing to draw
  projected[i].mean_radius_depth = vec4(mean, radius, v.z);
  projected[i].conic_opacity = vec4(conic, opacity);
  projected[i].color = vec4(color, 1.0);
  keys[i] = floatBitsToUint(v.z);  // v.z > CINE_NEAR_CULL > 0: the bits order like the values
  values[i] = i;
  atomicAdd(cmd.instanced_instance_count, 1u);
  atomicAdd(cmd.expanded_vertex_count, 6u);
}
