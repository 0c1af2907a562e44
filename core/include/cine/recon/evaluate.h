#pragma once
// Scoring a scene on held-out views: PSNR and SSIM per view (render clamped to [0,1] as 3DGS's
// evaluation does) and their means, printable and writable as JSON.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cine/recon/trainer.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::recon {

struct ViewScore {
  std::string name;
  double psnr = 0, ssim = 0;
};

struct Evaluation {
  std::vector<ViewScore> views;
  double mean_psnr = 0, mean_ssim = 0;
  double seconds = 0;  // rendering + scoring time
};

// Renders `scene` (at its stored SH degree, or sh_degree if >= 0) from each view's camera on the
// background and scores it against the view's image; `on_render` (if set) sees each clamped render.
// A view with weights (masks, undistortion) is scored by its weighted squared error (PSNR) and
// against its image blended towards the render where the weight is below 1 (SSIM).
using RenderCallback = std::function<void(const TrainView& view, const Image& render)>;
Evaluation evaluate(const SplatScene& scene, const std::vector<TrainView>& views, const Vec3f& background,
                    int sh_degree = -1, bool with_ssim = true, const RenderCallback& on_render = {});

// {"mean_psnr":..,"mean_ssim":..,"views":[{"name":..,"psnr":..,"ssim":..}], ...extra} written atomically.
std::string evaluation_json(const Evaluation& e, const std::string& extra_json_fields = "");
Status write_evaluation_json(const std::filesystem::path& path, const Evaluation& e,
                             const std::string& extra_json_fields = "");

}  // namespace cine::recon
