#include "cine/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace cine::log {
namespace {
std::atomic<Level> g_level{Level::info};
std::mutex g_mutex;
}  // namespace

void set_level(Level l) { g_level = l; }
Level level() { return g_level; }

void info(std::string_view message) {
  if (g_level < Level::info) return;
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "cinesplat: %.*s\n", int(message.size()), message.data());
}

void warning(std::string_view message) {
  if (g_level < Level::warning) return;
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "cinesplat: warning: %.*s\n", int(message.size()), message.data());
}

}  // namespace cine::log
