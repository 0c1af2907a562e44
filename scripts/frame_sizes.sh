#!/usr/bin/env bash
# Sizes of the loop exported one splat file per frame (simulate --frames-dir DIR --frame-format F)
# for a project (default: the demo plant), in each format: the table in docs/formats.md.
# usage: scripts/frame_sizes.sh [PROJECT] [SCRATCH_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="$root/build/app/cinesplat-cli"
project="${1:-$root/assets/plant.cine.json}"
tmp="${2:-$root/build/frame-sizes}"
rm -rf "$tmp" && mkdir -p "$tmp"
echo "| format | frames | bytes per frame (mean) | whole loop | vs PLY | simulate + write, CPU s |"
echo "| --- | --- | --- | --- | --- | --- |"
ply_mean=0
for fmt in ply spz splat; do
  # CPU seconds (user + system), not wall time: the latter depends on what else the machine runs.
  /usr/bin/time -f "%U %S" -o "$tmp/$fmt.time" "$cli" -q simulate "$project" --frames-dir "$tmp/$fmt" \
    --frame-format "$fmt" >"$tmp/$fmt.log" 2>&1 || { cat "$tmp/$fmt.log"; exit 1; }
  secs=$(awk '{ print $1 + $2 }' "$tmp/$fmt.time")
  files=("$tmp/$fmt"/frame_*."$fmt")
  total=$(cat "${files[@]}" | wc -c)
  mean=$((total / ${#files[@]}))
  ((ply_mean)) || ply_mean=$mean
  awk -v f="$fmt" -v n="${#files[@]}" -v m="$mean" -v t="$total" -v p="$ply_mean" -v s="$secs" \
    'BEGIN { printf "| %s | %d | %d (%.2f MiB) | %.1f MiB | %.2f | %.1f |\n", f, n, m, m / 1048576, t / 1048576, m / p, s }'
done
