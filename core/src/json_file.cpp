#include "json_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace cine::json_file {

Result<Json> read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string(), ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    return fail(path.string(), ": malformed JSON at byte ", e.byte, ": ", e.what());
  } catch (const Json::exception& e) {  // out_of_range: a number past a double's range (1e400)
    return fail(path.string(), ": malformed JSON: ", e.what());
  }
}

Result<std::optional<double>> optional_number(const Json& obj, const Where& where, const std::string& key) {
  if (!obj.is_object()) return where.error("expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) return std::optional<double>();
  if (!it->is_number()) return (where / key).error(std::string("expected a number, found ") + it->type_name());
  const double v = it->get<double>();
  if (!std::isfinite(v)) return (where / key).error("expected a finite number");
  return std::optional<double>(v);
}

Result<double> number(const Json& obj, const Where& where, const std::string& key) {
  auto v = optional_number(obj, where, key);
  if (!v) return v.error();
  if (!*v) return (where / key).error("missing (expected a number)");
  return **v;
}

Result<std::string> string(const Json& obj, const Where& where, const std::string& key) {
  if (!obj.is_object()) return where.error("expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) return (where / key).error("missing (expected a string)");
  if (!it->is_string()) return (where / key).error(std::string("expected a string, found ") + it->type_name());
  return it->get<std::string>();
}

}  // namespace cine::json_file
