#include "cine/recon/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cine/atomic_file.h"

namespace cine::recon {

Evaluation evaluate(const SplatScene& scene, const std::vector<TrainView>& views, const Vec3f& background,
                    int sh_degree, bool with_ssim, const RenderCallback& on_render) {
  const auto start = std::chrono::steady_clock::now();
  Evaluation e;
  ForwardState st;
  RasterSettings rs;
  rs.background = background;
  rs.sh_degree = sh_degree;
  for (const TrainView& v : views) {
    render_forward(scene, v.camera, rs, st);
    Image img = st.image;
    for (float& p : img.pixels) p = std::clamp(p, 0.f, 1.f);
    if (on_render) on_render(v, img);
    ViewScore s;
    s.name = v.name;
    if (v.weight.empty()) {
      s.psnr = psnr(img, v.image);
      s.ssim = with_ssim ? ssim(img, v.image) : 0.0;
    } else {
      // Masked views are scored where they count: PSNR of the weighted error, SSIM against the
      // target blended towards the render where the weight is below 1 (as training sees it).
      Image target = v.image;
      double se = 0, w_sum = 0;
      for (size_t p = 0; p < v.weight.pixels.size(); ++p) {
        const double w = v.weight.pixels[p];
        for (size_t c = 0; c < 3; ++c) {
          const double d = double(img.pixels[3 * p + c]) - v.image.pixels[3 * p + c];
          se += w * d * d;
          target.pixels[3 * p + c] = float(w * v.image.pixels[3 * p + c] + (1 - w) * img.pixels[3 * p + c]);
        }
        w_sum += 3 * w;
      }
      s.psnr = w_sum > 0 && se > 0 ? -10.0 * std::log10(se / w_sum) : 100.0;
      s.ssim = with_ssim ? ssim(img, target) : 0.0;
    }
    if (!std::isfinite(s.psnr)) s.psnr = 100.0;
    e.mean_psnr += s.psnr, e.mean_ssim += s.ssim;
    e.views.push_back(s);
  }
  if (!views.empty()) e.mean_psnr /= double(views.size()), e.mean_ssim /= double(views.size());
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

std::string evaluation_json(const Evaluation& e, const std::string& extra) {
  nlohmann::json j;
  j["mean_psnr"] = e.mean_psnr;
  j["mean_ssim"] = e.mean_ssim;
  j["view_count"] = e.views.size();
  j["seconds"] = e.seconds;
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& v : e.views) arr.push_back({{"name", v.name}, {"psnr", v.psnr}, {"ssim", v.ssim}});
  j["views"] = arr;
  if (!extra.empty()) j.update(nlohmann::json::parse("{" + extra + "}"));
  return j.dump(2) + "\n";
}

Status write_evaluation_json(const std::filesystem::path& path, const Evaluation& e, const std::string& extra) {
  return write_file_atomic(path, evaluation_json(e, extra));
}

}  // namespace cine::recon
