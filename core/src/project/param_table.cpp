#include "cine/project/param_table.h"

#include <cmath>
#include <sstream>

namespace cine {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string number_range(const ParamRange& r) {
  const bool no_lo = std::isinf(r.lo), no_hi = std::isinf(r.hi);
  if (no_lo && no_hi) return "";
  if (no_hi) return std::string(r.lo_open ? " > " : " >= ") + num(r.lo);
  if (no_lo) return std::string(r.hi_open ? " < " : " <= ") + num(r.hi);
  return std::string(" in ") + (r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
}

bool in_range(double x, const ParamRange& r) {
  const bool below = r.lo_open ? !(x > r.lo) : !(x >= r.lo), above = r.hi_open ? !(x < r.hi) : !(x <= r.hi);
  return !below && !above && std::isfinite(x);
}

std::string names_list(const std::vector<const char*>& names) {
  std::string list;
  for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + "\"" + n + "\"";
  return list;
}

template <class V>
nlohmann::json vec_json(const V& v) {
  return nlohmann::json::array({double(v.x()), double(v.y()), double(v.z())});
}

template <class V>
Status check_vec(const ParamInfo& info, const V& v, const std::string& prefix) {
  bool ok = v.allFinite() && !(info.nonzero && v.norm() == 0);
  for (int a = 0; a < 3 && ok; ++a) ok = !info.range.bounded() || in_range(double(v[a]), info.range);
  if (ok) return ok_status();
  return fail(prefix, info.key, ": expected ", param_expectation(info, &const_cast<V&>(v)), ", found [",
              double(v.x()), ", ", double(v.y()), ", ", double(v.z()), "]");
}

// The API check of one value, by its type.
struct CheckVisitor {
  const ParamInfo& info;
  const std::string& prefix;
  Status number(double v) const {
    if (in_range(v, info.range)) return ok_status();
    return fail(prefix, info.key, ": expected ", param_expectation(info, ParamRef(&v)), ", found ", v);
  }
  Status operator()(double* v) const {
    return (info.null_when_negative || info.auto_when_negative) && *v < 0 ? ok_status() : number(*v);
  }
  Status operator()(float* v) const { return number(double(*v)); }
  Status operator()(int* v) const {
    if (*v >= info.range.lo && *v <= info.range.hi) return ok_status();
    return fail(prefix, info.key, ": expected ", param_expectation(info, v), ", found ", *v);
  }
  Status operator()(Eigen::Vector3d* v) const { return check_vec(info, *v, prefix); }
  Status operator()(Eigen::Vector3f* v) const { return check_vec(info, *v, prefix); }
  Status operator()(const ChoiceRef& c) const {
    const int i = c.get(c.object);
    if (i >= 0 && size_t(i) < info.names.size()) return ok_status();
    return fail(prefix, info.key, ": expected ", param_expectation(info, c), ", found index ", i);
  }
  Status operator()(const auto&) const { return ok_status(); }  // any bool, seed, string or custom value
};

}  // namespace

std::string param_expectation(const ParamInfo& info, const ParamRef& ref) {
  struct Visitor {
    const ParamInfo& info;
    std::string operator()(const CustomRef&) const { return std::string("an ") + info.custom_type; }
    std::string operator()(double*) const { return "a number" + number_range(info.range); }
    std::string operator()(float*) const { return "a number" + number_range(info.range); }
    std::string operator()(int*) const {
      return "an integer in [" + std::to_string(int(info.range.lo)) + ", " + std::to_string(int(info.range.hi)) + "]";
    }
    std::string operator()(bool*) const { return "true or false"; }
    std::string operator()(uint64_t*) const { return "an integer >= 0"; }
    std::string operator()(std::string*) const { return "a string"; }
    std::string vec() const {
      if (info.range.bounded()) return "3 numbers" + number_range(info.range);
      return info.nonzero ? "an array of 3 numbers, not all zero" : "an array of 3 numbers";
    }
    std::string operator()(Eigen::Vector3d*) const { return vec(); }
    std::string operator()(Eigen::Vector3f*) const { return vec(); }
    std::string operator()(const ChoiceRef&) const { return "one of " + names_list(info.names); }
  };
  return std::visit(Visitor{info}, ref);
}

nlohmann::json param_to_json(const ParamInfo& info, const ParamRef& ref) {
  using json = nlohmann::json;
  struct Visitor {
    const ParamInfo& info;
    json operator()(const CustomRef&) const { return json(); }
    json operator()(double* v) const {
      if (info.auto_when_negative && !(*v >= 0)) return json("auto");
      return info.null_when_negative && !(*v >= 0) ? json() : json(*v);
    }
    json operator()(float* v) const { return json(double(*v)); }
    json operator()(int* v) const { return json(*v); }
    json operator()(bool* v) const { return json(*v); }
    json operator()(uint64_t* v) const { return json(*v); }
    json operator()(std::string* v) const { return json(*v); }
    json operator()(Eigen::Vector3d* v) const { return vec_json(*v); }
    json operator()(Eigen::Vector3f* v) const { return vec_json(*v); }
    json operator()(const ChoiceRef& c) const { return json(info.names.at(size_t(c.get(c.object)))); }
  };
  return std::visit(Visitor{info}, ref);
}

Status check_param(const ParamInfo& info, const ParamRef& ref, const std::string& prefix) {
  return std::visit(CheckVisitor{info, prefix}, ref);
}

std::string param_default_text(const ParamInfo& info, const ParamRef& ref) {
  if (std::holds_alternative<CustomRef>(ref)) return "";
  std::string text = "`";
  text.append(param_to_json(info, ref).dump()).append("`");
  return text;
}

std::string param_markdown(const std::vector<ParamInfo>& rows, const std::vector<std::string>& values,
                           const std::vector<std::string>& defaults, bool variant_column) {
  std::string md = variant_column ? "| key | used by | value | default | meaning |\n| --- | --- | --- | --- | --- |\n"
                                  : "| key | value | default | meaning |\n| --- | --- | --- | --- |\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const ParamInfo& r = rows[i];
    md += "| `" + std::string(r.key) + "` | ";
    if (variant_column) {
      std::string used;
      if (r.variants == ~0u) used = "all";
      else
        for (size_t v = 0; v < rows[0].names.size(); ++v)
          if ((r.variants >> v) & 1u) used += std::string(used.empty() ? "" : ", ") + rows[0].names[v];
      md += used + " | ";
    }
    // The expectation without its article reads as a type ("number in (0, 10]").
    std::string value = values[i];
    for (const char* article : {"a ", "an "})
      if (value.rfind(article, 0) == 0) value = value.substr(std::string(article).size());
    if (r.null_when_negative) value += " or null";
    if (r.auto_when_negative) value += " or `\"auto\"`";
    md += value + " | " + defaults[i] + " | " + r.doc + " |\n";
  }
  return md;
}

}  // namespace cine
