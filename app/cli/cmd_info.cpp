// cinesplat-cli info FILE [--json]: what a splat file holds (format, counts, SH degree, bounds,
// ranges of the activated attributes, properties that were ignored).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cine/io/splat_io.h"
#include "cine/escape.h"
#include "cine/splat_stats.h"
#include "command.h"

namespace {

nlohmann::ordered_json range_json(const cine::ValueRange& r) { return {{"min", r.min}, {"max", r.max}, {"mean", r.mean}}; }

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s.empty() ? "none" : s;
}

void run_info(const std::string& file, bool as_json) {
  cine::SplatFileInfo info;
  auto scene = cine::read_splat_file(file, &info);
  if (!scene) return cine::cli::report_error(scene.message());
  const cine::SplatStats st = cine::compute_stats(*scene);
  const cine::Aabb& b = st.bounds;
  if (as_json) {
    nlohmann::ordered_json j = {
        {"file", file},
        {"format", info.format},
        {"encoding", info.encoding},
        {"count", st.count},
        {"sh_degree", st.sh_degree},
        {"bounds", {{"min", {b.min.x(), b.min.y(), b.min.z()}}, {"max", {b.max.x(), b.max.y(), b.max.z()}}}},
        {"extent", st.extent},
        {"scale", range_json(st.scale)},
        {"opacity", range_json(st.opacity)},
        {"color_dc", {{"r", range_json(st.color_dc[0])}, {"g", range_json(st.color_dc[1])}, {"b", range_json(st.color_dc[2])}}},
        {"has_normals", info.has_normals},
        {"ignored_properties", info.ignored_properties},
        {"skipped_elements", info.skipped_elements}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  auto line = [](const char* label, const cine::ValueRange& r) {
    std::printf("  %-20s min %-12.6g max %-12.6g mean %.6g\n", label, r.min, r.max, r.mean);
  };
  std::printf("%s\n", file.c_str());
  std::printf("  %-20s %s (%s)\n", "format:", info.format.c_str(), info.encoding.c_str());
  std::printf("  %-20s %zu\n", "gaussians:", st.count);
  std::printf("  %-20s %d\n", "sh degree:", st.sh_degree);
  std::printf("  %-20s [%g %g %g] .. [%g %g %g]\n", "bounds:", b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z());
  std::printf("  %-20s %g\n", "extent:", st.extent);
  line("scale (activated):", st.scale);
  line("opacity (activated):", st.opacity);
  line("colour DC r:", st.color_dc[0]);
  line("colour DC g:", st.color_dc[1]);
  line("colour DC b:", st.color_dc[2]);
  std::printf("  %-20s %s\n", "ignored properties:", cine::escaped(join(info.ignored_properties)).c_str());
  if (!info.skipped_elements.empty()) std::printf("  %-20s %s\n", "skipped elements:", cine::escaped(join(info.skipped_elements)).c_str());
}

const bool info_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print format, counts, SH degree, bounds and attribute ranges of a splat file");
  auto file = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("file", *file, "Splat file (.ply, compressed .ply, .spz, .splat, .ksplat)")->required();
  cmd->add_flag("--json", *as_json, "Print JSON for machines");
  cmd->callback([file, as_json] { run_info(*file, *as_json); });
});

}  // namespace
