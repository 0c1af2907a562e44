// Training from distorted photos: a copy of NeRF-synthetic lego seen through a radial-tangential
// lens (k1 -0.15, k2 0.03, p1 0.001, p2 -0.0008) is written as transforms_train.json with those
// coefficients and 800x800 images made by the inverse model; the loader undistorts them (at full
// resolution, then downscales) and the trainer runs
// exactly as on the original (same seed, same frames, same held-out split). Both scenes are scored
// on the ORIGINAL held-out views; the check passes when the copy is within 0.5 dB of the original.
// Long: skipped by scripts/bench.sh unless asked for by name; without the shared data it says so and
// exits 0.
//   bench_long_distorted_lego [--size 100] [--iterations 1500] [--json PATH]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cine/atomic_file.h"
#include "cine/dataset/dataset.h"
#include "cine/dataset/lens_distortion.h"
#include "cine/recon/evaluate.h"
#include "cine/recon/reconstruction.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
namespace r = cine::recon;

// Where each pixel centre of the lens's photo looks in the pinhole image of the same intrinsics
// (pixel-index coordinates; NaN where the inverse has no solution): one Newton solve per pixel, made
// once for every frame (they share the lens).
std::vector<Eigen::Vector2d> photo_map(const cine::DistortedCamera& cam) {
  const cine::Intrinsics& in = cam.intrinsics;
  std::vector<Eigen::Vector2d> map(size_t(in.width) * in.height, Eigen::Vector2d::Constant(NAN));
  for (int py = 0; py < in.height; ++py)
    for (int px = 0; px < in.width; ++px)
      if (const auto x = cine::undistort(cam.lens, {(px + 0.5 - in.cx) / in.fx, (py + 0.5 - in.cy) / in.fy}))
        map[size_t(py) * in.width + px] = {in.fx * x->x() + in.cx - 0.5, in.fy * x->y() + in.cy - 0.5};
  return map;
}

