#!/usr/bin/env bash
# The lab (docs/lab.md): runs `cinesplat-cli lab` (physics error against cost, stability maps,
# renderer failure cases and scaling) and draws its charts with Debian's python3-matplotlib.
#   scripts/lab.sh [--quick|--full] [--out DIR] [--doc FILE] [--cli PATH]
#     --quick (default)  a few minutes: small subsamples, few points (what the ctest runs)
#     --full             the docs' run, under an hour: scripts/lab.sh --full --out docs/lab --doc docs/lab.md
#     --out DIR          lab.json and the PNG charts (default out/lab)
#     --doc FILE         also rewrite the tables between the lab markers of FILE from the JSON
#     --cli PATH         the cinesplat-cli to run (default build/app/cinesplat-cli; build it first:
#                        scripts/setup.sh or cmake --build build --target cinesplat-cli)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode=--quick
out="$root/out/lab"
doc=""
cli="$root/build/app/cinesplat-cli"
while (($#)); do
  case "$1" in
    --quick|--full) mode="$1" ;;
    --out) out="$2"; shift ;;
    --doc) doc="$2"; shift ;;
    --cli) cli="$2"; shift ;;
    *) echo "usage: scripts/lab.sh [--quick|--full] [--out DIR] [--doc FILE] [--cli PATH]" >&2; exit 2 ;;
  esac
  shift
done
# Debian's interpreter, where apt's python3-matplotlib lives (scripts/packages.txt), whatever
# python3 comes first on PATH.
python=/usr/bin/python3
if ! "$python" -c "import matplotlib" 2>/dev/null; then
  echo "lab.sh: $python cannot import matplotlib: install python3-matplotlib (scripts/setup.sh does)" >&2
  exit 3
fi
[[ -x "$cli" ]] || { echo "lab.sh: $cli not found: build it first (scripts/setup.sh)" >&2; exit 2; }
mkdir -p "$out"
start=$(date +%s)
"$cli" lab "$mode" --out "$out" --assets "$root/assets"
doc_args=()
[[ -n "$doc" ]] && doc_args=(--doc "$doc")
"$python" "$root/scripts/lab_charts.py" --json "$out/lab.json" --out "$out" "${doc_args[@]}"
echo "lab.sh: $mode done in $(( $(date +%s) - start )) s; results in $out"
