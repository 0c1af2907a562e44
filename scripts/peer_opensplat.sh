#!/usr/bin/env bash
# Peer comparison: OpenSplat (github.com/pierotofy/OpenSplat) in CPU mode on the same lego views,
# resolution, hold-out split and initial point count as bench_long_recon; scored by our own
# `cinesplat-cli eval` on the held-out views. OpenSplat is fetched and built OUTSIDE the repository
# (default /tmp/opensplat) by scripts/opensplat_build.sh; none of its code is committed here.
# COLMAP captures (house23, the phone-style capture): scripts/peer_opensplat_capture.sh.
#   scripts/peer_opensplat.sh [--size 200] [--iterations 600] [--points 10000] [--work /tmp/opensplat]
#                             [--opensplat-args "..."] [--no-ours]
# OpenSplat trains at full size throughout, with its 30k-iteration schedule scaled to --iterations
# as our trainer scales 3DGS's (refine from N/20 every 100 steps, SH degree every N/30, opacity reset
# every max(1000, N/10)); --opensplat-args replaces these flags. Then, in the same run, our trainer
# (bench_long_recon) trains for the same wall time on the same views, and both are printed side by side.
# OPENSPLAT_GIT, NANOFLANN_GIT, CXXOPTS_GIT override where sources are cloned from (e.g. local mirrors).
# Prints OpenSplat's iterations/s and held-out PSNR; writes out/bench/peer_opensplat.json.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
size=200 iterations=600 points=10000 work=/tmp/opensplat extra="" ours=1
while (($#)); do
  case "$1" in
    --size) size="$2"; shift 2 ;;
    --iterations) iterations="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --opensplat-args) extra="$2"; shift 2 ;;
    --no-ours) ours=0; shift ;;
    *) echo "peer_opensplat: unknown option $1" >&2; exit 2 ;;
  esac
done
lego="$root/../shared/data/nerf_synthetic/lego"
[[ -f "$lego/transforms_train.json" ]] || { echo "peer_opensplat: $lego absent" >&2; exit 1; }
downscale=$((800 / size))

# 1-2. Dependencies, sources and the CPU build (scripts/opensplat_build.sh).
"$root/scripts/opensplat_build.sh" "$work"
# shellcheck source=scripts/opensplat_background.sh
source "$root/scripts/opensplat_background.sh"

# 3. The same training views (every 8th of the given views held out), as a nerfstudio project with
#    images already downscaled and composited on white, and the same random initial points.
project="$work/lego_${size}"
python3 - "$lego" "$project" "$downscale" "$points" <<'PY'
import json, math, os, random, sys, subprocess
lego, out, down, npts = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
os.makedirs(os.path.join(out, "images"), exist_ok=True)
meta = json.load(open(os.path.join(lego, "transforms_train.json")))
frames = []
for i, f in enumerate(meta["frames"]):
    if i % 8 == 0:
        continue  # held out, as reconstruct --holdout 8 and bench_long_recon do
    src = os.path.join(lego, f["file_path"].lstrip("./") + ".png")
    name = os.path.basename(src)
    dst = os.path.join(out, "images", name)
    w = 800 // down
    if not os.path.exists(dst):  # composite on white, then area (box) downscale, with ffmpeg
        subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-i", src, "-filter_complex",
                        "color=white:s=800x800[bg];[bg][0:v]overlay=format=auto:shortest=1,scale=%d:%d:flags=area" % (w, w),
                        "-frames:v", "1", dst], check=True)
    fl = 0.5 * w / math.tan(0.5 * meta["camera_angle_x"])
    frames.append({"file_path": "images/" + name, "w": w, "h": w, "fl_x": fl, "fl_y": fl, "cx": w / 2, "cy": w / 2,
                   "transform_matrix": f["transform_matrix"]})
random.seed(1)
with open(os.path.join(out, "points.ply"), "w") as p:
    p.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n" % npts)
    for _ in range(npts):
        p.write("%f %f %f %d %d %d\n" % tuple([random.uniform(-1.3, 1.3) for _ in range(3)] +
                                            [random.randint(0, 255) for _ in range(3)]))
json.dump({"camera_model": "OPENCV", "frames": frames, "ply_file_path": "points.ply"},
          open(os.path.join(out, "transforms.json"), "w"), indent=1)
PY

# 4. Train on the CPU, timed; then score with our eval on the held-out views.
if [[ -z "$extra" ]]; then
  refine=100
  reset=$(( (iterations / 10 > 1000 ? iterations / 10 : 1000) / refine ))
  extra="--num-downscales 0 --warmup-length $((iterations / 20)) --refine-every $refine --reset-alpha-every $reset
         --sh-degree-interval $((iterations / 30 > 1 ? iterations / 30 : 1)) --stop-screen-size-at $((iterations / 2))"
fi
echo "OpenSplat: $iterations iterations, $extra"
rm -f "$work/opensplat_${size}.ply"  # never score a stale result
start=$(date +%s.%N)
"$work/build/opensplat" "$project" --cpu --keep-crs -n "$iterations" $extra -o "$work/opensplat_${size}.ply" \
  | tee "$work/opensplat_${size}.log" | grep -E "Step [0-9]+0{2}:" || true
end=$(date +%s.%N)
secs=$(python3 -c "print($end - $start)")
[[ -f "$work/opensplat_${size}.ply" ]] || { echo "peer_opensplat: OpenSplat wrote no PLY (see $work/opensplat_${size}.log)" >&2; exit 1; }
mkdir -p "$root/out/bench"
"$root/build/app/cinesplat-cli" eval "$work/opensplat_${size}.ply" "$lego" --split train --holdout 8 \
  --background "$OPENSPLAT_BACKGROUND" \
  --downscale "$downscale" --output "$root/out/bench/peer_opensplat.json" | tail -1
python3 - "$root/out/bench/peer_opensplat.json" "$secs" "$iterations" <<'PY'
import json, sys
p, secs, its = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
j = json.load(open(p))
j.update({"peer": "OpenSplat CPU", "wall_seconds": secs, "iterations": its, "iterations_per_second": its / secs})
json.dump(j, open(p, "w"), indent=2)
print("OpenSplat CPU: %d iterations in %.1f s (%.2f it/s), held-out PSNR %.2f dB, SSIM %.4f" %
      (its, secs, its / secs, j["mean_psnr"], j["mean_ssim"]))
PY

# 5. Ours for the same wall time (its schedule sized to that time), same views and initial count.
((ours)) || exit 0
minutes=$(python3 -c "print($secs / 60)")
"$root/build/bench/bench_long_recon" --size "$size" --minutes "$minutes" --init-points "$points" \
  --eval-every "$(python3 -c "print(max(10, $secs / 6))")" --json "$root/out/bench/peer_ours.json" | tail -4
python3 - "$root/out/bench/peer_opensplat.json" "$root/out/bench/peer_ours.json" <<'PY'
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print("same data, %s px, same wall time %.0f s:" % (b["width"], a["wall_seconds"]))
print("  OpenSplat CPU  %6d iterations  %6.2f it/s  held-out PSNR %.2f dB  SSIM %.4f" %
      (a["iterations"], a["iterations_per_second"], a["mean_psnr"], a["mean_ssim"]))
print("  cinesplat      %6d iterations  %6.2f it/s  held-out PSNR %.2f dB  SSIM %.4f" %
      (b["iterations"], b["iterations_per_second"], b["final_psnr"], b["final_ssim"]))
PY
