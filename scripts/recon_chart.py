#!/usr/bin/python3
"""The lab's reconstruction chart (docs/lab.md, "Reconstruction: held-out PSNR against wall time").

    /usr/bin/python3 scripts/recon_chart.py [--runs out/bench/peer_capture_house23.json ...]
                                            [--json docs/lab/recon.json] [--png docs/lab/recon.png]
                                            [--doc docs/lab.md]

Reads what scripts/peer_opensplat_capture.sh wrote (one JSON per capture: our trainer's settings and
OpenSplat's CPU mode, run side by side on the same held-out views), keeps the curves and the verdict
in --json (the data the chart and docs/lab.md quote), and draws held-out PSNR against wall time since
the start, one panel per capture, with the load the runs saw. With --doc, writes the final scores
between that file's markers <!-- lab:recon --> and <!-- /lab:recon --> (as scripts/lab_charts.py does
for its tables), so the numbers in the docs come from the JSON. Separate from scripts/lab_charts.py
(the physics / rendering lab, from `cinesplat-cli lab`).
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from lab_charts import write_tables  # noqa: E402  (scripts/, this file's folder)


def threads_text(r):
    t = r.get("threads")
    return "; threads each: ours %s, OpenSplat %s" % (t["ours"], t["opensplat"]) if t else ""


def recon_table(captures):
    """Each run's end within the budget: OpenSplat's last snapshot, each setting of ours."""
    lines = ["| capture, budget, load | run | steps | ended at | held-out PSNR | SSIM | Gaussians |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in captures:
        la = r["load_average_1min"]
        head = "%s, %.0f min, load %.1f (%.1f-%.1f) on %d cores%s" % (
            r["capture"], r["budget_minutes"], la["mean"], la["min"], la["max"], r["cores"], threads_text(r))
        rows = []
        res = r["opensplat"].get("result")
        if res:
            stopped = " (stopped at the budget)" if r["opensplat"]["stopped_at_limit"] else ""
            rows.append(("OpenSplat CPU%s" % stopped, "%d of %d" % (res["iteration"], r["opensplat"]["iterations_planned"]),
                         res["wall_seconds"], res["psnr"], res["ssim"], ""))
        for label, o in sorted(r["ours"].items(), key=lambda kv: -kv[1]["final_psnr"]):
            rows.append(("cinesplat " + label, "{:,}".format(o["iterations"]), o["train_end_wall_seconds"],
                         o["final_psnr"], o["final_ssim"], "%.1fk" % (o["gaussians"] / 1000)))
        best = max(row[3] for row in rows)
        for i, (run, steps, end, psnr, ssim, gaussians) in enumerate(rows):
            score = "%.2f dB" % psnr
            lines.append("| %s | %s | %s | %.0f s | %s | %.3f | %s |" % (
                head if i == 0 else "", run, steps, end, "**%s**" % score if psnr == best else score, ssim, gaussians))
    return "\n".join(lines)


root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--runs", nargs="+", default=[os.path.join(root, "out", "bench", "peer_capture_house23.json"),
                                              os.path.join(root, "out", "bench", "peer_capture_phone.json")])
ap.add_argument("--json", default=os.path.join(root, "docs", "lab", "recon.json"))
ap.add_argument("--png", default=os.path.join(root, "docs", "lab", "recon.png"))
ap.add_argument("--doc", help="Markdown file whose <!-- lab:recon --> table gets the final scores")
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
                                   "opensplat_eval_background", "load_average_1min", "cores", "threads") if k in r}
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
    ax.set_title("%s, downscale %d: side by side at nice %d%s\nload average %.1f (%.1f-%.1f) on %d cores%s" %
                 (r["capture"], r["downscale"], r["nice"], peer, la["mean"], la["min"], la["max"], r["cores"],
                  threads_text(r)), fontsize=9)
    ax.set_xlabel("wall time since start (s), loading included")
    ax.set_ylabel("held-out PSNR (dB), every 8th image")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
fig.tight_layout()
fig.savefig(args.png, dpi=110)


if args.doc:
    write_tables(args.doc, {"recon": recon_table(kept)})
print("recon_chart: %s, %s%s" % (args.json, args.png, ", the table in " + args.doc if args.doc else ""))
