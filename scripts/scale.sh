#!/usr/bin/env bash
# Time and peak memory of info / render (CPU and GPU) / simulate on large generated scenes: a grid of
# demo plants (cinesplat-cli demo-scene --plants N --sh-degree 3; 10 plants ~ 1M Gaussians, 51 ~ 5M),
# nothing committed. Prints the markdown table of docs/reliability.md: wall time and peak resident
# memory (/usr/bin/time -v), and peak / raw attribute bytes (4 bytes x (3 + 3 + 4 + 1 + 3K) floats per
# Gaussian, K = 16 at SH degree 3), which must stay under 3. Runs one command at a time.
#
# usage: scripts/scale.sh [PLANTS...]        (default: 10 51)
# env:   CINE_SCALE_DIR (default build/scale), CINE_SCALE_FRAMES (simulate's loop length, default 8),
#        CINE_SCALE_SIZE (render size, default 1280x720)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="$root/build/app/cinesplat-cli"
dir="${CINE_SCALE_DIR:-$root/build/scale}"
frames="${CINE_SCALE_FRAMES:-8}"
size="${CINE_SCALE_SIZE:-1280x720}"
plants=("$@")
((${#plants[@]})) || plants=(10 51)
[[ -x "$cli" ]] || { echo "scale: build cinesplat-cli first ($cli)" >&2; exit 1; }
mkdir -p "$dir"

# measure LABEL RAW_BYTES CMD...: one table row; the command's own output goes to $dir/LABEL.log.
measure() {
  local label="$1" raw="$2"
  shift 2
  local log="$dir/$label.log" rc=0
  /usr/bin/time -v "$@" >"$log" 2>&1 || rc=$?
  local wall peak
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$log" |
    awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; printf "%.1f", s }')
  peak=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$log")
  local status="ok"
  if ((rc != 0)); then status="exit $rc: $(grep -m1 -i 'error\|cannot\|over' "$log" | cut -c1-120)"; fi
  awk -v l="$label" -v w="$wall" -v p="$peak" -v r="$raw" -v s="$status" \
    'BEGIN { printf "| %s | %s | %.0f | %.2f | %s |\n", l, w, p / 1024, p * 1024 / r, s }'
}

echo "| command | wall s | peak MiB | peak / raw | result |"
echo "| --- | --- | --- | --- | --- |"
for p in "${plants[@]}"; do
  scene="$dir/plants-$p.ply"
  [[ -f "$scene" ]] || "$cli" -q demo-scene --plants "$p" --sh-degree 3 --out "$scene"
  n=$("$cli" -q info --json "$scene" | sed -n 's/^ *"count": \([0-9]*\),.*/\1/p' | head -1)
  raw=$((n * (3 + 3 + 4 + 1 + 3 * 16) * 4))
  sed -e "s|\"scene\": \"plant.ply\"|\"scene\": \"plants-$p.ply\"|" "$root/assets/plant.cine.json" >"$dir/plants-$p.cine.json"
  echo "| **$p plants: $n Gaussians, SH 3, raw attributes $((raw >> 20)) MiB, PLY $(($(stat -c %s "$scene") >> 20)) MiB** | | | | |"
  measure "info-$p" "$raw" "$cli" -q info "$scene"
  measure "render-cpu-$p" "$raw" "$cli" -q render "$scene" --renderer cpu --size "$size" --out "$dir/render-cpu-$p.png"
  measure "render-gpu-$p" "$raw" "$cli" -q render "$scene" --renderer gpu --size "$size" --out "$dir/render-gpu-$p.png"
  measure "simulate-$p" "$raw" "$cli" -q simulate "$dir/plants-$p.cine.json" --frames "$frames" --out "$dir/plants-$p.traj"
done
