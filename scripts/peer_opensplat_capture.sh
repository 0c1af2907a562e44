#!/usr/bin/env bash
# Peer comparison on a COLMAP capture: OpenSplat's CPU mode and our trainer (one or more settings)
# run SIDE BY SIDE, started together at the same niceness, so that on a shared machine all of them see
# the same load, for the same wall time; every 8th image (in images.bin order, as our --holdout 8) is
# held out from both and both are scored by our own `cinesplat-cli eval` on those views.
#   scripts/peer_opensplat_capture.sh DATASET --name house23 [--downscale 4] [--minutes 5]
#       [--opensplat-iterations 600] [--nice 0] [--work /tmp/opensplat] [--eval-every 30]
#       [--ours "LABEL=bench_long_recon args" ...]    (default: one run, "default=")  [--no-opensplat]
# OpenSplat: built by scripts/opensplat_build.sh (outside the repository); it gets a copy of the
# model whose images.bin lists the training images only (cameras.bin and points3D.bin as given: the
# same sparse points both start from), the original images through --colmap-image-path, its own
# --downscale-factor (INTER_AREA, then its own undistortion), --keep-crs so that its PLY is in the
# capture's frame, and its 30k-step schedule scaled to --opensplat-iterations as scripts/peer_opensplat.sh
# does; it saves a snapshot every tenth of them. Ours: bench_long_recon --timed 1 (the
# reconstruct --time schedule) with the same downscale, held-out PSNR every --eval-every seconds.
# "The same wall time": OpenSplat's result is its last snapshot written no later (since its start)
# than the limit: the first of ours to end training (since its start, loading included), or the
# budget (--minutes) if ours ended sooner by its own schedule (reconstruct --time also ends at a
# number of passes over the photos): both are given the budget, and a run that ends sooner on its
# own, as OpenSplat does after its steps, is scored at its end. If OpenSplat is still running at the
# limit, it is stopped and the step it reached is reported. The load average is sampled every 10 s.
# --no-opensplat runs our settings alone (same layout; OpenSplat's part of the JSON is empty).
# Writes out/bench/peer_capture_NAME.json (every curve, the load, the verdict) and prints a table.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dataset="" name="" downscale=4 minutes=5 osits=600 niceness=0 work=/tmp/opensplat eval_every=30
ours=() with_opensplat=1
while (($#)); do
  case "$1" in
    --name) name="$2"; shift 2 ;;
    --downscale) downscale="$2"; shift 2 ;;
    --minutes) minutes="$2"; shift 2 ;;
    --opensplat-iterations) osits="$2"; shift 2 ;;
    --nice) niceness="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --eval-every) eval_every="$2"; shift 2 ;;
    --ours) ours+=("$2"); shift 2 ;;
    --no-opensplat) with_opensplat=0; shift ;;
    -*) echo "peer_opensplat_capture: unknown option $1" >&2; exit 2 ;;
    *) dataset="$1"; shift ;;
  esac
