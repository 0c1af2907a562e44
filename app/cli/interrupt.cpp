#include "interrupt.h"

#include <csignal>

namespace cine::cli {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void set_interrupted(int) { g_interrupted.store(true); }
}  // namespace

SigintScope::SigintScope() {
  g_interrupted = false;
  previous_ = std::signal(SIGINT, set_interrupted);
}

SigintScope::~SigintScope() { std::signal(SIGINT, previous_); }

std::atomic<bool>* SigintScope::flag() const { return &g_interrupted; }

}  // namespace cine::cli
