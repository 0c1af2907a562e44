#pragma once
// What the project reader says of a JSON document read as the file `name` (every message starts with
// it): its message, or "(no error)" when the document reads. For the project-format tests.
#include <nlohmann/json.hpp>
#include <string>

#include "cine/project/project.h"

namespace cine::test {

inline std::string project_error_of(const nlohmann::json& j, const std::string& name = "plant.cine.json") {
  auto p = cine::project_from_json(j, name);
  return p ? std::string("(no error)") : p.message();
}

}  // namespace cine::test
