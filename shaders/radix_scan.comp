#version 450
// Radix sort, step 2 of 3: exclusive prefix sum over the digit-major histogram, in place, by one
// work group: each thread sums a contiguous chunk, the 256 chunk sums are scanned in shared memory.
layout(local_size_x = 256) in;
layout(std430, binding = 4) buffer Histogram { uint histogram[]; };
uniform uint length;
shared uint partial[256];
void main() {
  uint t = gl_LocalInvocationID.x;
  uint chunk = (length + 255u) / 256u;
  uint begin = min(length, t * chunk), end = min(length, begin + chunk);
  uint sum = 0u;
  for (uint k = begin; k < end; ++k) sum += histogram[k];
  partial[t] = sum;
  barrier();
  for (uint off = 1u; off < 256u; off <<= 1) {
    uint v = t >= off ? partial[t - off] : 0u;
    barrier();
    partial[t] += v;
    barrier();
  }
  uint run = t > 0u ? partial[t - 1u] : 0u;
  for (uint k = begin; k < end; ++k) {
    uint h = histogram[k];
    histogram[k] = run;
    run += h;
  }
}
