#pragma once
// Option values shared by the CLI's subcommands and the editor's arguments: "a,b,c" number lists,
// colours, directions, "WxH" sizes, durations and fields of view; every error names the option and
// what was expected. Both executables link cine_app_args (app/CMakeLists.txt).
#include <string>
#include <utility>
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine::args {

// "a,b,c" -> exactly n finite numbers, or an error naming the option.
Result<std::vector<float>> parse_numbers(const std::string& option, const std::string& text, size_t n);
// "r,g,b" with every component in [0, 1].
Result<Vec3f> parse_colour(const std::string& option, const std::string& text);
// The same for an optional option: empty text leaves `colour` as it was (e.g. a dataset's own).
Status override_colour(const std::string& option, const std::string& text, Vec3f& colour);
// "x,y,z", not the zero vector (an up direction).
Result<Vec3f> parse_direction(const std::string& option, const std::string& text);
// Degrees in (0, 180).
Status check_fov(const std::string& option, float degrees);
// "WxH" with 1 <= W, H <= 16384, or an error naming --size.
Result<std::pair<int, int>> parse_size(const std::string& text);
// A duration: a positive number with an optional unit s, m or h ("90s", "10m", "1.5h"; seconds
// without one), in seconds.
Result<double> parse_duration(const std::string& option, const std::string& text);

}  // namespace cine::args
