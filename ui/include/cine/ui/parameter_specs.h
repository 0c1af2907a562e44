#pragma once
// The project keys the parameter panels edit (docs/project.md), each with the slider range shown
// to the artist. The range is a sub-range of what the project reader accepts; every edit still goes
// through the reader (cine::ui::set_key), so a value the core refuses never enters the document.
#include <span>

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
};

// Physics, clustering, graph, loop and posing keys, in panel order.
std::span<const ParameterSpec> parameter_specs();
// The spec of one key, or null.
const ParameterSpec* find_parameter(const char* pointer);

}  // namespace cine::ui
