#pragma once
// Messages to the user on stderr. Library code reports problems in input through Result; these are
// for notices ("dropped 3 unknown properties") and progress.
#include <string_view>

namespace cine::log {

enum class Level { quiet = 0, warning = 1, info = 2 };
void set_level(Level level);
Level level();

void info(std::string_view message);     // "cinesplat: message"
void warning(std::string_view message);  // "cinesplat: warning: message"

}  // namespace cine::log
