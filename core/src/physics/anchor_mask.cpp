#include "cine/physics/anchor_mask.h"

#include <algorithm>

namespace cine {

size_t AnchorMask::count() const {
  size_t n = 0;
  for (const IndexRange& r : ranges) n += r.end - r.begin;
  return n;
}

std::vector<IndexRange> ranges_of(const std::vector<uint8_t>& flags) {
  std::vector<IndexRange> out;
  for (size_t i = 0; i < flags.size();) {
    if (!flags[i]) { ++i; continue; }
    size_t e = i;
    while (e < flags.size() && flags[e]) ++e;
    out.push_back({uint32_t(i), uint32_t(e)});
    i = e;
  }
  return out;
}

void mark_anchored(const AnchorMask& mask, std::vector<uint8_t>& flags) {
  for (const IndexRange& r : mask.ranges)
    for (uint32_t i = r.begin; i < r.end && i < flags.size(); ++i) flags[i] = 1;
}

namespace {
std::vector<uint8_t> flags_of(const AnchorMask& mask, int gaussians) {
  std::vector<uint8_t> flags(size_t(std::max(gaussians, 0)), 0);
  if (mask.gaussians == gaussians) mark_anchored(mask, flags);
  return flags;
}
}  // namespace

AnchorMask with_indices(const AnchorMask& mask, int gaussians, const std::vector<uint32_t>& indices, bool erase) {
  std::vector<uint8_t> flags = flags_of(mask, gaussians);
  for (uint32_t i : indices)
    if (i < flags.size()) flags[i] = erase ? 0 : 1;
  return {gaussians, ranges_of(flags)};
}

size_t changed_by(const AnchorMask& mask, int gaussians, const std::vector<uint32_t>& indices, bool erase) {
  std::vector<uint8_t> flags = flags_of(mask, gaussians);
  size_t n = 0;
  for (uint32_t i : indices)
    if (i < flags.size() && bool(flags[i]) == erase) flags[i] = !erase, ++n;  // counted once each
  return n;
}

Status check_anchor_mask(const AnchorMask& mask, size_t scene_gaussians) {
  if (mask.empty()) return ok_status();
  if (size_t(mask.gaussians) != scene_gaussians)
    return fail("anchor_mask/gaussians: the mask was painted on ", mask.gaussians, " Gaussians, the scene has ",
                scene_gaussians, " (a different scene file?); expected the scene's count");
  uint32_t prev = 0;
  for (size_t i = 0; i < mask.ranges.size(); ++i) {
    const IndexRange& r = mask.ranges[i];
    if (r.begin >= r.end || (i > 0 && r.begin < prev) || r.end > scene_gaussians)
      return fail("anchor_mask/ranges/", i, ": expected begin < end <= ", scene_gaussians,
                  " after the previous range's end ", prev, ", found [", r.begin, ", ", r.end, ")");
    prev = r.end;
  }
  return ok_status();
}

}  // namespace cine
