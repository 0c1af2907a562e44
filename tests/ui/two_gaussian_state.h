#pragma once
// An editor state holding a two-Gaussian scene (corners (-1,-1,-1) and (1,1,1)): enough for the
// actions, handles and camera controls that need a scene's bounds, without loading a file.
#include <memory>

#include "cine/ui/editor_state.h"

namespace cine::test {

inline cine::ui::EditorState two_gaussian_state() {
  cine::ui::EditorState s;
  auto scene = std::make_shared<cine::SplatScene>();
  scene->positions = {-1, -1, -1, 1, 1, 1};
  scene->log_scales.assign(6, -3.f);
  scene->rotations = {1, 0, 0, 0, 1, 0, 0, 0};
  scene->opacity_logits = {0, 0};
  scene->sh.assign(6, 0.f);
  s.scene = scene;
  return s;
}

}  // namespace cine::test
