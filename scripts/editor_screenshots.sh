#!/usr/bin/env bash
# Regenerates the editor screenshots in docs/images/ (docs/editor.md shows them) by scripted
# sessions under Xvfb on the demo plant project, and prints the preview timings of the session
# (the numbers docs/editor.md quotes). Needs a built editor (scripts/setup.sh) and xvfb-run.
#   scripts/editor_screenshots.sh [--stats] [BUILD_DIR]
# --stats: only the timing session (no screenshots), for a quick re-measurement.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
stats_only=0
if [[ "${1:-}" == "--stats" ]]; then stats_only=1; shift; fi
build="${1:-$root/build}"
editor="$build/app/cinesplat"
out="$root/docs/images"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
cp "$root/assets/plant.cine.json" "$tmp/plant.cine.json"
ln -s "$root/assets/plant.ply" "$tmp/plant.ply"
run() {  # run SCRIPT_TEXT: one scripted session on the plant project, with timings
  printf '%s\n' "$1" > "$tmp/script.txt"
  xvfb-run -a -s "-screen 0 1280x800x24" "$editor" "$tmp/plant.cine.json" --script "$tmp/script.txt" --stats
}

screenshots() {
# The window on opening: parameters, viewport with the wind arrow and the pot's anchor box, timeline.
run "wait-preview
frame 18
screenshot $out/editor-window.png
quit!"

# A spiral field added from the menu (at the editor's own strength, cine/physics/force_scale.h) and
# selected: its panel, region sphere and axis handles; then a stiffer C_k and a finer cluster voxel
# (the count updates), measured.
run "wait-preview
add-field spiral tangential=1.5
drag-handle field 1 region_center 50 -60
wait-preview
set /physics/C_k 0.6
wait-preview
set /physics/C_k 0.7
wait-preview
frame 18
screenshot $out/editor-spiral.png
set /clustering/voxel_size 0.03
wait-preview
play
wait 60
quit!"

# The box anchor selected: its handles and panel.
run "wait-preview
select anchor 0
frame 0
screenshot $out/editor-anchor.png
quit!"

# View modes: the SuperGaussian clusters (key 2), a colour each, with the legend.
run "wait-preview
frame 18
key 2
screenshot $out/editor-clusters.png
quit!"

# Painted arrows: three painted on the leaves, one re-aimed by its head (selected: its panel), in
# the force-arrow view (key 7): the painted field's fit on a grid, what the simulation samples.
run "wait-preview
frame 18
tool arrows
drag 600 230 700 200
drag 660 300 740 330
drag 560 280 520 240
tool none
drag-arrow 2 head 0 -40
wait-preview
key 7
wait 3
screenshot $out/editor-arrows.png
quit!"

# An arrow dragged with Z held to the plant's up axis, then a stroke of arrows 30 px apart along
# the leaves (the stroke sub-tool on: its spacing slider); the Z arrow selected and lengthened (=).
run "wait-preview
frame 18
tool arrows
drag 660 300 700 360 left z
tool stroke
spacing 30
drag 540 265 740 265
drag-arrow 0 tail 0 0
key =
wait-preview
screenshot $out/editor-stroke.png
quit!"

# The freeze brush from the keyboard and mouse: B turns it on, ] grows it twice (24 -> 37.5 px),
# a left drag freezes the leaves under it, an Alt drag erases a band through them; the frozen
# Gaussians show as blue dots, the brush circle at the mouse.
run "wait-preview
frame 0
key b
key ]
key ]
drag 520 230 760 250
drag 520 285 760 300
brush-stroke 540 265 740 272 24 erase
wait-preview
screenshot $out/editor-brush.png
quit!"

# The Export dialog (Ctrl+E) with a slow orbit chosen for the camera.
run "wait-preview
frame 18
set /export/camera/mode \"orbit\"
key ctrl+e
wait 3
screenshot $out/editor-export.png
quit!"

# The Open-dataset panel, opened from the File menu by two clicks (File, then its item).
run "wait-preview
frame 18
click 25 9
wait 2
click 60 68
wait 3
screenshot $out/editor-dataset.png
quit!"

# The in-window file picker (Ctrl+O).
run "wait-preview
key ctrl+o
wait 3
screenshot $out/editor-open.png
quit!"

# Quitting with unsaved changes asks.
run "wait-preview
set /physics/C_zeta 0.02
wait-preview
quit
wait 3
screenshot $out/editor-quit.png
quit!"
}
if (( ! stats_only )); then screenshots; fi

# Timings: five parameter changes on a playing, fully rendered loop (each waits for its loop and
# a full pass of playback), then playback from memory. Medians of the --stats lines.
timing="wait-preview
play
wait 80"
for ck in 0.012 0.014 0.016 0.018 0.02; do
  timing="$timing
set /physics/C_k $ck
wait-preview
wait 80"
done
# Rebuilds (cluster voxel size) and an MLP fit of painted arrows: longer previews, during which
# the old loop plays on (the 'while a preview computed' line).
timing="$timing
set /clustering/voxel_size 0.03
wait-preview
wait 40
set /clustering/voxel_size 0.025
wait-preview
wait 40
tool arrows
drag 600 230 700 200
drag 660 300 740 330
tool none
wait-preview
set /fields/1/fit \"mlp\"
wait-preview
wait 40"

run "$timing
quit!" | tee "$tmp/timing.log" | grep stats || true
# The medians over the five C_k changes (the first five updates; the rebuilds and arrows come
# after): to the draft's first frame (the periodic loop's first look, ui/loop_preview.h), and to
# the finished loop's, which replaces it at the same frame.
for what in draft loop; do
  awk -v w="$what" '$0 ~ ("-> first frame of its " w " ") && /update/ {print $11}' "$tmp/timing.log" | head -5 | sort -n |
    awk -v w="$what" '{v[NR]=$1} END {if (NR) printf "editor_screenshots: C_k change -> first frame of %s, median of %d: %.3f s (%.3f-%.3f s)\n", (w=="draft"?"the new loop (its draft)":"the finished periodic loop"), NR, v[int((NR+1)/2)], v[1], v[NR]}'
done
grep -E "stats: (playback|while)" "$tmp/timing.log" | sed 's/^cinesplat: stats:/editor_screenshots:/'
echo "editor_screenshots: load average $(cut -d' ' -f1-3 /proc/loadavg) (after the timing session)"
if (( ! stats_only )); then echo "editor_screenshots: wrote $(ls "$out"/editor-*.png | wc -l) screenshots to $out"; fi
