#include "editor_args.h"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cine/app/arg_parse.h"

namespace cine::editor {

int error_exit(const std::string& message) {
  std::fprintf(stderr, "cinesplat: error: %s\n", message.c_str());
  return 1;
}

std::optional<EditorArgs> parse_editor_args(int argc, char** argv, int& exit_code) {
  EditorArgs args;
  std::string size = "1280x800", time;
  CLI::App app{"cinesplat: the cinemagraph editor (docs/editor.md)"};
  app.add_option("document", args.document, "a splat scene (.ply, .spz, .splat) or a project (.cine.json) to open");
  app.add_option("--script", args.script, "run the commands of FILE (docs/editor.md), then exit")->check(CLI::ExistingFile);
  app.add_option("--screenshot", args.screenshot, "after --frames frames, save the window to this PNG and exit");
  app.add_option("--frames", args.frames, "frames before --screenshot (default 5; the preview is waited for)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--size", size, "window size WxH (default 1280x800)");
  app.add_option("--up", args.up, "up axis x,y,z of the camera (default: the project's, else 0,0,1)");
  app.add_option("--open-dataset", args.dataset,
                 "reconstruct a scene from the posed images in DIR (File > Open dataset), then open it")
      ->check(CLI::ExistingPath);
  app.add_option("--downscale", args.downscale, "--open-dataset image downscale (default 4)")->check(CLI::Range(1, 64));
  app.add_option("--iterations", args.iterations, "--open-dataset training iterations (default 3000)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--time", time, "--open-dataset wall-clock budget (90s, 10m, 1.5h) instead of --iterations");
  app.add_option("--background", args.background,
                 "--open-dataset background: mean (the photos' mean colour) or r,g,b (default: the dataset's)");
  app.add_flag("--random-background", args.random_background, "--open-dataset: a random background colour each step");
  app.add_option("--settings", args.settings,
                 "the editor settings file: brush radius, arrow spacing (default ~/.config/cinesplat/editor.json; "
                 "a --script session without it keeps the defaults and writes none)");
  app.add_flag("--no-recover", args.no_recover, "do not offer to recover an autosave");
  app.add_flag("--stats", args.stats, "print each new loop's latency and, at exit, the playback frame rate");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e);
    return std::nullopt;
  }
  auto parsed = cine::args::parse_size(size);
  if (!parsed) {
    exit_code = error_exit(parsed.message());
    return std::nullopt;
  }
  args.width = parsed->first, args.height = parsed->second;
  if (!time.empty()) {
    auto budget = cine::args::parse_duration("--time", time);
    if (!budget) {
      exit_code = error_exit(budget.message());
      return std::nullopt;
    }
    args.time_s = *budget;
  }
  if (!args.background.empty() && args.background != "mean") {  // checked here, as the CLI does
    Vec3f colour;
    if (auto st = cine::args::override_colour("--background", args.background, colour); !st) {
      exit_code = error_exit(st.message());
      return std::nullopt;
    }
  }
  return args;
}

}  // namespace cine::editor
