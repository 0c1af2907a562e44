#version 450
// Self-test of the 3DGS constants the program loader prepends (cine/render/splat_constants.h):
// writes the bits of each as the shaders see it, for a test to compare with the C++ values.
layout(local_size_x = 1) in;
layout(std430, binding = 0) writeonly buffer Out { uint bits[]; };
void main() {
  bits[0] = uint(CINE_TILE_SIZE);
  bits[1] = floatBitsToUint(CINE_NEAR_CULL);
  bits[2] = floatBitsToUint(CINE_COV2D_DILATION);
  bits[3] = floatBitsToUint(CINE_FRUSTUM_CLAMP_FACTOR);
  bits[4] = floatBitsToUint(CINE_EIGENVALUE_FLOOR);
  bits[5] = floatBitsToUint(CINE_RADIUS_SIGMAS);
  bits[6] = floatBitsToUint(CINE_MAX_ALPHA);
  bits[7] = floatBitsToUint(CINE_MIN_ALPHA);
  bits[8] = floatBitsToUint(CINE_TRANSMITTANCE_STOP);
}
