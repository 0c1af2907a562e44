// cinesplat-cli eval SCENE DATASET: PSNR and SSIM of any splat file against a dataset split, the images
// composited on the dataset's background as the trainer sees them.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cine/dataset/dataset.h"
#include "cine/image.h"
#include "cine/recon/dataset_views.h"
#include "cine/recon/evaluate.h"
#include "cine/io/splat_io.h"
#include "cine/app/arg_parse.h"
#include "command.h"

namespace {

struct Options {
  std::string scene, dataset, split = "test", output, background, renders;
  int downscale = 1, holdout = 0;
  bool json = false;
};

void run(const Options& o) {
  namespace r = cine::recon;
  auto scene = cine::read_splat_file(o.scene);
  if (!scene) return cine::cli::report_error(scene.message());
  cine::DatasetOptions dopt;
  dopt.split = o.split;
  dopt.downscale = o.downscale;
  if (auto st = cine::args::override_colour("--background", o.background, dopt.background); !st)
    return cine::cli::report_error(st.message());
  auto ds = cine::load_dataset(o.dataset, dopt);
  if (!ds) return cine::cli::report_error(ds.message());
  // --holdout N scores the views reconstruct held out (every N-th); otherwise the whole split.
  std::vector<size_t> idx = o.holdout > 0 ? r::split_views(ds->views.size(), o.holdout).test
                                          : r::split_views(ds->views.size(), 0).train;
  if (idx.empty()) return cine::cli::report_error(o.dataset + ": no views to score");
  auto views = r::load_views(*ds, idx);
  if (!views) return cine::cli::report_error(views.message());
  // --renders: each view's render beside its ground truth, for looking at what the scores mean.
  r::RenderCallback save_render;
  cine::Status render_status = cine::ok_status();
  if (!o.renders.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.renders, ec);
    if (ec) return cine::cli::report_error("--renders: cannot create " + o.renders + ": " + ec.message());
    save_render = [&](const r::TrainView& v, const cine::Image& render) {
      const cine::Image& truth = v.image;
      cine::Image pair(render.width * 2, render.height, 3);
      for (int y = 0; y < render.height; ++y)
        for (int x = 0; x < render.width; ++x)
          for (int c = 0; c < 3; ++c) {
            pair.at(x, y, c) = render.at(x, y, c);
            pair.at(render.width + x, y, c) = truth.at(x, y, c);
          }
      const auto path = std::filesystem::path(o.renders) / (std::filesystem::path(v.name).stem().string() + ".png");
      if (auto st = cine::write_png(path, pair); !st && render_status.ok()) render_status = st;
    };
  }
  const r::Evaluation e = r::evaluate(*scene, *views, ds->background, -1, true, save_render);
  if (!render_status) return cine::cli::report_error(render_status.message());
  std::ostringstream extra;
  extra << "\"scene\": " << nlohmann::json(o.scene).dump() << ", \"dataset\": " << nlohmann::json(o.dataset).dump()
        << ", \"split\": " << nlohmann::json(o.split).dump() << ", \"holdout\": " << o.holdout
        << ", \"downscale\": " << o.downscale << ", \"gaussians\": " << scene->size();
  if (!o.output.empty())
    if (auto s = r::write_evaluation_json(o.output, e, extra.str()); !s) return cine::cli::report_error(s.message());
  if (o.json) {
    std::fputs(r::evaluation_json(e, extra.str()).c_str(), stdout);
    return;
  }
  for (const auto& v : e.views) std::printf("  %-24s PSNR %7.3f dB  SSIM %.4f\n", v.name.c_str(), v.psnr, v.ssim);
  std::printf("%s on %s (%s, %zu views): PSNR %.3f dB  SSIM %.4f\n", o.scene.c_str(), o.dataset.c_str(), o.split.c_str(),
              e.views.size(), e.mean_psnr, e.mean_ssim);
}

const bool eval_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Score a splat file (PSNR, SSIM) against a dataset split");
  auto o = std::make_shared<Options>();
  cmd->add_option("scene", o->scene, "Splat file (.ply, .spz, .splat, .ksplat)")->required();
  cmd->add_option("dataset", o->dataset, "Dataset folder or transforms*.json")->required();
  cmd->add_option("--split", o->split, "NeRF-synthetic split: train | val | test");
  cmd->add_option("--downscale", o->downscale, "Integer image downscale factor")->check(CLI::PositiveNumber);
  cmd->add_option("--holdout", o->holdout, "Score only every N-th view (the ones reconstruct --holdout N held out)");
  cmd->add_option("--background", o->background, "Background colour r,g,b (default: the dataset's)");
  cmd->add_flag("--json", o->json, "Print the scores as JSON");
  cmd->add_option("--output", o->output, "Also write the JSON to this file");
  cmd->add_option("--renders", o->renders, "Write each view's render beside its ground truth as DIR/<view>.png");
  cmd->callback([o] { run(*o); });
});

}  // namespace
