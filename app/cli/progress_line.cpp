#include "progress_line.h"

#include <cstdio>

namespace cine::cli {

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), last_(start_ - std::chrono::seconds(1)) {}

void ProgressLine::update(int done, int total) {
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r%s: frame %d/%d, elapsed %.1f s, ETA %.1f s   %s", label_.c_str(), done, total, elapsed, eta,
               done >= total ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace cine::cli
