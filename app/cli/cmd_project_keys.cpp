// cinesplat-cli project-keys [--write docs/project.md] (hidden): the project file's key reference,
// generated from the key tables (cine/project/project_keys.h). Prints it, or rewrites the part of
// the given Markdown file between the project-keys markers.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/project/project_keys.h"
#include "command.h"

namespace {

void run_project_keys(const std::string& write_path) {
  const std::string generated = cine::project_keys_markdown();
  if (write_path.empty()) {
    std::printf("%s", generated.c_str());
    return;
  }
  std::ifstream in(write_path, std::ios::binary);
  if (!in) return cine::cli::report_error(write_path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const size_t begin = text.find(cine::kProjectKeysBegin), end = text.find(cine::kProjectKeysEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin)
    return cine::cli::report_error(write_path + ": expected the markers " + cine::kProjectKeysBegin + " and " +
                                   cine::kProjectKeysEnd);
  const size_t body = begin + std::string(cine::kProjectKeysBegin).size();
  const std::string updated = text.substr(0, body) + "\n" + generated + "\n" + text.substr(end);
  if (auto st = cine::write_file_atomic(write_path, updated); !st) return cine::cli::report_error(st.message());
}

const bool project_keys_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("project-keys", "Print the project file's key reference (docs/project.md)");
  cmd->group("");  // hidden: a maintenance tool
  auto write_path = std::make_shared<std::string>();
  cmd->add_option("--write", *write_path, "Rewrite the generated part of this Markdown file instead");
  cmd->callback([write_path] { run_project_keys(*write_path); });
});

}  // namespace
