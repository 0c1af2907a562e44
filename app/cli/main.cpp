// cinesplat-cli: the headless face of cinesplat. Every subcommand is a thin layer over the core.
#include <cstdio>
#include <vector>

#include "cine/escape.h"
#include "cine/log.h"
#include "command.h"

namespace cine::cli {
namespace {
std::vector<CommandSetup>& registry() {
  static std::vector<CommandSetup> commands;
  return commands;
}
int g_exit_code = 0;
}  // namespace

bool register_command(CommandSetup setup) {
  registry().push_back(std::move(setup));
  return true;
}
void set_exit_code(int code) { g_exit_code = code; }
void report_error(const std::string& message) {
  std::fprintf(stderr, "cinesplat-cli: error: %s\n", cine::escaped(message).c_str());  // may quote a file
  g_exit_code = 1;
}

}  // namespace cine::cli

int main(int argc, char** argv) {
  CLI::App app{"cinesplat-cli: animate 3D Gaussian Splatting scenes into looping cinemagraphs"};
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "Only print errors");
  app.parse_complete_callback([&] { if (quiet) cine::log::set_level(cine::log::Level::quiet); });
  for (auto& setup : cine::cli::registry()) setup(app);
  CLI11_PARSE(app, argc, argv);
  return cine::cli::g_exit_code;
}
