// Picking on real scenes: the CPU ray query (pick_ray) and the rasterizer-order pick
// (pick_rendered) against the CPU rasterizer's expected depth (sum z alpha T / alpha) at the same
// pixel, on up to 120 pixels spread over the covered part (alpha >= 0.5) of a 256x256 default view.
// Reports each method's hit rate on covered pixels, the median and 90th percentile depth error as a
// fraction of the scene's size (pick_rendered with the centre's depth as the depth map has it, its
// default, and with surface_point), how often the two pick the same Gaussian, and the time per pick.
// Scenes: assets/plant.ply and ../shared/data/ply/*.ply (skipped when absent).
// Usage: bench_pick [--json out.json] [--samples N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cine/default_view.h"
#include "cine/io/splat_io.h"
#include "cine/render/pick.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace {

struct MethodStats {
  double hit_rate = 0, median_err = 0, p90_err = 0, median_ms = 0;
};

struct Row {
  std::string name;
  size_t gaussians = 0;
  int samples = 0;
  MethodStats ray, rendered;
  double same_gaussian = 0;
  double surface_median_err = 0, surface_p90_err = 0;  // pick_rendered with surface_point
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

Row measure(const std::string& name, const cine::SplatScene& scene, int max_samples) {
  Row row{name, scene.size()};
  const cine::Aabb box = cine::robust_bounds(scene);
  const cine::Camera cam = cine::three_quarter_view(box, 256, 256);
  cine::RenderOptions opt;
  opt.normalize_depth = true;
  const cine::RenderResult ref = cine::render_cpu(scene, cam, opt);
  std::vector<std::pair<int, int>> covered;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (ref.alpha.at(x, y, 0) >= 0.5f) covered.emplace_back(x, y);
  const size_t step = std::max<size_t>(1, covered.size() / size_t(max_samples));
  const double size = double(box.size().norm());
  std::vector<double> err_ray, err_rendered, err_surface, ms_ray, ms_rendered;
  cine::PickOptions surface;
  surface.surface_point = true;
  int hits_ray = 0, hits_rendered = 0, same = 0, both = 0;
  for (size_t k = 0; k < covered.size() && row.samples < max_samples; k += step, ++row.samples) {
    const auto [x, y] = covered[k];
    const double expected = ref.depth.at(x, y, 0);
    double t0 = now_s();
    const cine::PickResult a = cine::pick_ray(scene, cam, float(x), float(y));
    ms_ray.push_back(1e3 * (now_s() - t0));
    t0 = now_s();
    const cine::PickResult b = cine::pick_rendered(scene, cam, x, y);
    ms_rendered.push_back(1e3 * (now_s() - t0));
    if (a.hit) ++hits_ray, err_ray.push_back(std::abs(double(a.depth) - expected) / size);
    if (b.hit) ++hits_rendered, err_rendered.push_back(std::abs(double(b.depth) - expected) / size);
    if (a.hit && b.hit) ++both, same += a.gaussian == b.gaussian;
    const cine::PickResult c = cine::pick_rendered(scene, cam, x, y, surface);
    if (c.hit) err_surface.push_back(std::abs(double(c.depth) - expected) / size);
  }
  auto stats = [&](int hits, const std::vector<double>& err, const std::vector<double>& ms) {
    return MethodStats{double(hits) / std::max(1, row.samples), percentile(err, 0.5), percentile(err, 0.9),
                       cine::test::median(ms)};
  };
  row.ray = stats(hits_ray, err_ray, ms_ray);
  row.rendered = stats(hits_rendered, err_rendered, ms_rendered);
  row.same_gaussian = double(same) / std::max(1, both);
  row.surface_median_err = percentile(err_surface, 0.5);
  row.surface_p90_err = percentile(err_surface, 0.9);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int samples = 120;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--samples")) samples = std::max(10, std::atoi(argv[++i]));
  }
  std::vector<std::pair<std::string, std::filesystem::path>> files = {{"plant", cine::test::source_path("assets/plant.ply")}};
  for (const char* f : {"train-1000.ply", "donut-sh0.ply", "guitar.compressed.ply"}) {
    const auto p = cine::test::shared_data(std::string("ply/") + f);
    if (!p.empty() && std::filesystem::exists(p)) files.emplace_back(f, p);
    else std::printf("(skipping %s: ../shared/data is absent)\n", f);
  }
  std::vector<Row> rows;
  for (const auto& [name, path] : files) {
    auto scene = cine::read_splat_file(path);
    if (!scene) {
      std::fprintf(stderr, "bench_pick: %s\n", scene.message().c_str());
      return 1;
    }
    rows.push_back(measure(name, *scene, samples));
  }
  std::printf("picking vs the rasterizer's expected depth, 256x256 default view; depth errors as a fraction of the scene size\n");
  std::printf("%-22s %9s %7s | %-34s | %-38s | %-22s | %7s\n", "scene", "gaussians", "samples", "ray: hit  median-err  p90-err  ms",
              "rendered: hit  median-err  p90-err  ms", "surface-point: med  p90", "same-id");
  for (const Row& r : rows)
    std::printf("%-22s %9zu %7d | %5.3f %10.5f %9.5f %6.2f | %13.3f %10.5f %9.5f %6.2f | %13.5f %8.5f | %7.3f\n", r.name.c_str(),
                r.gaussians, r.samples, r.ray.hit_rate, r.ray.median_err, r.ray.p90_err, r.ray.median_ms, r.rendered.hit_rate,
                r.rendered.median_err, r.rendered.p90_err, r.rendered.median_ms, r.surface_median_err, r.surface_p90_err,
                r.same_gaussian);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\n  \"benchmark\": \"pick\",\n  \"scenes\": [\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      auto m = [&](const char* k, const MethodStats& s) {
        out << "\"" << k << "\": {\"hit_rate\": " << s.hit_rate << ", \"median_err\": " << s.median_err
            << ", \"p90_err\": " << s.p90_err << ", \"median_ms\": " << s.median_ms << "}";
      };
      out << "    {\"name\": \"" << r.name << "\", \"gaussians\": " << r.gaussians << ", \"samples\": " << r.samples << ", ";
      m("ray", r.ray);
      out << ", ";
      m("rendered", r.rendered);
      out << ", \"surface_point_median_err\": " << r.surface_median_err << ", \"surface_point_p90_err\": " << r.surface_p90_err;
      out << ", \"same_gaussian\": " << r.same_gaussian << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    out << "  ]\n}\n";
  }
  return 0;
}
