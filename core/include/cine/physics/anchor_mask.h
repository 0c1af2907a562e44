#pragma once
// Gaussians anchored one by one (what the editor's freeze brush paints): sorted, disjoint index
// ranges [begin, end) into the scene file's order. The physics anchors these Gaussians exactly as
// it anchors those inside an anchor region (ModelInputs::anchor_mask, cine/physics/sim.h): they
// never move, are clustered apart from moving ones, and their clusters are pinned.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/result.h"

namespace cine {

struct IndexRange {
  uint32_t begin = 0, end = 0;  // [begin, end), begin < end
  bool operator==(const IndexRange&) const = default;
};

struct AnchorMask {
  int gaussians = 0;               // Gaussians of the scene it was painted on (ranges end at most here)
  std::vector<IndexRange> ranges;  // sorted, disjoint and not touching (runs are maximal)
  bool empty() const { return ranges.empty(); }
  size_t count() const;            // anchored Gaussians
  bool operator==(const AnchorMask&) const = default;
};

// The maximal runs of set flags.
std::vector<IndexRange> ranges_of(const std::vector<uint8_t>& flags);
// Sets flags[i] = 1 for every index of the mask (flags has at least mask.gaussians entries).
void mark_anchored(const AnchorMask& mask, std::vector<uint8_t>& flags);
// The mask of a scene of `gaussians` with `indices` (each < gaussians, any order) added, or removed
// when `erase`. A mask painted on another Gaussian count starts empty.
AnchorMask with_indices(const AnchorMask& mask, int gaussians, const std::vector<uint32_t>& indices, bool erase);
// How many of `indices` (< gaussians) the same call would change (0: the stroke changes nothing).
size_t changed_by(const AnchorMask& mask, int gaussians, const std::vector<uint32_t>& indices, bool erase);
// The mask against the scene it is applied to: painted on the same count, ranges in order and in
// bounds. Messages name the key ("anchor_mask/gaussians", "anchor_mask/ranges/3").
Status check_anchor_mask(const AnchorMask& mask, size_t scene_gaussians);

}  // namespace cine
