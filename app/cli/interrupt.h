#pragma once
// Ctrl-C or a polite kill during long work (export, reconstruction): while a SigintScope lives,
// SIGINT and SIGTERM set a flag that the work polls, so it can stop at a clean point, keep what the
// user made and remove temporaries. The previous handlers are restored when the scope ends.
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
  // The exit status of a process stopped by the signal that arrived: 128 + its number (130, 143).
  int exit_code() const;

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace cine::cli
