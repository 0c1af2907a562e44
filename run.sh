#!/usr/bin/env bash
# Sets up, builds, and runs cinesplat's main job on the bundled default scene.
# Today: a headless render of assets/plant.ply to out/plant.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$root"
scripts/setup.sh
mkdir -p out
build/app/cinesplat-cli info assets/plant.ply
build/app/cinesplat-cli render assets/plant.ply --size 800x800 --background 1,1,1 --out out/plant.png
echo "run: wrote out/plant.png"
echo "run: done"
