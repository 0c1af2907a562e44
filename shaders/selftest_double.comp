#version 450
// Context self-test: out[i] = 2 * in[i]. Proves compute shaders and SSBOs work on the context.
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { uint values_in[]; };
layout(std430, binding = 1) writeonly buffer Out { uint values_out[]; };
uniform uint count;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < count) values_out[i] = 2u * values_in[i];
}
