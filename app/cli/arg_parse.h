#pragma once
// Option values shared by several subcommands: "a,b,c" number lists and "WxH" sizes.
#include <string>
#include <utility>
#include <vector>

#include "cine/result.h"

namespace cine::cli {

// "a,b,c" -> exactly n finite numbers, or an error naming the option.
Result<std::vector<float>> parse_numbers(const std::string& option, const std::string& text, size_t n);
// "WxH" with 1 <= W, H <= 16384, or an error naming --size.
Result<std::pair<int, int>> parse_size(const std::string& text);

}  // namespace cine::cli
