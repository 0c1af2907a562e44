// cinesplat-cli info FILE: what a splat file holds.
#include <cstdio>

#include "cine/ply.h"
#include "command.h"

namespace {

void run_info(const std::string& file) {
  auto scene = cine::read_splat_ply(file);
  if (!scene) return cine::cli::report_error(scene.message());
  const cine::Aabb box = scene->bounds();
  std::printf("%s\n  gaussians: %zu\n  sh degree: %d\n  bounds: [%g %g %g] .. [%g %g %g]\n", file.c_str(),
              scene->size(), scene->sh_degree, box.min.x(), box.min.y(), box.min.z(), box.max.x(),
              box.max.y(), box.max.z());
}

const bool registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print counts, SH degree, bounds and attribute ranges of a splat file");
  auto file = std::make_shared<std::string>();
  cmd->add_option("file", *file, "Splat file (.ply, .splat, compressed .ply)")->required();
  cmd->callback([file] { run_info(*file); });
});

}  // namespace
