#pragma once
// A first look at a periodic loop before its warm-up cycles: the ping-pong of the first cycle's
// first half (from rest, out and back: a seamless loop of T frames, as LoopMode::pingpong), which
// the first cycle computes anyway, so it costs nothing and delays nothing. The editor's live
// preview (ui/loop_preview.h) shows it at once and swaps in the finished loop when it is ready;
// that loop is bit for bit the one simulate_loop gives without a draft (tests/core/physics/loop_seam_test.cpp).
#include <functional>

#include "cine/physics/loop.h"

namespace cine {

using LoopDraft = std::function<void(LoopTrajectory&& draft)>;

// simulate_loop (loop.h), and in periodic mode `draft` is called once, on this thread, half a cycle
// in. The other modes cost one cycle or less: no draft.
Result<LoopTrajectory> simulate_loop(const PhysicsModel& model, const LoopParams& loop, const Progress& progress,
                                     const std::atomic<bool>* cancel, const LoopDraft& draft);

}  // namespace cine
