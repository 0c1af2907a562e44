#!/usr/bin/env bash
# Checks the include layering (docs/architecture.md): core never includes GL, EGL, GLFW, ImGui or
# gpu / ui / app headers; gpu never includes ImGui, ui or app headers; ui never includes app
# headers. Prints every violation as file:line and exits 1 if there is one.
#   scripts/check_layering.sh [ROOT]     check the tree at ROOT (default: this repository)
#   scripts/check_layering.sh --self-test plant one violation per rule in a scratch tree and
#                                         check that each is caught (and a clean tree passes)
set -euo pipefail

check() {
  local root="$1" status=0
  # App headers are included by bare name ("command.h"); collect them so a lower layer cannot.
  local app_headers
  app_headers="$(cd "$root" && find app -name '*.h' -printf '%f\n' 2>/dev/null | sed 's/\./\\./g' | paste -sd'|' -)"
  local app_pattern='"(\.\./)*app/'
  [[ -n "$app_headers" ]] && app_pattern="$app_pattern|\"($app_headers)\""
  local gl_pattern='<(glad/|GL/|GLES[0-9]*/|EGL/|GLFW/)'
  local imgui_pattern='[<"](imgui|backends/imgui)'
  # layer : forbidden include pattern (extended regex on the text after #include)
  local rules=(
    "core|$gl_pattern|$imgui_pattern|\"cine/(gpu|ui)/|$app_pattern"
    "gpu|$imgui_pattern|\"cine/ui/|$app_pattern"
    "ui|$app_pattern"
  )
  for rule in "${rules[@]}"; do
    local layer="${rule%%|*}" pattern="${rule#*|}"
    [[ -d "$root/$layer" ]] || continue
    while IFS= read -r hit; do
      echo "layering: $hit: $layer must not include this (docs/architecture.md)"
      status=1
    done < <(cd "$root" && grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.cc' \
                 "^[[:space:]]*#[[:space:]]*include[[:space:]]*($pattern)" "$layer" || true)
  done
  return $status
}

self_test() {
  local tmp
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' RETURN
  mkdir -p "$tmp"/{core/src,gpu/src,ui/src,app/cli}
  echo '#pragma once' > "$tmp/app/cli/command.h"
  echo '#include "cine/scene.h"' > "$tmp/core/src/ok.cpp"
  echo '#include <glad/gl.h>' > "$tmp/gpu/src/ok.cpp"
  echo '#include <imgui.h>' > "$tmp/ui/src/ok.cpp"
  check "$tmp" > /dev/null || { echo "self-test: a clean tree was rejected"; return 1; }
  local plants=(
    "core/src/bad.cpp|#include <glad/gl.h>"
    "core/src/bad.cpp|#include <GLFW/glfw3.h>"
    "core/src/bad.cpp|#include <EGL/egl.h>"
    "core/src/bad.cpp|#include <imgui.h>"
    "core/src/bad.cpp|#include \"cine/gpu/splat_renderer.h\""
    "core/src/bad.cpp|#include \"cine/ui/undo_stack.h\""
    "core/src/bad.cpp|  #  include \"command.h\""
    "gpu/src/bad.cpp|#include <imgui.h>"
    "gpu/src/bad.cpp|#include \"cine/ui/viewer_panels.h\""
    "gpu/src/bad.cpp|#include \"../../app/cli/command.h\""
    "ui/src/bad.cpp|#include \"command.h\""
  )
  for plant in "${plants[@]}"; do
    local file="${plant%%|*}" line="${plant#*|}"
    echo "$line" > "$tmp/$file"
    if check "$tmp" > /dev/null; then
      echo "self-test: not caught: $file: $line"
      return 1
    fi
    rm "$tmp/$file"
  done
  echo "self-test: ${#plants[@]} planted violations caught, the clean tree passes"
}

if [[ "${1:-}" == "--self-test" ]]; then
  self_test
else
  root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
  check "$root" && echo "layering: core, gpu, ui and app include only what they may"
fi
