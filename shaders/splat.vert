#version 450
// One screen-aligned quad per visible splat, drawn front to back in depth order. The quad covers
// the pixels the reference evaluates the splat at: centre +- radius (3 sigma), or with
// FOOTPRINT_TILES the 16x16 tiles that square touches (exactly the reference's per-tile set).
// Framebuffer row y holds image row y (top row first), so readback needs no flip.
struct Projected {
  vec4 mean_radius_depth;
  vec4 conic_opacity;
  vec4 color;
};
layout(std430, binding = 5) readonly buffer ProjectedIn { Projected projected[]; };
layout(std430, binding = 7) readonly buffer Order { uint order[]; };  // sorted splat indices
uniform vec2 image_size;
uniform int footprint_tiles;
flat out vec2 v_mean;
flat out vec4 v_conic_opacity;
flat out vec3 v_color;
void main() {
  Projected p = projected[order[gl_InstanceID]];
  vec2 mean = p.mean_radius_depth.xy;
  float radius = p.mean_radius_depth.z;
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  vec2 lo, hi;  // window coordinates; pixel (x, y) is sampled at window (x + 0.5, y + 0.5)
  if (footprint_tiles != 0) {
    vec2 grid = floor((image_size + 15.0) / 16.0);
    vec2 rmin = min(grid, max(vec2(0.0), vec2(ivec2((mean - radius) / 16.0))));
    vec2 rmax = min(grid, max(vec2(0.0), vec2(ivec2((mean + radius + 15.0) / 16.0))));
    lo = rmin * 16.0;
    hi = min(rmax * 16.0, image_size);
  } else {
    lo = mean - radius + 0.5;
    hi = mean + radius + 0.5;
  }
  vec2 pos = mix(lo, hi, corner);
  gl_Position = vec4(pos / image_size * 2.0 - 1.0, 0.0, 1.0);
  v_mean = mean;
  v_conic_opacity = p.conic_opacity;
  v_color = p.color.rgb;
}
