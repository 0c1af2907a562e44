#include "renderer_option.h"

namespace cine::cli {

void add_renderer_option(CLI::App* cmd, RendererOption& option) {
  cmd->add_option("--renderer", option.choice,
                  "auto (default: the GPU unless GL is a software rasterizer such as llvmpipe, then the CPU), gpu or cpu");
  cmd->add_flag("--cpu", option.cpu, "Same as --renderer cpu: the CPU reference renderer");
}

Result<gpu::RendererChoice> renderer_choice(const RendererOption& option) {
  if (option.cpu) return gpu::RendererChoice::cpu;
  return gpu::parse_renderer_choice(option.choice, "--renderer");
}

}  // namespace cine::cli
