#include "cine/log.h"

#include "cine/escape.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

namespace cine::log {
namespace {
std::atomic<Level> g_level{Level::info};
std::mutex g_mutex;
}  // namespace

void set_level(Level l) { g_level = l; }
Level level() { return g_level; }

void info(std::string_view message) {
  if (g_level < Level::info) return;
  const std::string safe = escaped(message);
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "cinesplat: %s\n", safe.c_str());
}

void warning(std::string_view message) {
  if (g_level < Level::warning) return;
  const std::string safe = escaped(message);
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "cinesplat: warning: %s\n", safe.c_str());
}

}  // namespace cine::log
