#include "interrupt.h"

#include <csignal>

namespace cine::cli {
namespace {
std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void set_interrupted(int sig) {
  g_signal = sig;
  g_interrupted.store(true);
}
}  // namespace

SigintScope::SigintScope() {
  g_interrupted = false;
  g_signal = 0;
  previous_int_ = std::signal(SIGINT, set_interrupted);
  previous_term_ = std::signal(SIGTERM, set_interrupted);
}

SigintScope::~SigintScope() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

std::atomic<bool>* SigintScope::flag() const { return &g_interrupted; }

int SigintScope::exit_code() const { return 128 + (g_signal ? int(g_signal) : SIGINT); }

}  // namespace cine::cli
