// Undistortion at load: the cost per camera (choosing the pinhole: the image border inverted by
// Newton iterations) and per image (resampling RGB + weight through the forward model, bilinear),
// for a radial-tangential (OPENCV) and a fisheye (OPENCV_FISHEYE) lens at 800x800 (lego) and
// 1920x1080 (a phone video frame). Prints medians of wall time and of process CPU time (the latter
// is what a loaded shared machine distorts least); writes JSON to --json.
// Usage: bench_undistort [--json out.json] [--runs N]
#include <chrono>
#include <ctime>
#include <optional>
#include <tuple>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cine/dataset/lens_distortion.h"
#include "cine/parallel.h"
#include "test_support.h"

namespace {

struct Row {
  std::string lens;
  int width = 0, height = 0;
  double per_camera_ms = 0, per_image_ms = 0, per_image_cpu_ms = 0;
};

// Median wall and CPU milliseconds of f over `runs` calls.
template <class F>
std::pair<double, double> median_ms(int runs, F&& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const auto a = std::chrono::steady_clock::now();
    const std::clock_t c = std::clock();
    f();
    cpu.push_back(1000.0 * double(std::clock() - c) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  return {cine::test::median(wall), cine::test::median(cpu)};
}

Row measure(const std::string& name, cine::LensDistortion lens, int w, int h, double f, int runs) {
  cine::DistortedCamera cam{{w, h, f, f, 0.5 * w + 3.2, 0.5 * h - 2.1}, lens};
  Row row{name, w, h};
  std::optional<cine::Intrinsics> pinhole;
  row.per_camera_ms = median_ms(runs, [&] { pinhole = cine::undistorted_intrinsics(cam); }).first;
  if (!pinhole) {
    std::fprintf(stderr, "%s: the lens does not invert\n", name.c_str());
    return row;
  }
  cine::Image image(w, h, 4, 0.5f);  // RGB + weight, as load_view resamples them
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float((i * 2654435761u) % 1000) / 1000.f;
  cine::Image valid;
  std::tie(row.per_image_ms, row.per_image_cpu_ms) =
      median_ms(runs, [&] { (void)cine::undistort_image(image, cam, *pinhole, &valid); });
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
  cine::LensDistortion opencv;
  opencv.kind = cine::LensDistortion::Kind::radial_tangential;
  opencv.k = {-0.25, 0.08, 0, 0}, opencv.p1 = 0.001, opencv.p2 = -0.0015;
  cine::LensDistortion fisheye;
  fisheye.kind = cine::LensDistortion::Kind::fisheye;
  fisheye.k = {0.02, -0.01, 0.003, -0.0005};
  std::vector<Row> rows;
  for (auto [w, h] : {std::pair{800, 800}, std::pair{1920, 1080}}) {
    rows.push_back(measure("OPENCV", opencv, w, h, 0.8 * w, runs));
    rows.push_back(measure("OPENCV_FISHEYE", fisheye, w, h, 0.45 * w, runs));
  }
  std::printf("undistortion, %d threads, median of %d runs\n", cine::thread_count(), runs);
  std::printf("%-16s %-10s %14s %14s %18s\n", "lens", "size", "per camera", "per image", "per image (CPU)");
  for (const Row& r : rows)
    std::printf("%-16s %4dx%-5d %11.1f ms %11.1f ms %15.1f ms\n", r.lens.c_str(), r.width, r.height, r.per_camera_ms,
                r.per_image_ms, r.per_image_cpu_ms);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\"threads\": " << cine::thread_count() << ", \"runs\": " << runs << ", \"rows\": [";
    for (size_t i = 0; i < rows.size(); ++i)
      out << (i ? ", " : "") << "{\"lens\": \"" << rows[i].lens << "\", \"width\": " << rows[i].width
          << ", \"height\": " << rows[i].height << ", \"per_camera_ms\": " << rows[i].per_camera_ms
          << ", \"per_image_ms\": " << rows[i].per_image_ms << ", \"per_image_cpu_ms\": " << rows[i].per_image_cpu_ms << "}";
    out << "]}\n";
  }
  return 0;
}
