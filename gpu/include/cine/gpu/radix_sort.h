#pragma once
// Stable GPU radix sort of 32-bit keys with 32-bit values, in compute shaders (shaders/radix_*.comp):
// 8 passes of 4 bits, each a per-block histogram, one scan, and a stable scatter. Equal keys keep
// their input order, so depth ties are broken by splat index as in the reference renderer.
// Needs a current GL 4.5 context for its whole life.
#include <cstdint>
#include <memory>
#include <vector>

#include "cine/result.h"

namespace cine::gpu {

class RadixSort {
 public:
  static Result<std::unique_ptr<RadixSort>> create();
  ~RadixSort();
  RadixSort(const RadixSort&) = delete;
  RadixSort& operator=(const RadixSort&) = delete;

  // Sorts count (key, value) pairs held in the GL buffers keys / values, using scratch buffers of
  // its own; the sorted pairs end in keys / values. key_bits (4..32, multiple of 4) limits the passes
  // to the low bits that can differ.
  void sort(unsigned keys, unsigned values, uint32_t count, int key_bits = 32);

  // Convenience for tests: uploads, sorts, downloads.
  void sort_host(std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

 private:
  RadixSort() = default;
  void reserve(uint32_t count);
  unsigned histogram_ = 0, scan_ = 0, scatter_ = 0;
  unsigned scratch_keys_ = 0, scratch_values_ = 0, hist_ = 0;
  uint32_t capacity_ = 0;
};

}  // namespace cine::gpu