// The photo the lens takes of a pinhole image: bilinear samples at the map; outside, white.
cine::Image distorted_photo(const cine::Image& pinhole, const std::vector<Eigen::Vector2d>& map) {
  const int W = pinhole.width, H = pinhole.height;
  cine::Image out(W, H, 3, 1.f);
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      const double sx = map[size_t(py) * W + px].x(), sy = map[size_t(py) * W + px].y();
      if (!(sx >= 0 && sy >= 0 && sx <= W - 1 && sy <= H - 1)) continue;
      const int x0 = std::min(int(sx), W - 2), y0 = std::min(int(sy), H - 2);
      const float fx = float(sx - x0), fy = float(sy - y0);
      for (int c = 0; c < 3; ++c)
        out.at(px, py, c) = (pinhole.at(x0, y0, c) * (1 - fx) + pinhole.at(x0 + 1, y0, c) * fx) * (1 - fy) +
                            (pinhole.at(x0, y0 + 1, c) * (1 - fx) + pinhole.at(x0 + 1, y0 + 1, c) * fx) * fy;
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int size = 100, iterations = 1500;
  std::string json_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--size") size = std::atoi(v.c_str());
    else if (a == "--iterations") iterations = std::atoi(v.c_str());
    else if (a == "--json") json_path = v;
  }
  const fs::path lego = cine::test::shared_data("nerf_synthetic/lego");
  if (lego.empty() || !fs::exists(lego / "transforms_train.json")) {
    std::printf("SKIP: the shared lego capture is absent\n");
    return 0;
  }
  const int downscale = 800 / size;
  cine::DatasetOptions dopt;
  dopt.downscale = downscale;
  auto original = cine::load_dataset(lego, dopt);
  if (!original) return std::fprintf(stderr, "%s\n", original.message().c_str()), 1;

  // The distorted copy, at full resolution (as a camera would take it); it trains downscaled as the
  // original does, undistorted before downscaling.
  auto full = cine::load_dataset(lego);
  if (!full) return std::fprintf(stderr, "%s\n", full.message().c_str()), 1;
  const fs::path copy = cine::test::scratch_dir("distorted_lego");
  fs::create_directories(copy / "train");
  std::ifstream in(lego / "transforms_train.json");
  const nlohmann::json src = nlohmann::json::parse(in);
  const cine::Camera& c0 = full->views[0].camera;
  cine::DistortedCamera lens{{c0.width, c0.height, c0.fx, c0.fy, c0.cx, c0.cy}, {}};
  lens.lens.kind = cine::LensDistortion::Kind::radial_tangential;
  lens.lens.k = {-0.15, 0.03, 0, 0}, lens.lens.p1 = 0.001, lens.lens.p2 = -0.0008;
  nlohmann::json out = {{"fl_x", c0.fx}, {"fl_y", c0.fy}, {"cx", c0.cx}, {"cy", c0.cy}, {"w", c0.width},
                        {"h", c0.height}, {"k1", lens.lens.k[0]}, {"k2", lens.lens.k[1]}, {"p1", lens.lens.p1},
                        {"p2", lens.lens.p2}, {"frames", nlohmann::json::array()}};
  const std::vector<Eigen::Vector2d> map = photo_map(lens);
  size_t v = 0;
  for (const auto& frame : src["frames"]) {
    if (v >= full->views.size()) break;
    const std::string stem = fs::path(frame["file_path"].get<std::string>()).filename().string();
    if (stem != full->views[v].name) continue;  // frames without an image are not in the dataset
    auto image = cine::load_view_image(*full, full->views[v]);
    if (!image) return std::fprintf(stderr, "%s\n", image.message().c_str()), 1;
    if (auto s = cine::write_png(copy / "train" / (stem + ".png"), distorted_photo(*image, map)); !s)
      return std::fprintf(stderr, "%s\n", s.message().c_str()), 1;
    out["frames"].push_back({{"file_path", "train/" + stem + ".png"}, {"transform_matrix", frame["transform_matrix"]}});
    ++v;
  }
  if (auto s = cine::write_file_atomic(copy / "transforms_train.json", out.dump(1)); !s)
    return std::fprintf(stderr, "%s\n", s.message().c_str()), 1;

  auto train = [&](const fs::path& dataset, int factor) -> r::Reconstruction {
    r::ReconstructOptions o;
    o.dataset = dataset;
    o.dataset_options.downscale = factor;
    o.config.iterations = iterations;
    auto prepared = r::prepare_reconstruction(o);
    if (!prepared) std::fprintf(stderr, "%s\n", prepared.message().c_str()), std::exit(1);
    std::printf("%s\n", prepared->summary.c_str());
    r::TrainLoopOptions lo;
    lo.progress_every = 0;
    if (auto s = r::train(prepared->trainer, prepared->train, lo); !s) std::fprintf(stderr, "%s\n", s.message().c_str()), std::exit(1);
    return std::move(*prepared);
  };
  r::Reconstruction a = train(lego, downscale);
  r::Reconstruction b = train(copy, downscale);
  // Both on the original held-out views (the same frames, the original pinhole cameras).
  const r::Evaluation ea = r::evaluate(r::exported_scene(a.trainer), a.test, a.trainer.config.background);
  const r::Evaluation eb = r::evaluate(r::exported_scene(b.trainer), a.test, a.trainer.config.background);
  const double gap = ea.mean_psnr - eb.mean_psnr;
  std::printf("lego %dx%d, %d iterations, %zu held-out views: original %.2f dB (SSIM %.3f), from the distorted copy "
              "%.2f dB (SSIM %.3f): %.2f dB apart -> %s\n",
              size, size, iterations, a.test.size(), ea.mean_psnr, ea.mean_ssim, eb.mean_psnr, eb.mean_ssim, gap,
              gap <= 0.5 ? "PASS (within 0.5 dB)" : "FAIL (more than 0.5 dB)");
  if (!json_path.empty()) {
    nlohmann::json j = {{"size", size}, {"iterations", iterations}, {"original_psnr", ea.mean_psnr},
                        {"distorted_copy_psnr", eb.mean_psnr}, {"gap_db", gap}};
    (void)cine::write_file_atomic(json_path, j.dump(2) + "\n");
  }
  return gap <= 0.5 ? 0 : 1;
}
