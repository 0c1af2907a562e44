#include "cine/app/arg_parse.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace cine::args {

// "a,b,c" -> exactly n finite numbers, or an error naming the option.
Result<std::vector<float>> parse_numbers(const std::string& option, const std::string& text, size_t n) {
  std::vector<float> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const float x = std::stof(item, &used);
      if (used != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      return cine::fail(option, ": '", item, "' is not a number (in '", text, "')");
    }
  }
  if (v.size() != n) return cine::fail(option, ": expected ", n, " comma-separated numbers, found ", v.size(), " in '", text, "'");
  return v;
}

Result<Vec3f> parse_colour(const std::string& option, const std::string& text) {
  auto v = parse_numbers(option, text, 3);
  if (!v) return v.error();
  for (float c : *v)
    if (c < 0.f || c > 1.f) return cine::fail(option, ": expected r,g,b with components in [0, 1], found '", text, "'");
  return Vec3f((*v)[0], (*v)[1], (*v)[2]);
}

Status override_colour(const std::string& option, const std::string& text, Vec3f& colour) {
  if (text.empty()) return ok_status();
  auto c = parse_colour(option, text);
  if (!c) return c.error();
  colour = *c;
  return ok_status();
}

Result<Vec3f> parse_direction(const std::string& option, const std::string& text) {
  auto v = parse_numbers(option, text, 3);
  if (!v) return v.error();
  const Vec3f d((*v)[0], (*v)[1], (*v)[2]);
  if (d.norm() < 1e-9f) return cine::fail(option, ": expected a direction x,y,z, found the zero vector '", text, "'");
  return d;
}

Status check_fov(const std::string& option, float degrees) {
  if (degrees > 0.f && degrees < 180.f) return ok_status();
  return cine::fail(option, ": expected degrees in (0, 180), found ", degrees);
}

Result<std::pair<int, int>> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0 ||
      w > 16384 || h > 16384)
    return cine::fail("--size: expected WxH with 1 <= W, H <= 16384, e.g. 800x600, found '", text, "'");
  return std::pair{w, h};
}

Result<double> parse_duration(const std::string& option, const std::string& text) {
  double v = 0;
  char unit = 's', extra = 0;
  const int n = std::sscanf(text.c_str(), "%lf%c%c", &v, &unit, &extra);
  const double scale = unit == 's' ? 1 : unit == 'm' ? 60 : unit == 'h' ? 3600 : 0;
  if (n < 1 || n > 2 || scale == 0 || !std::isfinite(v) || !(v > 0))
    return cine::fail(option, ": expected a positive duration such as 90s, 10m or 1.5h, found '", text, "'");
  return v * scale;
}

}  // namespace cine::args
