#version 450
// The background term: out = C + T * background, with T = 1 - accumulated alpha.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D accumulated;  // RGBA16F or RGBA32F
layout(rgba32f, binding = 1) uniform writeonly image2D resolved;
uniform vec3 background;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, textureSize(accumulated, 0)))) return;
  vec4 acc = texelFetch(accumulated, p, 0);
  imageStore(resolved, p, vec4(acc.rgb + (1.0 - acc.a) * background, acc.a));
}
