#!/usr/bin/env bash
# Long runs with flat memory (issue 13, "Bounded resources"; docs/reliability.md quotes the table):
#   sim     a forward simulation of the plant, FRAMES frames (default 100000; build/bench/soak_simulate),
#           every 10th frame posed
#   recon   a reconstruction of lego at 50x50, ITERATIONS iterations (default 10000; cinesplat-cli
#           reconstruct, at most 5000 Gaussians)
#   editor  a scripted editor session on the plant under Xvfb for DURATION (default 30m): open, edit,
#           preview, orbit and play, export, undo, repeat (the script's `repeat` / `mark` commands)
#   all     the three at once (each is mostly single-threaded)
#   quick   the three at once, seconds each: a check that the harness works
#   table   only the table, from the logs an earlier (or a stopped) run left in OUT
# Each run's VmRSS (/proc/PID/status) is sampled every few seconds; the editor prints the median
# frame time of each pass's playback block (`mark play`). The table: RSS at 10% (after loading),
# 50% and 100% of the run, the peak, the least-squares slope of RSS over the second half (MiB per
# hour; the reconstruction grows its Gaussians in the first half by design), and for the editor
# the median frame time of the first and the last tenth of the passes.
#   scripts/soak.sh MODE [--build DIR] [--out DIR] [--frames N] [--iterations N] [--duration 30m]
# Runs at nice 10 (the machine is shared). Writes OUT/soak.md (the table) and the logs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-}"
[[ "$mode" =~ ^(sim|recon|editor|all|quick|table)$ ]] || { sed -n 2,15p "$0"; exit 2; }
shift
build="$root/build" out="$root/build/soak" frames=100000 iterations=10000 duration=30m every=5
while (($#)); do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --iterations) iterations="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    *) echo "soak.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ "$mode" == quick ]]; then frames=3000 iterations=300 duration=20s every=1; fi
cli="$build/app/cinesplat-cli" editor="$build/app/cinesplat" sim="$build/bench/soak_simulate"
lego="$root/../shared/data/nerf_synthetic/lego"
mkdir -p "$out"
[[ "$mode" == table ]] || rm -f "$out"/*.rss "$out"/*.log "$out"/soak.md

# sample PID FILE: "seconds rss_kib" lines every $every s while PID lives.
sample() {
  local pid="$1" file="$2" t0 rss
  t0=$(date +%s.%N)
  while rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null) && [[ -n "$rss" ]]; do
    echo "$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}') $rss" >> "$file"
    sleep "$every"
  done
}
# descendant PID NAME: the first process below PID whose command is NAME (xvfb-run starts the editor).
descendant() {
  local child found
  for child in $(ps -o pid= --ppid "$1"); do
    [[ "$(cat "/proc/$child/comm" 2>/dev/null)" == "$2" ]] && { echo "$child"; return; }
    found=$(descendant "$child" "$2") && [[ -n "$found" ]] && { echo "$found"; return; }
  done
  return 1
}

run_sim() {
  [[ -x "$sim" ]] || { echo "soak.sh: $sim is missing: cmake --build build --target soak_simulate" >&2; return 1; }
  nice -n 10 "$sim" "$root/assets/plant.cine.json" "$frames" --every $((frames / 10)) --pose-every 10 \
    > "$out/sim.log" 2>&1 &
  local pid=$!
  sample "$pid" "$out/sim.rss"
  wait "$pid"
}

run_recon() {
  [[ -f "$lego/transforms_train.json" ]] || { echo "soak.sh: $lego is absent (the shared real data)" >&2; return 1; }
  nice -n 10 "$cli" reconstruct "$lego" --out "$out/recon.ply" --iterations "$iterations" --downscale 16 \
    --init-points 1000 --max-gaussians 5000 --progress-every $((iterations / 10)) > "$out/recon.log" 2>&1 &
  local pid=$!
  sample "$pid" "$out/recon.rss"
  wait "$pid"
}

run_editor() {
  command -v xvfb-run > /dev/null || { echo "soak.sh: xvfb-run is missing" >&2; return 1; }
  local dir="$out/editor"
  rm -rf "$dir" && mkdir -p "$dir"
  # The plant at a small export size, so a pass's export costs a few seconds on llvmpipe.
  python3 - "$root/assets/plant.cine.json" "$dir/plant.cine.json" << 'EOF'
import json, sys
p = json.load(open(sys.argv[1]))
p["scene"] = "plant.ply"
p["export"].update({"path": "plant.mp4", "width": 240, "height": 240})
json.dump(p, open(sys.argv[2], "w"), indent=2)
EOF
  ln -s "$root/assets/plant.ply" "$dir/plant.ply"
  cat > "$dir/soak.txt" << EOF
# One pass: open, edit, preview, orbit and play (the frame-time block), export, undo.
repeat $duration
open $dir/plant.cine.json
wait-preview
set /physics/C_k 0.7
wait-preview
add-field spiral tangential=1.5
wait-preview
drag 640 400 700 420
mark work
play
wait 96
pause
mark play
export
undo
undo
wait-preview
end
quit!
EOF
  nice -n 10 xvfb-run -a -s "-screen 0 1280x800x24" "$editor" "$dir/plant.cine.json" --script "$dir/soak.txt" \
    --no-recover --stats > "$out/editor.log" 2>&1 &
  local pid=$! editor_pid=""
  for _ in $(seq 100); do editor_pid=$(descendant "$pid" cinesplat) && break; sleep 0.1; done
  [[ -n "$editor_pid" ]] && sample "$editor_pid" "$out/editor.rss"
  wait "$pid"
}

status=0
case "$mode" in
  sim) run_sim || status=1 ;;
  recon) run_recon || status=1 ;;
  editor) run_editor || status=1 ;;
  table) ;;
  all | quick)
    run_sim & p1=$!
    run_recon & p2=$!
    run_editor & p3=$!
    for p in $p1 $p2 $p3; do wait "$p" || status=1; done ;;
esac

python3 - "$out" "$mode" "$frames" "$iterations" "$duration" << 'EOF' | tee "$out/soak.md"
import os, re, statistics, sys
out, mode, frames, iterations, duration = sys.argv[1:]
def rss(name):
    path = os.path.join(out, name + ".rss")
    if not os.path.exists(path): return []
    return [tuple(map(float, l.split())) for l in open(path) if len(l.split()) == 2]
def at(samples, frac):  # the sample nearest to frac of the run
    t = frac * samples[-1][0]
    return min(samples, key=lambda s: abs(s[0] - t))[1]
def slope(samples):  # MiB per hour, least squares over the second half
    half = [s for s in samples if s[0] >= samples[-1][0] / 2]
    if len(half) < 3: return float("nan")
    mt = statistics.fmean(s[0] for s in half); mr = statistics.fmean(s[1] for s in half)
    var = sum((s[0] - mt) ** 2 for s in half)
    return sum((s[0] - mt) * (s[1] - mr) for s in half) / var * 3600 / 1024 if var else float("nan")
mib = lambda kib: "%.0f" % (kib / 1024)
frame_ms = "|"
log = os.path.join(out, "editor.log")
if os.path.exists(log):
    marks = [float(m) for m in re.findall(r"mark play: .*median frame ([0-9.]+) ms", open(log).read())]
    if marks:
        tenth = max(1, len(marks) // 10)
        frame_ms = "%.1f / %.1f ms (%d passes) |" % (statistics.median(marks[:tenth]), statistics.median(marks[-tenth:]), len(marks))
def reached(name, pattern):  # the last progress count a log shows (a stopped run: how far it got)
    path = os.path.join(out, name + ".log")
    found = re.findall(pattern, open(path).read()) if os.path.exists(path) else []
    return found[-1] if found else "0"
runs = {"sim": "forward simulation, plant: %s of %s frames" % (reached("sim", r"frame (\d+),"), frames),
        "recon": "reconstruction, lego 50x50: %s of %s iterations" % (reached("recon", r"iteration (\d+)/"), iterations),
        "editor": "editor script, plant, %s" % duration}
print("| run | wall time | RSS 10% / 50% / end (MiB) | peak (MiB) | slope, 2nd half (MiB/h) | frame time, first / last tenth |")
print("| --- | --- | --- | --- | --- | --- |")
for name, what in runs.items():
    s = rss(name)
    if len(s) < 2: continue
    print("| %s | %.0f s | %s / %s / %s | %s | %+.1f | %s" % (what, s[-1][0], mib(at(s, .1)), mib(at(s, .5)), mib(s[-1][1]),
          mib(max(r for _, r in s)), slope(s), frame_ms if name == "editor" else "|"))
EOF
exit "$status"
