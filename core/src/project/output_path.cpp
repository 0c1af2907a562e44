#include "cine/project/output_path.h"

#include <algorithm>

#include "cine/escape.h"

namespace cine {

namespace fs = std::filesystem;

Result<fs::path> project_output_path(const fs::path& project_path, const std::string& rel, const std::string& json_path,
                                     const std::string& elsewhere) {
  const std::string where = project_path.string() + ": " + json_path + ": ";
  std::string shown;  // appended piecewise: GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + string
  shown += '\'';
  shown += escaped(rel);
  shown += '\'';
  const std::string hint = "; a project file may only write inside its own folder (" + elsewhere + " to write elsewhere)";
  if (rel.empty()) return fail(where, "expected an output path, found an empty string");
  const fs::path r(rel);
  if (r.is_absolute() || r.has_root_name() || r.has_root_directory()) return fail(where, shown, " is an absolute path", hint);
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(project_path, ec).parent_path(), ec);
  if (ec) return fail(where, "cannot resolve the project's folder: ", ec.message());
  // weakly_canonical resolves "..", "." and every symlink along the part of the path that exists.
  const fs::path target = fs::weakly_canonical(folder / r, ec);
  if (ec) return fail(where, "cannot resolve ", shown, ": ", ec.message());
  const auto [f, t] = std::mismatch(folder.begin(), folder.end(), target.begin(), target.end());
  if (f != folder.end() || t == target.end())
    return fail(where, shown, " leads to ", escaped(target.string()), ", outside the project's folder ",
                folder.string(), hint);
  return project_path.parent_path() / r;
}

}  // namespace cine