done
[[ -n "$dataset" && -n "$name" ]] || { echo "usage: peer_opensplat_capture.sh DATASET --name NAME [options]" >&2; exit 2; }
dataset="$(cd "$dataset" && pwd)"
model="$dataset/sparse/0"; [[ -f "$model/images.bin" ]] || model="$dataset/sparse"
[[ -f "$model/images.bin" ]] || { echo "peer_opensplat_capture: no binary COLMAP model under $dataset/sparse" >&2; exit 1; }
((${#ours[@]})) || ours=("default=")
cli="$root/build/app/cinesplat-cli" bench="$root/build/bench/bench_long_recon"
[[ -x "$cli" && -x "$bench" ]] || { echo "peer_opensplat_capture: build cinesplat-cli and bench_long_recon first" >&2; exit 1; }
((with_opensplat)) && "$root/scripts/opensplat_build.sh" "$work"
# shellcheck source=scripts/opensplat_background.sh
source "$root/scripts/opensplat_background.sh"

# 1. OpenSplat's project: the training images only.
run="$work/$name"
rm -rf "$run"; mkdir -p "$run/sparse/0" "$run/snap"
cp "$model/cameras.bin" "$model/points3D.bin" "$run/sparse/0/"
python3 - "$model/images.bin" "$run/sparse/0/images.bin" <<'PY'
import struct, sys
src, dst = sys.argv[1], sys.argv[2]
data = open(src, "rb").read()
n = struct.unpack_from("<Q", data, 0)[0]
pos, records = 8, []
for i in range(n):
    start = pos
    pos += 4 + 8 * 7 + 4
    end = data.index(b"\0", pos)
    name = data[pos:end].decode()
    pos = end + 1
    npts = struct.unpack_from("<Q", data, pos)[0]
    pos += 8 + npts * 24
    records.append((name, data[start:pos]))
train = [r for i, r in enumerate(records) if i % 8 != 0]  # every 8th held out, as --holdout 8
open(dst, "wb").write(struct.pack("<Q", len(train)) + b"".join(r[1] for r in train))
print("peer_opensplat_capture: %d images, %d train, held out: %s" %
      (n, len(train), " ".join(r[0] for i, r in enumerate(records) if i % 8 == 0)))
PY
refine=100
reset=$(( (osits / 10 > 1000 ? osits / 10 : 1000) / refine ))
save=$(( osits / 10 > 1 ? osits / 10 : 1 ))
osargs=(--cpu --keep-crs -d "$downscale" -n "$osits" --num-downscales 0 --warmup-length $((osits / 20))
        --refine-every $refine --reset-alpha-every $reset --sh-degree-interval $((osits / 30 > 1 ? osits / 30 : 1))
        --stop-screen-size-at $((osits / 2)) --save-every "$save" --colmap-image-path "$dataset/images")

# 2. Everyone at once, same niceness.
out="$root/out/bench/peer_capture_$name"
mkdir -p "$out"; rm -f "$out"/*.json
load_log="$out/load.txt"; : > "$load_log"
( while true; do echo "$(date +%s.%N) $(cut -d' ' -f1-3 /proc/loadavg)" >> "$load_log"; sleep 10; done ) &
sampler=$!
t0=$(date +%s.%N)
ospid=""
if ((with_opensplat)); then
  nice -n "$niceness" "$work/build/opensplat" "$run" "${osargs[@]}" -o "$run/snap/os.ply" > "$run/opensplat.log" 2>&1 &
  ospid=$!
fi
pids=()
for spec in "${ours[@]}"; do
  label="${spec%%=*}" args="${spec#*=}"
  # shellcheck disable=SC2086
  nice -n "$niceness" "$bench" --dataset "$dataset" --downscale "$downscale" --minutes "$minutes" --timed 1 \
    --eval-every "$eval_every" --json "$out/ours_$label.json" $args > "$out/ours_$label.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || { echo "peer_opensplat_capture: one of our runs failed (see $out)" >&2; }; done
# The same wall time: our first run's end of training, since the start, or the budget if that is later.
limit=$(python3 - "$out" "$minutes" <<'PY'
import glob, json, sys
print(max(60.0 * float(sys.argv[2]), min(json.load(open(p))["train_end_wall_seconds"] for p in glob.glob(sys.argv[1] + "/ours_*.json"))))
PY
)
while [[ -n "$ospid" ]] && kill -0 "$ospid" 2>/dev/null && python3 -c "import sys,time; sys.exit(0 if time.time() - $t0 < $limit else 1)"; do sleep 1; done
os_stopped=0
if [[ -n "$ospid" ]]; then
  if kill -0 "$ospid" 2>/dev/null; then kill "$ospid"; os_stopped=1; fi
  wait "$ospid" 2>/dev/null || true
fi
kill "$sampler" 2>/dev/null || true

# 3. Score OpenSplat's snapshots written within the limit, and write the verdict. Each is rendered on
#    the background it trained on (its PLY does not record it;
#    scripts/opensplat_background.sh), as ours are on theirs.
for ply in "$run"/snap/os*.ply; do
  [[ -f "$ply" ]] || continue
  "$cli" eval "$ply" "$dataset" --holdout 8 --downscale "$downscale" --background "$OPENSPLAT_BACKGROUND" \
    --output "${ply%.ply}.eval.json" > /dev/null
done
python3 - "$out" "$run" "$t0" "$limit" "$os_stopped" "$osits" "$name" "$dataset" "$downscale" "$minutes" "$niceness" "$with_opensplat" <<'PY'
import glob, json, os, re, sys
out, run, t0, limit, stopped, osits, name, dataset, down, minutes, niceness, with_os = sys.argv[1:]
t0, limit, osits = float(t0), float(limit), int(osits)
snaps = []
for p in glob.glob(run + "/snap/os*.eval.json"):
    ply = p.replace(".eval.json", ".ply")
    m = re.search(r"_(\d+)\.ply$", ply)
    step = int(m.group(1)) if m else osits
    t = os.path.getmtime(ply) - t0
    e = json.load(open(p))
    snaps.append({"iteration": step, "wall_seconds": t, "psnr": e["mean_psnr"], "ssim": e["mean_ssim"]})
snaps.sort(key=lambda s: s["iteration"])
within = [s for s in snaps if s["wall_seconds"] <= limit + 1.0]
load = [float(l.split()[1]) for l in open(out + "/load.txt") if l.strip()]
ours = {}
for p in sorted(glob.glob(out + "/ours_*.json")):
    j = json.load(open(p))
    ours[os.path.basename(p)[5:-5]] = j
res = {"capture": name, "dataset": dataset, "downscale": int(down), "budget_minutes": float(minutes), "nice": int(niceness),
       "same_wall_seconds": limit, "opensplat_eval_background": os.environ.get("OPENSPLAT_BACKGROUND", ""), "load_average_1min": {"mean": sum(load) / max(1, len(load)), "min": min(load, default=0),
       "max": max(load, default=0), "samples": len(load)}, "cores": os.cpu_count(),
       # What each run was allowed (unset: every core): ours read CINE_THREADS, OpenSplat's libtorch OMP_NUM_THREADS.
       "threads": {"ours": os.environ.get("CINE_THREADS", "all"), "opensplat": os.environ.get("OMP_NUM_THREADS", "all")},
       "opensplat": {"run": with_os == "1", "iterations_planned": osits, "stopped_at_limit": stopped == "1", "snapshots": snaps,
                     "result": within[-1] if within else None},
       "ours": {k: {"final_psnr": v["final_psnr"], "final_ssim": v["final_ssim"], "iterations": v["iterations"],
                    "gaussians": v["gaussians"], "load_seconds": v["load_seconds"],
                    "train_end_wall_seconds": v["train_end_wall_seconds"], "loss": v["loss"],
                    "max_iterations": v.get("max_iterations", 0), "prune_opacity": v.get("prune_opacity", 0.005),
                    "opacity_reset": v.get("opacity_reset", 0.01),
                    "coarse_fraction": v["coarse_fraction"], "densify_threshold": v["densify_threshold"],
                    "exposure": v.get("exposure", False), "ssim_weight": v.get("ssim_weight", 0.2),
                    "sh_degree": v.get("sh_degree", 3), "background": v.get("background"),
                    "curve": v["curve"]} for k, v in ours.items()}}
json.dump(res, open(out + ".json", "w"), indent=1)
print("%s: %s, downscale %s, side by side at nice %s for %.0f s of wall time; load average %.1f (%.1f-%.1f) on %d cores" %
      (name, dataset, down, niceness, limit, res["load_average_1min"]["mean"], res["load_average_1min"]["min"],
       res["load_average_1min"]["max"], os.cpu_count()))
r = res["opensplat"]["result"]
if with_os == "1": print("  %-24s %6s iterations  held-out PSNR %s  SSIM %s%s" % ("OpenSplat CPU", r["iteration"] if r else "-",
      "%.2f dB" % r["psnr"] if r else "-", "%.4f" % r["ssim"] if r else "-",
      " (stopped at the limit)" if stopped == "1" else ""))
for k, v in res["ours"].items():
    print("  %-24s %6d iterations  held-out PSNR %.2f dB  SSIM %.4f  %d Gaussians" %
          ("cinesplat " + k, v["iterations"], v["final_psnr"], v["final_ssim"], v["gaussians"]))
PY
