#pragma once
// The editor's command line (`cinesplat --help` lists it; docs/editor.md explains it).
#include <optional>
#include <string>

namespace cine::editor {

struct EditorArgs {
  std::string document, script, screenshot, up, dataset;
  std::string background;          // --background: the --open-dataset training background (mean, r,g,b; empty: the dataset's)
  bool random_background = false;  // --random-background
  std::string settings;            // --settings: the editor settings file (default the user's)
  double time_s = 0;               // --time: the --open-dataset budget (0: --iterations)
  int width = 1280, height = 800;  // --size WxH
  int frames = 5, downscale = 4, iterations = 3000;
  bool no_recover = false, stats = false;
};

// Parses argv; nullopt when the program should stop now with `exit_code` (--help, or a bad option,
// whose message has been printed).
std::optional<EditorArgs> parse_editor_args(int argc, char** argv, int& exit_code);

// Prints "cinesplat: error: MESSAGE" and returns the exit code for it.
int error_exit(const std::string& message);

}  // namespace cine::editor
