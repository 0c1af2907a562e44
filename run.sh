#!/usr/bin/env bash
# Sets up, builds, and runs cinesplat's main job on the bundled default scene (assets/plant.ply
# animated by assets/plant.cine.json):
#   - with a display (DISPLAY or WAYLAND_DISPLAY set): opens the editor on the default project,
#     playing its loop;
#   - without one (or with CINE_HEADLESS=1): renders a still to out/plant.png and exports the
#     48-frame looping cinemagraph to out/plant-loop.mp4.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$root"
scripts/setup.sh
cli=build/app/cinesplat-cli

if [[ -z "${CINE_HEADLESS:-}" && ( -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ) ]]; then
  echo "run: opening the editor on assets/plant.cine.json (set CINE_HEADLESS=1 to export instead)"
  exec build/app/cinesplat assets/plant.cine.json
fi

mkdir -p out
"$cli" info assets/plant.ply
"$cli" render assets/plant.ply --size 800x800 --background 1,1,1 --out out/plant.png
"$cli" animate assets/plant.cine.json --out out/plant-loop.mp4
echo "run: wrote out/plant.png (still) and out/plant-loop.mp4 (looping cinemagraph)"
