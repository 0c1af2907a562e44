#include "cine/ui/editor_settings.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/ui/arrow_paint.h"
#include "cine/ui/freeze_brush.h"

namespace cine::ui {

namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path editor_settings_path() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return fs::path(x) / "cinesplat" / "editor.json";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".config" / "cinesplat" / "editor.json";
  return {};
}

Result<EditorSettings> read_editor_settings(const fs::path& file) {
  EditorSettings out;
  std::ifstream in(file);
  if (!in) return out;  // no file yet: the defaults
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    return fail(file.string(), ": not JSON (", e.what(), ")");
  }
  if (!j.is_object()) return fail(file.string(), ": expected a JSON object");
  auto number = [&](const char* key, float lo, float hi, float& v) -> Status {
    if (!j.contains(key)) return ok_status();
    if (!j[key].is_number()) return fail(file.string(), ": /", key, ": expected a number");
    v = std::clamp(j[key].get<float>(), lo, hi);
    return ok_status();
  };
  if (auto st = number("brush_radius", kBrushRadiusMin, kBrushRadiusMax, out.brush_radius); !st) return st.error();
  if (auto st = number("arrow_spacing", kArrowSpacingMin, kArrowSpacingMax, out.arrow_spacing); !st) return st.error();
  return out;
}

Status write_editor_settings(const fs::path& file, const EditorSettings& settings) {
  const json j = {{"brush_radius", settings.brush_radius}, {"arrow_spacing", settings.arrow_spacing}};
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  return write_file_atomic(file, j.dump(2) + "\n");
}

}  // namespace cine::ui
