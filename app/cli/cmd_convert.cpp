// cinesplat-cli convert IN OUT: splat format conversion, the output format chosen by OUT's extension
// (.ply: standard 3DGS layout; .spz: Niantic's version 3; .splat: 32-byte records). Compressed PLY
// can be read, not written.
#include <cstdio>

#include "cine/log.h"
#include "cine/io/splat_io.h"
#include "command.h"

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void run_convert(const std::string& in, const std::string& out) {
  cine::SplatFileInfo info;
  auto scene = cine::read_splat_file(in, &info);
  if (!scene) return cine::cli::report_error(scene.message());
  if (ends_with(out, ".splat") && scene->sh_degree > 0)
    cine::log::warning(".splat holds SH degree 0 only: dropping the degree-" + std::to_string(scene->sh_degree) +
                       " coefficients of " + in);
  auto st = cine::write_splat_file(out, *scene);
  if (!st) return cine::cli::report_error(st.message());
  cine::log::info("wrote " + std::to_string(scene->size()) + " Gaussians from " + in + " (" + info.format + ") to " + out);
}

const bool convert_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Convert a splat file: .ply / compressed .ply / .spz / .splat in, .ply, .spz or .splat out");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("input", *in, "Input splat file (.ply, compressed .ply, .spz, .splat, .ksplat)")->required();
  cmd->add_option("output", *out, "Output file; its extension picks the format (.ply, .spz or .splat)")->required();
  cmd->callback([in, out] { run_convert(*in, *out); });
});

}  // namespace
