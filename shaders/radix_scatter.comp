#version 450
// Radix sort, step 3 of 3: moves every key/value to its place for this digit, stably. Each thread
// owns ITEMS consecutive keys; the rank of a key among equal digits in its block is the count of
// that digit in earlier threads (a digit-major scan in shared memory) plus earlier keys of its own.
#define ITEMS 8
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer KeysIn { uint keys_in[]; };
layout(std430, binding = 1) readonly buffer ValuesIn { uint values_in[]; };
layout(std430, binding = 2) writeonly buffer KeysOut { uint keys_out[]; };
layout(std430, binding = 3) writeonly buffer ValuesOut { uint values_out[]; };
layout(std430, binding = 4) readonly buffer Offsets { uint offsets[]; };  // scanned histogram
uniform uint count;
uniform uint shift;
uniform uint num_blocks;
shared uint counts[16 * 256];  // [digit * 256 + thread]
shared uint partial[256];
void main() {
  uint t = gl_LocalInvocationID.x, block = gl_WorkGroupID.x;
  uint base = block * 256u * ITEMS + t * ITEMS;
  uint mine[16];
  for (uint d = 0u; d < 16u; ++d) mine[d] = 0u;
  for (uint j = 0u; j < ITEMS; ++j) {
    uint idx = base + j;
    if (idx < count) mine[(keys_in[idx] >> shift) & 15u] += 1u;
  }
  for (uint d = 0u; d < 16u; ++d) counts[d * 256u + t] = mine[d];
  barrier();
  // Exclusive scan of the 4096 counts: thread t owns entries [16 t, 16 t + 16).
  uint own[16];
  uint sum = 0u;
  for (uint j = 0u; j < 16u; ++j) { own[j] = counts[t * 16u + j]; sum += own[j]; }
  partial[t] = sum;
  barrier();
  for (uint off = 1u; off < 256u; off <<= 1) {
    uint v = t >= off ? partial[t - off] : 0u;
    barrier();
    partial[t] += v;
    barrier();
  }
  uint run = t > 0u ? partial[t - 1u] : 0u;
  for (uint j = 0u; j < 16u; ++j) { counts[t * 16u + j] = run; run += own[j]; }
  barrier();
  uint pos[16];
  for (uint d = 0u; d < 16u; ++d)
    pos[d] = offsets[d * num_blocks + block] + counts[d * 256u + t] - counts[d * 256u];
  for (uint j = 0u; j < ITEMS; ++j) {
    uint idx = base + j;
    if (idx < count) {
      uint k = keys_in[idx];
      uint d = (k >> shift) & 15u;
      uint p = pos[d];
      pos[d] = p + 1u;
      keys_out[p] = k;
      values_out[p] = values_in[idx];
    }
  }
}
