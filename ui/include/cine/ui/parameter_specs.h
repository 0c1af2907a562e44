#pragma once
// The project keys the parameter panels edit (docs/project.md), each with the slider range shown
// to the artist. The range the core accepts and the key's doc line come from the core's parameter
// tables (cine/project/project_keys.h); the slider shows the part of it an artist uses, clamped to
// it (a test checks every slider lies inside), and every edit still goes through the reader
// (cine::ui::set_key), so a value the core refuses never enters the document.
#include <nlohmann/json.hpp>
#include <span>

#include "cine/project/param_table.h"

namespace cine::ui {

struct ParameterSpec {
  enum class Kind { real, integer, boolean, choice };
  const char* pointer;  // JSON pointer into the project, "/physics/C_k"
  const char* label;
  Kind kind;
  double lo = 0, hi = 1;          // slider range (real, integer)
  bool logarithmic = false;
  const char* choices = nullptr;  // choice: names separated by '|', as the project file spells them
  const char* help = "";
  const char* group = "";         // panel section
  // Shown only while the key at `shown_when` has the choice `shown_value` (a mode's own setting:
  // the secondary posing's sweeps); null: always shown.
  const char* shown_when = nullptr;
  const char* shown_value = nullptr;
};

// Physics, clustering, graph, loop and posing keys, in panel order.
std::span<const ParameterSpec> parameter_specs();
// The spec of one key, or null.
const ParameterSpec* find_parameter(const char* pointer);
// The core's row for a pointer "/section/key" of the physics, clustering, graph, loop or posing
// tables, or null.
const ParamInfo* core_parameter(const char* pointer);
// The slider range of a spec: its own, inside the core's (open ends moved in by a hair).
void slider_range(const ParameterSpec& spec, double& lo, double& hi);
// Whether the panel shows the spec for a project (its project_to_json): shown_when, above.
bool parameter_shown(const ParameterSpec& spec, const nlohmann::json& project);

}  // namespace cine::ui
