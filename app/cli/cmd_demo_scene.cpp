// cinesplat-cli demo-scene --out assets/plant.ply [--plants N] [--sh-degree D]: writes the
// procedural default scene, or a grid of N plants (a large scene for scale measurements:
// scripts/scale.sh, 10 plants ~ 1M Gaussians, 51 ~ 5M).
#include <string>

#include "cine/io/splat_io.h"
#include "cine/log.h"
#include "cine/project/demo_scene.h"
#include "command.h"

namespace {

struct DemoArgs {
  std::string out = "assets/plant.ply";
  uint32_t seed = 1;
  int plants = 0;     // 0: the one plant of --seed
  int sh_degree = 0;  // > 0: higher SH bands filled with small deterministic values (a real scene's size)
};

void run_demo_scene(const DemoArgs& args) {
  cine::SplatScene scene = args.plants > 0 ? cine::make_demo_plant_grid(args.plants) : cine::make_demo_plant(args.seed);
  if (args.sh_degree > scene.sh_degree) {
    const int K0 = scene.sh_per_channel();
    cine::SplatScene wider = scene;
    wider.resize(scene.size(), args.sh_degree);
    const int K = wider.sh_per_channel();
    for (size_t i = 0; i < scene.size(); ++i)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < K; ++k)
          wider.sh[(3 * i + size_t(c)) * size_t(K) + size_t(k)] =
              k < K0 ? scene.sh[(3 * i + size_t(c)) * size_t(K0) + size_t(k)]
                     : 0.02f * float(int((i * 7 + size_t(c) * 3 + size_t(k)) % 11) - 5) / 5.f;
    scene = std::move(wider);
  }
  if (auto st = cine::write_splat_file(args.out, scene); !st) return cine::cli::report_error("--out: " + st.message());
  cine::log::info(args.out + ": " + (args.plants > 0 ? std::to_string(args.plants) + " potted plants" : "potted plant") +
                  ", " + std::to_string(scene.size()) + " Gaussians, SH degree " + std::to_string(scene.sh_degree) +
                  (args.plants > 0 ? "" : " (seed " + std::to_string(args.seed) + ")"));
}

const bool demo_scene_registered = cine::cli::register_command([](CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand("demo-scene", "Write the procedural default scene (a potted plant), or a grid of plants");
  cmd->add_option("--out,-o", args->out, "Output splat file, .ply, .spz or .splat (default assets/plant.ply)");
  cmd->add_option("--seed", args->seed, "Random seed (default 1: the shipped assets/plant.ply)");
  cmd->add_option("--plants", args->plants, "A grid of this many plants (seeds 1..N, 5 per row): 10 ~ 1M Gaussians")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--sh-degree", args->sh_degree, "Add SH bands up to this degree (small values), as real scenes have")
      ->check(CLI::Range(0, 3));
  cmd->callback([args] { run_demo_scene(*args); });
});

}  // namespace
