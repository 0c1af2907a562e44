#version 450
// One screen-aligned quad per visible splat, drawn front to back in depth order: instanced (a
// 4-vertex strip per instance) or expanded (6 vertices per splat in one draw; faster on llvmpipe). The quad covers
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
uniform int expanded;  // 0: instanced triangle strip per splat; 1: 6 vertices per splat, no instancing
flat out vec2 v_mean;
flat out vec4 v_conic_opacity;
flat out vec3 v_color;
void main() {
  // Expanded: splat gl_VertexID / 6, two triangles (0 1 2) (2 1 3) of the strip's corners.
  const int strip_of_triangles[6] = int[](0, 1, 2, 2, 1, 3);
  int splat = expanded != 0 ? gl_VertexID / 6 : gl_InstanceID;
  int vertex = expanded != 0 ? strip_of_triangles[gl_VertexID % 6] : gl_VertexID;
  Projected p = projected[order[splat]];
  vec2 mean = p.mean_radius_depth.xy;
  float radius = p.mean_radius_depth.z;
  vec2 corner = vec2(float(vertex & 1), float((vertex >> 1) & 1));
  vec2 lo, hi;  // window coordinates; pixel (x, y) is sampled at window (x + 0.5, y + 0.5)
  if (footprint_tiles != 0) {
    const float tile = float(CINE_TILE_SIZE);
    vec2 grid = floor((image_size + (tile - 1.0)) / tile);
    vec2 rmin = min(grid, max(vec2(0.0), vec2(ivec2((mean - radius) / tile))));
    vec2 rmax = min(grid, max(vec2(0.0), vec2(ivec2((mean + radius + (tile - 1.0)) / tile))));
    lo = rmin * tile;
    hi = min(rmax * tile, image_size);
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
