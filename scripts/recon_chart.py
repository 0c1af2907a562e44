#!/usr/bin/python3
"""The lab's reconstruction chart (docs/lab.md, "Reconstruction: held-out PSNR against wall time").

    /usr/bin/python3 scripts/recon_chart.py [--runs out/bench/peer_capture_house23.json ...]
                                            [--json docs/lab/recon.json] [--png docs/lab/recon.png]

Reads what scripts/peer_opensplat_capture.sh wrote (one JSON per capture: our trainer's settings and
OpenSplat's CPU mode, run side by side on the same held-out views), keeps the curves and the verdict
in --json (the data the chart and docs/lab.md quote), and draws held-out PSNR against wall time since
the start, one panel per capture, with the load the runs saw. Separate from scripts/lab_charts.py
(the physics / rendering lab, from `cinesplat-cli lab`).
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--runs", nargs="+", default=[os.path.join(root, "out", "bench", "peer_capture_house23.json"),
                                              os.path.join(root, "out", "bench", "peer_capture_phone.json")])
ap.add_argument("--json", default=os.path.join(root, "docs", "lab", "recon.json"))
ap.add_argument("--png", default=os.path.join(root, "docs", "lab", "recon.png"))
args = ap.parse_args()

runs = [json.load(open(p)) for p in args.runs if os.path.exists(p)]
if not runs:
    raise SystemExit("recon_chart: none of %s exists (run scripts/peer_opensplat_capture.sh)" % args.runs)

kept = []
for r in runs:
    ours = {}
    for label, o in r["ours"].items():
        curve = [{"wall_seconds": round(p["wall_seconds"], 1), "iteration": p["iteration"], "psnr": round(p["psnr"], 3),
                  "ssim": round(p.get("ssim", 0), 4), "gaussians": p["gaussians"]} for p in o["curve"]]
        ours[label] = {k: o[k] for k in ("final_psnr", "final_ssim", "iterations", "gaussians", "loss", "coarse_fraction",
                                         "densify_threshold", "train_end_wall_seconds", "exposure", "ssim_weight",
                                         "sh_degree", "background") if k in o}
        ours[label]["curve"] = curve
    kept.append({k: r[k] for k in ("capture", "downscale", "budget_minutes", "nice", "same_wall_seconds",
                                   "opensplat_eval_background", "load_average_1min", "cores") if k in r}
                | {"opensplat": r["opensplat"], "ours": ours})
os.makedirs(os.path.dirname(args.json), exist_ok=True)
with open(args.json, "w") as f:
    json.dump({"chart": "recon", "made_by": "scripts/peer_opensplat_capture.sh, scripts/recon_chart.py",
               "captures": kept}, f, indent=1)
    f.write("\n")

fig, axes = plt.subplots(1, len(kept), figsize=(6.2 * len(kept), 4.6), squeeze=False)
styles = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1))]
labels = sorted({label for r in kept for label in r["ours"]})  # one colour and line style per setting
for ax, r in zip(axes[0], kept):
    for label, o in r["ours"].items():
        k = labels.index(label)
        xs = [p["wall_seconds"] for p in o["curve"]]
        ys = [p["psnr"] for p in o["curve"]]
        ax.plot(xs, ys, linestyle=styles[k % len(styles)], color="C%d" % k, marker=".", label="cinesplat " + label)
    snaps = r["opensplat"]["snapshots"]
    if snaps:
        ax.plot([s["wall_seconds"] for s in snaps], [s["psnr"] for s in snaps], color="black", marker="s", markersize=4,
                label="OpenSplat CPU (%d of %d steps)" % (snaps[-1]["iteration"], r["opensplat"]["iterations_planned"]))
    ax.axvline(r["same_wall_seconds"], color="0.6", linewidth=0.8)
    la = r["load_average_1min"]
    peer = "" if r["opensplat"].get("run", True) else " (OpenSplat not run)"
    ax.set_title("%s, downscale %d: side by side at nice %d%s\nload average %.1f (%.1f-%.1f) on %d cores" %
                 (r["capture"], r["downscale"], r["nice"], peer, la["mean"], la["min"], la["max"], r["cores"]), fontsize=9)
    ax.set_xlabel("wall time since start (s), loading included")
    ax.set_ylabel("held-out PSNR (dB), every 8th image")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
fig.tight_layout()
fig.savefig(args.png, dpi=110)
print("recon_chart: %s, %s" % (args.json, args.png))
