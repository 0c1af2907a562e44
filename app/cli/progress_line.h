#pragma once
// "label: frame i/N, elapsed 1.2 s, ETA 3.4 s" on stderr, at most ~4 times a second and at the end.
#include <chrono>
#include <string>

namespace cine::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::string label);
  void update(int done, int total);

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace cine::cli
