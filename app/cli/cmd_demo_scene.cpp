// cinesplat-cli demo-scene --out assets/plant.ply: writes the procedural default scene.
#include <string>

#include "cine/project/demo_scene.h"
#include "cine/log.h"
#include "cine/io/ply.h"
#include "command.h"

namespace {

struct DemoArgs {
  std::string out = "assets/plant.ply";
  uint32_t seed = 1;
};

void run_demo_scene(const DemoArgs& args) {
  const cine::SplatScene scene = cine::make_demo_plant(args.seed);
  if (auto st = cine::write_splat_ply(args.out, scene); !st) return cine::cli::report_error("--out: " + st.message());
  cine::log::info(args.out + ": potted plant, " + std::to_string(scene.size()) + " Gaussians (seed " +
                  std::to_string(args.seed) + ")");
}

const bool registered = cine::cli::register_command([](CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand("demo-scene", "Write the procedural default scene (a potted plant) as a 3DGS PLY");
  cmd->add_option("--out,-o", args->out, "Output PLY (default assets/plant.ply)");
  cmd->add_option("--seed", args->seed, "Random seed (default 1: the shipped assets/plant.ply)");
  cmd->callback([args] { run_demo_scene(*args); });
});

}  // namespace
