#pragma once
// A parameter table: one row per key of a section of the project file (key, the member it sets,
// its range, its doc line; the default is the struct's own initialiser). The same rows drive the
// project file's unknown-key check, its reader and writer (project.cpp), the API checks
// (check_physics_params and friends) and the key reference in docs/project.md, so a parameter is
// added in one place and the file and the API cannot disagree on a range.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "cine/result.h"

namespace cine {

// An enum (or a bool shown as two names) seen as the index of its name in ParamInfo::names.
struct ChoiceRef {
  void* object = nullptr;
  int (*get)(const void*) = nullptr;
  void (*set)(void*, int) = nullptr;
};
// A key the section's own code reads and writes (a nested object or an array of objects).
struct CustomRef {};

using ParamRef = std::variant<CustomRef, double*, float*, int*, bool*, uint64_t*, std::string*, Eigen::Vector3d*,
                              Eigen::Vector3f*, ChoiceRef>;

template <class E>
  requires std::is_enum_v<E>
ParamRef param_ref(E& e) {
  return ChoiceRef{&e, [](const void* p) { return int(*static_cast<const E*>(p)); },
                   [](void* p, int i) { *static_cast<E*>(p) = E(i); }};
}
template <class T>
  requires(!std::is_enum_v<T>)
ParamRef param_ref(T& v) {
  return &v;
}
// A bool written as one of two names; `TrueIndex` is the index of the name meaning true.
template <int TrueIndex>
ParamRef flag_choice_ref(bool& b) {
  return ChoiceRef{&b, [](const void* p) { return *static_cast<const bool*>(p) ? TrueIndex : 1 - TrueIndex; },
                   [](void* p, int i) { *static_cast<bool*>(p) = i == TrueIndex; }};
}

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Inclusive bounds unless *_open; infinite: no bound. For vectors: each component.
struct ParamRange {
  double lo = -kUnbounded, hi = kUnbounded;
  bool lo_open = false, hi_open = false;
  bool bounded() const { return lo > -kUnbounded || hi < kUnbounded; }
};
inline constexpr ParamRange at_least(double lo) { return {lo, kUnbounded}; }
inline constexpr ParamRange above(double lo) { return {lo, kUnbounded, true}; }

struct ParamInfo {
  const char* key = "";
  const char* doc = "";             // one line for docs/project.md
  ParamRange range;                 // numbers, integers, each component of a vector
  std::vector<const char*> names;   // choices, in the order of their index
  bool required = false;
  bool nonzero = false;             // vectors: not all zero
  bool null_when_negative = false;  // numbers: a negative value means "not set", written as JSON null
  bool auto_when_negative = false;  // numbers: a negative value means "chosen automatically", written as "auto"
  unsigned variants = ~0u;          // in a table whose first row selects a variant: bit i = used by variant i
  const char* custom_type = "";     // custom keys: their type in the docs ("object", "array")
  bool selects_variant = false;     // the first row of a table: a choice naming the variant ("type")
};

template <class S>
struct Param {
  ParamInfo info;
  std::function<ParamRef(S&)> ref;
  bool (*required_when)(const S&) = nullptr;  // required, depending on rows read before it
  ParamRef at(const S& s) const { return ref(const_cast<S&>(s)); }  // read-only uses
};
template <class S>
using ParamTable = std::vector<Param<S>>;

// `ref` of one row: `[](auto& s) -> ParamRef { return param_ref(s.member); }`.
#define CINE_PARAM_MEMBER(member) [](auto& s_) -> ::cine::ParamRef { return ::cine::param_ref(s_.member); }

// The rows of a table over T, seen through `part` as rows of a table over S (nested structs).
template <class S, class T, class Part>
ParamTable<S> nested_params(const ParamTable<T>& rows, Part part) {
  ParamTable<S> out;
  for (const auto& r : rows) out.push_back({r.info, [ref = r.ref, part](S& s) { return ref(part(s)); }});
  return out;
}

// "a number in (0, 10]", "an integer in [1, 10000]", "one of \"knn\", \"global\"", ...
std::string param_expectation(const ParamInfo& info, const ParamRef& ref);
// The value as JSON (choices by name; a negative null_when_negative number as null, a negative
// auto_when_negative one as "auto").
nlohmann::json param_to_json(const ParamInfo& info, const ParamRef& ref);
// The API check of one value: "<prefix><key>: expected <expectation>, found <value>".
Status check_param(const ParamInfo& info, const ParamRef& ref, const std::string& prefix);
// The default column of the docs: the JSON value in backquotes (empty for custom keys).
std::string param_default_text(const ParamInfo& info, const ParamRef& ref);
// Markdown table of the rows; `variant_column` adds a column naming the variants that use each key.
std::string param_markdown(const std::vector<ParamInfo>& rows, const std::vector<std::string>& values,
                           const std::vector<std::string>& defaults, bool variant_column);

// Index of the variant a table with a selecting first row is at (0 for plain tables).
template <class S>
int param_variant(const ParamTable<S>& t, const S& s) {
  if (t.empty() || !t[0].info.selects_variant) return 0;
  const ParamRef r = t[0].at(s);
  const ChoiceRef& c = std::get<ChoiceRef>(r);
  return c.get(c.object);
}
template <class S>
bool param_applies(const ParamTable<S>& t, const Param<S>& row, const S& s) {
  return (row.info.variants >> param_variant(t, s)) & 1u;
}

template <class S>
Status check_params(const ParamTable<S>& t, const S& s, const std::string& prefix) {
  for (const auto& row : t)
    if (param_applies(t, row, s))
      if (auto st = check_param(row.info, row.at(s), prefix); !st) return st;
  return ok_status();
}

// Writes every applicable non-custom key of `s` into `j`.
template <class S>
void params_to_json(const ParamTable<S>& t, const S& s, nlohmann::json& j) {
  for (const auto& row : t)
    if (param_applies(t, row, s) && !std::holds_alternative<CustomRef>(row.at(s))) j[row.info.key] = param_to_json(row.info, row.at(s));
}

template <class S>
const ParamInfo& param_info(const ParamTable<S>& t, const std::string& key) {
  for (const auto& row : t)
    if (key == row.info.key) return row.info;
  static const ParamInfo none;
  return none;
}

// The section's reference for docs/project.md; defaults from a default-constructed S.
template <class S>
std::string params_markdown(const ParamTable<S>& t) {
  const S def{};
  std::vector<ParamInfo> rows;
  std::vector<std::string> values, defaults;
  for (const auto& row : t) {
    rows.push_back(row.info);
    const ParamRef r = row.at(def);
    values.push_back(param_expectation(row.info, r));
    defaults.push_back(row.info.required ? "required" : row.required_when ? "" : param_default_text(row.info, r));
  }
  return param_markdown(rows, values, defaults, !t.empty() && t[0].info.selects_variant);
}

}  // namespace cine
