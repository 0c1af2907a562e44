// cinesplat-cli lab [--quick|--full] --out DIR [--assets DIR] [--only physics,playback,stability,render]
// [--points LABEL,...]:
// runs the lab's sweeps (app/cli/lab.h, docs/lab.md) and writes their raw results to DIR/lab.json;
// scripts/lab.sh then draws the charts from it.
#include <ctime>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "command.h"
#include "lab.h"

namespace {

struct LabArgs {
  bool quick = false, full = false;
  std::string out, assets = "assets", only = "physics,playback,stability,render", points;
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return s;
}

void run_lab(const LabArgs& args) {
  using cine::cli::report_error;
  namespace lab = cine::lab;
  if (args.quick && args.full) return report_error("lab: give --quick or --full, not both");
  lab::LabOptions options;
  options.quick = !args.full;
  options.assets = args.assets;
  for (std::stringstream list(args.points); list.good();) {
    std::string p;
    std::getline(list, p, ',');
    if (!p.empty()) options.points.push_back(p);
  }
  auto wants = [&](const char* part) { return args.only.find(part) != std::string::npos; };
  const auto t0 = lab::Clock::now();
  nlohmann::json out = {{"format", "cinesplat-lab"}, {"version", 1}, {"mode", options.quick ? "quick" : "full"},
                        {"started_utc", utc_now()}, {"machine", lab::machine_info()}};
  std::vector<std::string> skipped;
  auto scenes = lab::load_lab_scenes(options, skipped);
  if (!scenes) return report_error("lab: " + scenes.message());
  out["skipped"] = skipped;
  for (const std::string& s : skipped) std::fprintf(stderr, "lab: skipped %s\n", s.c_str());
  out["physics"] = nlohmann::json::array();
  if (wants("physics"))
    for (const lab::LabScene& s : *scenes) {
      out["physics"].push_back(lab::physics_error_sweep(s, options));
      if (out["physics"].back().contains("error")) return report_error("lab: " + out["physics"].back()["error"].get<std::string>());
    }
  if (wants("playback")) {
    out["playback"] = nlohmann::json::array();
    for (const lab::LabScene& s : *scenes) {
      out["playback"].push_back(lab::playback_costs(s, options));
      if (out["playback"].back().contains("error")) return report_error("lab: playback: " + out["playback"].back()["error"].get<std::string>());
    }
  }
  if (wants("stability") && !scenes->empty()) {
    out["stability"] = lab::stability_maps(scenes->front(), options);  // the demo plant
    if (out["stability"].contains("error")) return report_error("lab: " + out["stability"]["error"].get<std::string>());
  }
  if (wants("render")) {
    auto ctx = cine::gpu::create_headless_gl_context();
    if (!ctx) return report_error("lab: renderer: " + ctx.message());
    auto renderer = cine::gpu::SplatRenderer::create();
    if (!renderer) return report_error("lab: renderer: " + renderer.message());
    out["render"] = {{"gl_renderer", (*ctx)->info().renderer}, {"gl_version", (*ctx)->info().version},
                     {"failure_cases", lab::render_failure_cases(**renderer, options)},
                     {"scaling", lab::render_scaling(**renderer, options)}};
  }
  out["machine"]["load_average_end"] = lab::load_average();
  out["wall_seconds"] = lab::seconds_since(t0);
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) return report_error(args.out + ": cannot create the folder: " + ec.message());
  const auto path = std::filesystem::path(args.out) / "lab.json";
  if (auto st = cine::write_file_atomic(path, out.dump(1) + "\n"); !st) return report_error(st.message());
  std::printf("wrote %s (%s mode, %.1f s)\n", path.string().c_str(), options.quick ? "quick" : "full",
              out["wall_seconds"].get<double>());
}

const bool lab_registered = cine::cli::register_command([](CLI::App& app) {
  auto args = std::make_shared<LabArgs>();
  auto* cmd = app.add_subcommand("lab", "Run the lab's sweeps (physics error vs cost, stability maps, renderer) into DIR/lab.json");
  cmd->add_flag("--quick", args->quick, "A few minutes, small subsamples (the default)");
  cmd->add_flag("--full", args->full, "The full sweeps for docs/lab.md (under an hour)");
  cmd->add_option("--out,-o", args->out, "Folder for lab.json")->required();
  cmd->add_option("--assets", args->assets, "The project's assets folder (default ./assets)");
  cmd->add_option("--only", args->only, "Comma-separated parts to run: physics, playback, stability, render (default all)");
  cmd->add_option("--points", args->points,
                  "Comma-separated label substrings: run only these physics and playback points (and the project "
                  "default); for development, not the docs' run");
  cmd->callback([args] { run_lab(*args); });
});

}  // namespace
