// A long forward simulation for scripts/soak.sh: the project's model stepped FRAMES frames forward
// from rest (fields at their own time, not looped), each frame's cluster poses applied to the
// Gaussians as playback does (cine::pose_frame), only the current state kept. A stored loop holds
// (N + 1) x K poses by design, so 100,000 frames are stepped here, not through simulate_loop; what
// the soak checks is that stepping and posing themselves keep flat memory (scripts/soak.sh samples
// this process's VmRSS from outside). Posing every frame would cost more than stepping on the shared
// machine, so --pose-every N (default 1) poses one frame in N. Prints a line every --every frames.
//   soak_simulate PROJECT FRAMES [--every N] [--pose-every N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cine/project/cinemagraph.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: soak_simulate PROJECT FRAMES [--every N] [--pose-every N]\n");
    return 2;
  }
  const std::string project = argv[1];
  const long frames = std::atol(argv[2]);
  long every = 10000, pose_every = 1;
  for (int i = 3; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--every") == 0) every = std::max(1L, std::atol(argv[i + 1]));
    if (std::strcmp(argv[i], "--pose-every") == 0) pose_every = std::max(1L, std::atol(argv[i + 1]));
  }
  auto c = cine::load_cinemagraph(project);
  if (!c) return std::fprintf(stderr, "soak_simulate: %s\n", c.message().c_str()), 1;
  if (auto st = cine::build_model(*c); !st) return std::fprintf(stderr, "soak_simulate: %s\n", st.message().c_str()), 1;
  std::printf("soak_simulate: %s\n", cine::describe_model(*c).c_str());
  const auto t0 = std::chrono::steady_clock::now();
  cine::SimState state = cine::rest_state(c->model);
  cine::SplatScene posed = c->playback;
  c->loop.frames = 1;
  c->loop.poses.assign(1, {});  // frame 0: the current state's poses, for pose_frame
  for (long f = 1; f <= frames; ++f) {
    for (int s = 0; s < c->model.params.steps_per_frame; ++s) {
      auto next = cine::step(c->model, state);
      if (!next) return std::fprintf(stderr, "soak_simulate: frame %ld: %s\n", f, next.message().c_str()), 1;
      state = std::move(*next);
    }
    if (f % pose_every == 0) {
      c->loop.poses[0] = cine::poses_of_state(c->model, state);
      cine::pose_frame(*c, 0, posed);
    }
    if (f % every == 0 || f == frames) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("soak_simulate: frame %ld, %.1f s, %.3f ms a frame, energy %.3g\n", f, s, 1e3 * s / double(f),
                  cine::total_energy(c->model, state));
      std::fflush(stdout);
    }
  }
  return 0;
}
