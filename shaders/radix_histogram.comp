#version 450
// Radix sort, step 1 of 3 per 4-bit digit: how many keys of each block have each digit value.
// histogram[digit * num_blocks + block]; a block is 256 threads x ITEMS consecutive keys.
#define ITEMS 8
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer KeysIn { uint keys_in[]; };
layout(std430, binding = 4) writeonly buffer Histogram { uint histogram[]; };
uniform uint count;
uniform uint shift;
uniform uint num_blocks;
shared uint bins[16];
void main() {
  uint t = gl_LocalInvocationID.x, block = gl_WorkGroupID.x;
  if (t < 16u) bins[t] = 0u;
  barrier();
  uint base = block * 256u * ITEMS + t * ITEMS;
  for (uint j = 0u; j < ITEMS; ++j) {
    uint idx = base + j;
    if (idx < count) atomicAdd(bins[(keys_in[idx] >> shift) & 15u], 1u);
  }
  barrier();
  if (t < 16u) histogram[t * num_blocks + block] = bins[t];
}
