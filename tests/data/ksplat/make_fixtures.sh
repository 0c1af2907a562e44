#!/usr/bin/env bash
# Regenerates the .ksplat fixtures of this folder with mkkellogg's own converter (make_ksplat.mjs):
#   tests/data/ksplat/make_fixtures.sh [NPM_DIR]
# NPM_DIR holds @mkkellogg/gaussian-splats-3d (installed there if missing, with `npm install`);
# default ~/.cache/cinesplat/npm-ksplat. Needs node, npm and ../shared/data (train-1000.ply).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
npm_dir="${1:-$HOME/.cache/cinesplat/npm-ksplat}"
version=0.4.7
if [[ ! -f "$npm_dir/node_modules/@mkkellogg/gaussian-splats-3d/package.json" ]]; then
  mkdir -p "$npm_dir"
  (cd "$npm_dir" && npm install --no-audit --no-fund "@mkkellogg/gaussian-splats-3d@$version")
fi
train="$root/../shared/data/ply/train-1000.ply"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# The demo plant, every 48th Gaussian (2036 of 97,712): the test takes the same ones from
# assets/plant.ply, so no second PLY is committed.
python3 - "$root/assets/plant.ply" "$tmp/plant-every48.ply" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
head = data[:end].decode()
n = int(next(l for l in head.splitlines() if l.startswith("element vertex")).split()[2])
stride = (len(data) - end) // n
rows = [data[end + i * stride:end + (i + 1) * stride] for i in range(0, n, 48)]
head = head.replace(f"element vertex {n}\n", f"element vertex {len(rows)}\n")
open(sys.argv[2], "wb").write(head.encode() + b"".join(rows))
PY
make() { node "$here/make_ksplat.mjs" "$npm_dir" "$@"; }
make "$train" "$here/train-1000.l0.sh2.ksplat" 0 2
make "$train" "$here/train-1000.l1.sh2.ksplat" 1 2
make "$train" "$here/train-1000.l2.sh2.ksplat" 2 2
make "$train" "$here/train-1000.l2.sh1.ksplat" 2 1
make "$tmp/plant-every48.ply" "$here/plant-every48.l0.ksplat" 0 0
make "$tmp/plant-every48.ply" "$here/plant-every48.l1.3sections.ksplat" 1 0 700
make "$tmp/plant-every48.ply" "$here/plant-every48.l2.ksplat" 2 0
