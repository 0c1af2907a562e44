#version 450
// Gaussian falloff with the reference clamps (power > 0 skipped, alpha = min(0.99, o e^power),
// alpha < 1/255 skipped). Output is premultiplied; blending composites front to back ("under"):
// dst.rgb += (1 - dst.a) src.rgb, dst.a += (1 - dst.a) src.a, so dst.a = 1 - T.
// CINE_* constants: cine/render/splat_constants.h, prepended by the program loader (gl_program.cpp).
flat in vec2 v_mean;
flat in vec4 v_conic_opacity;
flat in vec3 v_color;
layout(location = 0) out vec4 out_color;
void main() {
  vec2 d = v_mean - (gl_FragCoord.xy - 0.5);
  vec3 conic = v_conic_opacity.xyz;
  float power = -0.5 * (conic.x * d.x * d.x + conic.z * d.y * d.y) - conic.y * d.x * d.y;
  if (power > 0.0) discard;
  float alpha = min(CINE_MAX_ALPHA, v_conic_opacity.w * exp(power));
  if (alpha < CINE_MIN_ALPHA) discard;
  out_color = vec4(v_color * alpha, alpha);
}
