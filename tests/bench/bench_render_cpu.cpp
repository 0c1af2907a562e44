// CPU reference renderer: time per stage (preprocess / binning + sort / compositing) at 800x800 for
// the demo plant (~100k Gaussians) and a synthetic ~1M scene (ten plants of seeds 1..10 on a 5 x 2
// grid with overlapping crowns), each from its default 3/4 view. Prints medians and writes JSON to
// the --json path. Usage: bench_render_cpu [--json out.json] [--runs N]
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cine/default_view.h"
#include "cine/project/demo_scene.h"
#include "cine/parallel.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace {

struct Row {
  std::string name;
  size_t gaussians = 0, visible = 0, pairs = 0;
  int runs = 0;
  double preprocess = 0, binning = 0, composite = 0, total = 0, first_frame = 0;
};

Row measure(const std::string& name, const cine::SplatScene& scene, int runs) {
  const cine::Camera cam = cine::three_quarter_view(cine::robust_bounds(scene), 800, 800);
  std::vector<double> pre, bin, comp, tot;
  Row row{name, scene.size()};
  // One workspace for all runs, as an editor or trainer rendering frame after frame would use it;
  // the first frame (allocations, page faults) is timed separately.
  cine::RenderWorkspace ws;
  row.first_frame = cine::render_cpu(scene, cam, {}, ws).timings.total();
  for (int r = 0; r < runs; ++r) {
    const cine::RenderResult res = cine::render_cpu(scene, cam, {}, ws);
    pre.push_back(res.timings.preprocess_s);
    bin.push_back(res.timings.binning_s);
    comp.push_back(res.timings.composite_s);
    tot.push_back(res.timings.total());
    row.visible = res.visible_splats;
    row.pairs = res.tile_pairs;
  }
  row.runs = runs;
  row.preprocess = cine::test::median(pre);
  row.binning = cine::test::median(bin);
  row.composite = cine::test::median(comp);
  row.total = cine::test::median(tot);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int runs = 5;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs")) runs = std::max(3, std::atoi(argv[++i]));
  }
  std::vector<Row> rows;
  rows.push_back(measure("plant_100k", cine::make_demo_plant(1), runs));
  rows.push_back(measure("plants_1m", cine::make_demo_plant_grid(10), 3));

  std::printf("CPU reference render, 800x800, %d threads, median of runs (seconds)\n", cine::thread_count());
  std::printf("%-12s %9s %9s %10s %5s %10s %10s %10s %10s %11s\n", "scene", "gaussians", "visible", "tile-pairs", "runs",
              "preprocess", "bin+sort", "composite", "total", "first-frame");
  for (const Row& r : rows)
    std::printf("%-12s %9zu %9zu %10zu %5d %10.4f %10.4f %10.4f %10.4f %11.4f\n", r.name.c_str(), r.gaussians, r.visible,
                r.pairs, r.runs, r.preprocess, r.binning, r.composite, r.total, r.first_frame);
  std::printf("ratio 1M / 100k total time: %.2f (Gaussian count ratio %.2f)\n", rows[1].total / rows[0].total,
              double(rows[1].gaussians) / double(rows[0].gaussians));

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\n  \"benchmark\": \"render_cpu\",\n  \"width\": 800,\n  \"height\": 800,\n  \"threads\": " << cine::thread_count()
        << ",\n  \"scenes\": [\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      out << "    {\"name\": \"" << r.name << "\", \"gaussians\": " << r.gaussians << ", \"visible\": " << r.visible
          << ", \"tile_pairs\": " << r.pairs << ", \"runs\": " << r.runs << ", \"median_preprocess_s\": " << r.preprocess
          << ", \"median_binning_s\": " << r.binning << ", \"median_composite_s\": " << r.composite
          << ", \"median_total_s\": " << r.total << ", \"first_frame_s\": " << r.first_frame << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    out << "  ]\n}\n";
  }
  return 0;
}
