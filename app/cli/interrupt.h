#pragma once
// Ctrl-C during long work (export, reconstruction): while a SigintScope lives, SIGINT sets a flag
// that the work polls, so it can stop at a clean point, keep what the user made and remove
// temporaries. The previous handler is restored when the scope ends.
#include <atomic>

namespace cine::cli {

class SigintScope {
 public:
  SigintScope();
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

  std::atomic<bool>* flag() const;  // for options that take a cancel/stop flag
  bool interrupted() const { return flag()->load(); }

 private:
  void (*previous_)(int);
};

}  // namespace cine::cli
