#!/usr/bin/env bash
# Sets up, builds, and runs every test with ctest. Extra arguments go to ctest (e.g. -L gl, -R Ply).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$root"
scripts/setup.sh
cd "${CINE_BUILD_DIR:-build}"
rm -rf test-tmp  # scratch folders of earlier runs
ctest --output-on-failure --parallel "$(nproc)" --timeout 600 "$@"
