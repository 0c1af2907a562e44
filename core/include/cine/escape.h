#pragma once
// Text from files (property names, image names, comments, paths in a project) shown safely on a
// terminal: control characters other than newline and tab (an ESC sequence could move the cursor
// or retitle the window), DEL and the C1 controls become \xNN; everything else, UTF-8 included, is
// kept. log::info and log::warning escape their messages; so does every other place that prints
// strings read from a file.
#include <string>
#include <string_view>

namespace cine {

std::string escaped(std::string_view text);

}  // namespace cine
