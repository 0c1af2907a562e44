#include "cinemagraph_run.h"

#include "cine/log.h"
#include "progress_line.h"

namespace cine::cli {

Result<Cinemagraph> run_project_verbose(const std::filesystem::path& project_path, int frames_override,
                                        const std::atomic<bool>* cancel) {
  auto c = load_cinemagraph(project_path, frames_override);
  if (!c) return c.error();
  if (auto st = build_model(*c); !st) return st.error();
  log::info(describe_model(*c) + ", model built in " + std::to_string(c->build_s) + " s");
  ProgressLine progress("simulate");
  if (auto st = simulate(*c, [&](int d, int t) { progress.update(d, t); }, cancel); !st) return st.error();
  return c;
}

}  // namespace cine::cli
