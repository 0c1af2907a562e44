#pragma once
// Each cinesplat-cli subcommand lives in its own cmd_*.cpp and registers itself at start-up:
//   const bool <name>_registered = cine::cli::register_command([](CLI::App& app) { ... });
// (in an anonymous namespace; a name of its own, because a unity build compiles several in one source).
// Its callback reports its result with cine::cli::set_exit_code (0 = success).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cine::cli {

using CommandSetup = std::function<void(CLI::App& app)>;
bool register_command(CommandSetup setup);

void set_exit_code(int code);
// Prints "cinesplat-cli: error: message" to stderr and sets exit code 1.
void report_error(const std::string& message);

}  // namespace cine::cli
