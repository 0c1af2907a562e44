#pragma once
// --renderer auto|gpu|cpu (and its old shorthand --cpu), shared by render, orbit and animate.
#include <CLI/CLI.hpp>
#include <string>

#include "cine/gpu/frame_renderer.h"

namespace cine::cli {

struct RendererOption {
  std::string choice = "auto";
  bool cpu = false;
};

void add_renderer_option(CLI::App* cmd, RendererOption& option);
// --cpu wins over --renderer; an unknown --renderer value is an error naming it.
Result<gpu::RendererChoice> renderer_choice(const RendererOption& option);

}  // namespace cine::cli
