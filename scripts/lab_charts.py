#!/usr/bin/python3
"""Charts and tables of the lab (docs/lab.md) from the JSON that `cinesplat-cli lab` writes.

    /usr/bin/python3 scripts/lab_charts.py --json DIR/lab.json --out DIR [--doc docs/lab.md]

Draws one PNG per chart into --out (matplotlib, Debian's python3-matplotlib). With --doc, rewrites
the tables of that Markdown file between its markers <!-- lab:NAME --> and <!-- /lab:NAME -->, so the
numbers in the docs always come from the JSON. Every chart states the machine and the load it ran at.
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUP_COLOURS = {
    "default": "black", "resolution": "tab:blue", "substeps": "tab:green", "integrator": "tab:red",
    "force_sampling": "tab:purple", "posing": "tab:orange", "graph": "tab:brown",
    "grid": "tab:cyan", "adaptive": "tab:pink", "auto": "magenta",
}
SCENE_COLOURS = ["tab:green", "tab:blue", "tab:red", "tab:purple", "tab:orange"]
STATE_COLOURS = {"stable": "#4daf4a", "inaccurate": "#ff9f1c", "diverged": "#e41a1c"}


def machine_line(lab):
    m = lab["machine"]
    start = ", ".join(f"{x:.1f}" for x in m["load_average_start"])
    end = ", ".join(f"{x:.1f}" for x in m.get("load_average_end", m["load_average_start"]))
    return (f"{m['cpu_model']}, nproc {m['nproc']}; load average (1/5/15 min) {start} at start, {end} at end; "
            f"{lab['mode']} mode, {lab['started_utc']}")


def footer(fig, lab, extra=""):
    text = machine_line(lab) + (f"\n{extra}" if extra else "")
    fig.text(0.01, 0.005, text, fontsize=7, color="0.3", ha="left", va="bottom")


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def pareto(points, key):
    """Indices of the points no other point beats in both cost and `key` (lower is better)."""
    ok = [p for p in points if finite(p.get("cost_cpu_seconds")) and finite(p.get(key))]
    ok.sort(key=lambda p: (p["cost_cpu_seconds"], p[key]))
    front, best = [], float("inf")
    for p in ok:
        if p[key] < best:
            front.append(p)
            best = p[key]
    return front


def physics_chart(lab, sweep, path):
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.4))
    points = sweep["points"]
    for ax, key, title in ((axes[0], "rms_error_pct", "RMS position error"),
                           (axes[1], "local_error_pct", "local (neighbour-pair) error")):
        seen = set()
        # Only the Pareto points are named (the full run has ~90 points: every name would overlap);
        # the table under the chart names every point.
        named = {id(p) for p in pareto(points, key)}
        for p in points:
            if not (finite(p.get("cost_cpu_seconds")) and finite(p.get(key))):
                continue
            colour = GROUP_COLOURS.get(p["group"], "gray")
            label = p["group"] if p["group"] not in seen else None
            seen.add(p["group"])
            if p["default"]:
                ax.scatter(p["cost_cpu_seconds"], p[key], s=220, marker="*", color="gold", edgecolor="black", zorder=5,
                           label="project default")
            else:
                ax.scatter(p["cost_cpu_seconds"], p[key], s=30, color=colour, label=label, zorder=3)
            if id(p) in named:
                ax.annotate(p["label"], (p["cost_cpu_seconds"], p[key]), fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = pareto(points, key)
        if front:
            xs = [p["cost_cpu_seconds"] for p in front]
            ys = [p[key] for p in front]
            ax.step(xs, ys, where="post", color="0.2", linestyle="--", linewidth=1, label="Pareto front", zorder=2)
        ref = sweep["reference"]
        ax.axvline(ref["simulate_cpu_seconds"], color="0.5", linestyle=":", linewidth=1,
                   label=f"reference ({ref['bodies']} bodies, 10 sub-steps)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cost: 48-frame simulation + posing, CPU seconds of both threads (median)")
        ax.set_ylabel(f"{title}, % of the reference's motion")
        ax.set_title(f"{sweep['scene']}: {title} against cost")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    diverged = [p["label"] for p in points if p.get("diverged")]
    extra = (f"{sweep['gaussians']} of {sweep['gaussians_in_file']} Gaussians (every {sweep['stride']}th); "
             f"field: {sweep['field_setup']}; named: the Pareto points (every point: docs/lab.md's table)")
    if diverged:
        extra += "\ndiverged (not drawn): " + "; ".join(diverged)
    footer(fig, lab, extra)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def stability_chart(lab, stab, path):
    maps = stab["maps"]
    axes_names = sorted({m["axis"] for m in maps}, reverse=True)  # stiffness, damping
    integrators = []
    for m in maps:
        if m["integrator"] not in integrators:
            integrators.append(m["integrator"])
    fig, axes = plt.subplots(len(axes_names), len(integrators), figsize=(15, 4.2 * len(axes_names)), squeeze=False)
    ks, mults = stab["k"], stab["multipliers"]
    code = {"stable": 0, "inaccurate": 1, "diverged": 2}
    cmap = matplotlib.colors.ListedColormap([STATE_COLOURS["stable"], STATE_COLOURS["inaccurate"], STATE_COLOURS["diverged"]])
    for r, axis_name in enumerate(axes_names):
        for c, integ in enumerate(integrators):
            ax = axes[r][c]
            m = next(x for x in maps if x["axis"] == axis_name and x["integrator"] == integ)
            grid = [[code[s] for s in row] for row in m["state"]]
            ax.imshow(grid, origin="lower", cmap=cmap, vmin=0, vmax=2, aspect="auto",
                      extent=(-0.5, len(ks) - 0.5, -0.5, len(mults) - 0.5))
            # Analytic prediction: x on the cells the amplification radius calls unstable, and the
            # largest predicted-stable k per row as a line.
            for yi, row in enumerate(m["predicted_stable"]):
                for xi, ok in enumerate(row):
                    if not ok:
                        ax.plot(xi, yi, marker="x", color="black", markersize=4, linewidth=0)
            xs, ys = [], []
            for yi, kmax in enumerate(m["largest_predicted_k_by_row"]):
                xi = ks.index(kmax) + 0.5 if kmax in ks else -0.5
                xs += [xi, xi]
                ys += [yi - 0.5, yi + 0.5]
            ax.plot(xs, ys, color="black", linewidth=1.5, label="analytic bound (radius <= 1)")
            ax.set_xticks(range(len(ks)))
            ax.set_xticklabels([str(k) for k in ks], fontsize=7)
            ax.set_yticks(range(len(mults)))
            ax.set_yticklabels([f"{x:g}" for x in mults], fontsize=7)
            ax.set_xlabel(f"step multiplier k (h = k x {stab['base_step']:g} s)")
            ax.set_ylabel(f"{axis_name} multiplier")
            ax.set_title(f"{integ}: largest stable k at x1 = {m['largest_stable_k']} "
                         f"(analytic {m['largest_predicted_k']})", fontsize=9)
    handles = [matplotlib.patches.Patch(color=STATE_COLOURS[s], label=s) for s in ("stable", "inaccurate", "diverged")]
    handles.append(matplotlib.lines.Line2D([], [], color="black", marker="x", linewidth=1.5,
                                           label="analytic: unstable cell / bound"))
    fig.legend(handles=handles, loc="upper right", fontsize=8, ncol=4)
    footer(fig, lab, f"scene {stab['scene']} ({stab['gaussians']} Gaussians), {stab['simulated_seconds']:g} s simulated "
                     f"per cell; inaccurate: cluster centres > {stab['inaccurate_bound_pct']:g}% of the motion from the "
                     f"implicit run at h = {stab['reference_step']:g} s; stiffness x1 = {stab['stiffness']:g}, "
                     f"damping x1 = {stab['damping']:g} per Gaussian")
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_failures_chart(lab, render, path):
    cases = render["failure_cases"]["cases"]
    fig, ax = plt.subplots(figsize=(9, 4.8))
    names = [c["name"] for c in cases]
    ax.barh(names, [c["psnr_db"] for c in cases], color="tab:blue")
    for i, c in enumerate(cases):
        ax.text(c["psnr_db"] + 0.5, i, f"{c['psnr_db']:.1f} dB, max |diff| {c['max_abs_diff']:.3f}", va="center", fontsize=7)
    ax.axvline(40, color="tab:red", linestyle="--", linewidth=1, label="40 dB (the GL accuracy test's bar)")
    ax.invert_yaxis()
    ax.set_xlabel("PSNR of the GL renderer against the CPU reference, dB")
    ax.set_title(f"Renderer failure cases, {render['failure_cases']['width']}x{render['failure_cases']['height']}")
    ax.set_xlim(0, max(c["psnr_db"] for c in cases) * 1.35)
    ax.legend(fontsize=7, loc="lower right")
    footer(fig, lab, f"GL: {render['gl_renderer']}")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_scaling_chart(lab, render, path):
    pts = render["scaling"]["points"]
    sizes = sorted({p["width"] for p in pts})
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for i, size in enumerate(sizes):
        row = sorted((p for p in pts if p["width"] == size), key=lambda p: p["splats"])
        n = [p["splats"] for p in row]
        colour = plt.cm.viridis(i / max(1, len(sizes) - 1))
        axes[0].plot(n, [p["gpu_ms"] for p in row], marker="o", color=colour, label=f"GL {size}x{size}")
        axes[0].plot(n, [p["cpu_ms"] for p in row], marker="s", linestyle="--", color=colour, label=f"CPU {size}x{size}")
        axes[1].plot(n, [p["psnr_db"] for p in row], marker="o", color=colour, label=f"{size}x{size}")
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("splats")
    axes[0].set_ylabel("frame time, ms (median)")
    axes[0].set_title("GL (project + sort + raster) and CPU reference frame time")
    axes[1].set_xscale("log")
    axes[1].set_xlabel("splats")
    axes[1].set_ylabel("PSNR GL vs CPU, dB")
    axes[1].set_title("GL against the CPU reference")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    footer(fig, lab, f"GL: {render['gl_renderer']} (a software rasterizer on the same CPU cores)")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def estimate_chart(lab, path):
    """The estimate (cine/physics/model_estimate.h) against the measured RMS error, every scene."""
    fig, ax = plt.subplots(figsize=(8, 6.4))
    lo, hi = float("inf"), 0.0
    markers = {"default": "*", "resolution": "o", "substeps": "s", "grid": ".", "adaptive": "^", "auto": "P"}
    for i, sweep in enumerate(lab["physics"]):
        colour = SCENE_COLOURS[i % len(SCENE_COLOURS)]
        for p in sweep["points"]:
            if not (finite(p.get("estimate_pct")) and finite(p.get("rms_error_pct"))):
                continue
            e, m = p["estimate_pct"], p["rms_error_pct"]
            lo, hi = min(lo, e, m), max(hi, e, m)
            big = p["group"] in ("auto", "default")
            ax.scatter(e, m, s=140 if big else 22, marker=markers.get(p["group"], "o"), color=colour,
                       edgecolor="black" if big else "none", zorder=4 if big else 3)
        ax.scatter([], [], color=colour, label=sweep["scene"])
    for g, mk in markers.items():
        ax.scatter([], [], marker=mk, color="0.4", label=g)
    if hi > 0:
        xs = [lo * 0.8, hi * 1.25]
        ax.plot(xs, xs, color="0.3", linestyle="--", linewidth=1, label="estimate = measured")
        tol = 100 * lab["physics"][0]["estimate"]["tolerance"]
        ax.axhline(tol, color="magenta", linestyle=":", linewidth=1, label=f"auto tolerance {tol:g}%")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("estimated RMS position error, % of the motion (pilot of ~600 Gaussians)")
    ax.set_ylabel("measured against the per-Gaussian reference, %")
    ax.set_title("The error estimate against the measured error (P: voxel_size auto)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    footer(fig, lab)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def adaptive_pairs(sweep):
    """(uniform, adaptive) points of the same voxel size."""
    uniform = {p["voxel_size"]: p for p in sweep["points"] if p["group"] == "resolution" and not p["per_gaussian"]}
    return [(uniform[p["voxel_size"]], p) for p in sweep["points"]
            if p["group"] == "adaptive" and p["voxel_size"] in uniform and not p.get("diverged")]


def adaptive_chart(lab, path):
    sweeps = lab["physics"]
    fig, axes = plt.subplots(2, len(sweeps), figsize=(4.2 * len(sweeps), 7.2), squeeze=False)
    for c, sweep in enumerate(sweeps):
        pairs = adaptive_pairs(sweep)
        for r, (key, title) in enumerate((("rms_error_pct", "RMS position error %"), ("local_error_pct", "local error %"))):
            ax = axes[r][c]
            for which, colour, name in ((0, "tab:blue", "uniform"), (1, "tab:pink", "adaptive")):
                pts = sorted((pr[which] for pr in pairs if finite(pr[which].get(key))), key=lambda p: p["clusters"])
                ax.plot([p["clusters"] for p in pts], [p[key] for p in pts], marker="o", color=colour, label=name)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("clusters")
            ax.set_ylabel(title)
            ax.set_title(f"{sweep['scene']}: {title}", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    footer(fig, lab, "adaptive: clusters finer where the pilot's strain is high, at the uniform grid's count")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(v, spec):
    return format(v, spec) if finite(v) else "—"


def physics_table(sweep):
    front = {id(p) for key in ("rms_error_pct", "local_error_pct") for p in pareto(sweep["points"], key)}
    ref = sweep["reference"]
    lines = [f"**{sweep['scene']}** ({sweep['gaussians']} of {sweep['gaussians_in_file']} Gaussians; reference "
             f"{ref['bodies']} bodies at 10 sub-steps: {ref['simulate_cpu_seconds']:.3f} CPU s, RMS motion "
             f"{ref['rms_displacement']:.3g} scene units)", "",
             "| point | group | clusters | build s | cost CPU s | cost wall s | x cheaper than ref (CPU) | position % | local % | seam step | seam velocity |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for p in sweep["points"]:
        name = p["label"] + (" (Pareto)" if id(p) in front else "")
        if p["default"]:
            name = f"**{name}**"
        if p.get("diverged"):
            lines.append(f"| {name} | {p['group']} | {p.get('clusters', '—')} | {fmt(p.get('build_seconds'), '.4f')} | "
                         f"diverged | — | — | — | — | — | — |")
            continue
        lines.append(f"| {name} | {p['group']} | {p['clusters']} | {p['build_seconds']:.4f} | {p['cost_cpu_seconds']:.4f} | "
                     f"{p['cost_seconds']:.4f} | "
                     f"{fmt(p['speedup_vs_reference'], '.1f')} | {fmt(p['rms_error_pct'], '.2f')} | "
                     f"{fmt(p['local_error_pct'], '.1f')} | {fmt(p['seam_step_ratio'], '.2f')}x | "
                     f"{fmt(p['seam_accel_ratio'], '.2f')}x |")
    return "\n".join(lines)


def summary_table(lab):
    """Per scene: the project default, the most accurate clustered point, the per-Gaussian model at
    dt 0.1 (the floor the time step leaves) and the cheapest point within the default's position error."""
    lines = ["| scene | default: clusters, cost CPU s, position %, local % | most accurate clustered point | "
             "per-Gaussian at dt 0.1: cost CPU s, position %, local % | Pareto points (position) |",
             "| --- | --- | --- | --- | --- |"]
    for sweep in lab["physics"]:
        pts = [p for p in sweep["points"] if not p.get("diverged") and finite(p.get("rms_error_pct"))]
        default = next(p for p in pts if p["default"])
        clustered = [p for p in pts if not p["per_gaussian"]]
        best = min(clustered, key=lambda p: p["rms_error_pct"])
        per_g = next((p for p in pts if p["per_gaussian"]), None)
        per_g_text = (f"{per_g['cost_cpu_seconds']:.3f}, {per_g['rms_error_pct']:.2f}, {per_g['local_error_pct']:.1f}"
                      if per_g else "—")
        lines.append(f"| {sweep['scene']} | {default['clusters']}, {default['cost_cpu_seconds']:.3f}, "
                     f"{default['rms_error_pct']:.2f}, {default['local_error_pct']:.1f} | {best['label']}: "
                     f"{best['clusters']} clusters, {best['cost_cpu_seconds']:.3f} CPU s, {best['rms_error_pct']:.2f}% | "
                     f"{per_g_text} | {len(pareto(sweep['points'], 'rms_error_pct'))} of {len(sweep['points'])} |")
    return "\n".join(lines)


def estimate_table(lab):
    lines = ["| scene | tolerance | auto: clusters, sub-steps | estimate % | measured % | cost CPU s | best fixed setting "
             "meeting it: point, cost CPU s, measured % | auto / best cost | estimate / measured (median, all points) | pilot s |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for sweep in lab["physics"]:
        a = sweep.get("auto", {})
        best = a.get("best_fixed")
        ratios = sorted(p["estimate_pct"] / p["rms_error_pct"] for p in sweep["points"]
                        if finite(p.get("estimate_pct")) and finite(p.get("rms_error_pct")) and p["rms_error_pct"] > 0)
        median = ratios[len(ratios) // 2] if ratios else float("nan")
        best_text = (f"{best['label']}, {best['cost_cpu_seconds']:.3f}, {best['measured_pct']:.2f}" if best
                     else "none in the grid")
        meets = "" if a.get("meets_tolerance", False) else " (over)"
        lines.append(f"| {sweep['scene']} | {a.get('tolerance_pct', float('nan')):g}% | {a.get('clusters', '—')}, "
                     f"{a.get('steps_per_frame', '—')} | {fmt(a.get('estimate_pct'), '.2f')} | "
                     f"{fmt(a.get('measured_pct'), '.2f')}{meets} | {fmt(a.get('cost_cpu_seconds'), '.3f')} | {best_text} | "
                     f"{fmt(a.get('cost_ratio'), '.2f')} | {fmt(median, '.2f')} | {sweep['estimate']['pilot_seconds']:.2f} |")
    return "\n".join(lines)


def adaptive_table(lab):
    lines = ["| scene | voxel | uniform: clusters, position %, local % | adaptive: clusters, position %, local % |",
             "| --- | --- | --- | --- |"]
    for sweep in lab["physics"]:
        for u, a in adaptive_pairs(sweep):
            lines.append(f"| {sweep['scene']} | {u['label'].replace('voxel ', '')} | {u['clusters']}, "
                         f"{fmt(u['rms_error_pct'], '.2f')}, {fmt(u['local_error_pct'], '.1f')} | {a['clusters']}, "
                         f"{fmt(a['rms_error_pct'], '.2f')}, {fmt(a['local_error_pct'], '.1f')} |")
    return "\n".join(lines)


def adaptive_summary_table(lab):
    """Adaptive against uniform at the same count, per scene: how often it is lower, the ratio range."""
    lines = ["| scene | position: adaptive lower at | adaptive / uniform | local: adaptive lower at | adaptive / uniform |",
             "| --- | --- | --- | --- | --- |"]
    for sweep in lab["physics"]:
        pairs = [(u, a) for u, a in adaptive_pairs(sweep)]
        cells = []
        for key in ("rms_error_pct", "local_error_pct"):
            r = [a[key] / u[key] for u, a in pairs if finite(a.get(key)) and finite(u.get(key)) and u[key] > 0]
            cells.append(f"{sum(x < 1 for x in r)} of {len(r)} counts | {min(r):.2f} to {max(r):.2f}" if r else "— | —")
        lines.append(f"| {sweep['scene']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def posing_table(lab):
    """Each posing's lowest local error at the project's clusters against the rigid default's."""
    lines = ["| scene | rigid default: local % | skinned (best) | affine (best) | relaxed (best) | relaxed / rigid | "
             "secondary (best) | secondary / rigid |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for sweep in lab["physics"]:
        default = next(p for p in sweep["points"] if p["default"])
        best = {}
        for mode in ("skinned", "affine", "relaxed", "secondary"):
            pts = [p for p in sweep["points"] if p["group"] == "posing" and p["posing"] == mode and finite(p.get("local_error_pct"))]
            best[mode] = min(pts, key=lambda p: p["local_error_pct"]) if pts else None
        cell = lambda p: f"{p['local_error_pct']:.1f} ({p['label']})" if p else "—"
        ratio = lambda mode: (fmt(best[mode]["local_error_pct"] / default["local_error_pct"], ".2f")
                              if best[mode] and finite(default.get("local_error_pct")) else "—")
        lines.append(f"| {sweep['scene']} | {fmt(default.get('local_error_pct'), '.1f')} | {cell(best['skinned'])} | "
                     f"{cell(best['affine'])} | {cell(best['relaxed'])} | {ratio('relaxed')} | "
                     f"{cell(best['secondary'])} | {ratio('secondary')} |")
    return "\n".join(lines)


LOCAL_GOAL_PCT, PLAYBACK_GOAL_X = 20.0, 3.0  # issue 12: local error <= 20% at <= 3x the rigid playback cost


def local_goal_rows(lab):
    """Each playback model beside its sweep point: (scene's playback, model, point, local %, meets the goal)."""
    sweeps = {s["scene"]: s for s in lab["physics"]}
    for pb in lab.get("playback", []):
        points = {p["label"]: p for p in sweeps.get(pb["scene"], {}).get("points", [])}
        for m in pb["models"]:
            p = points.get(m["sweep_label"], {})
            local = p.get("local_error_pct")
            meets = finite(local) and local <= LOCAL_GOAL_PCT and m["pose_vs_rigid"] <= PLAYBACK_GOAL_X
            yield pb, m, p, local, meets


def local_goal_table(lab):
    """Issue 12's local-error goal, per scene and model: the local error of the sweep (subsample)
    beside the playback costs on the whole scene (lab_playback.cpp), relative to the rigid model."""
    lines = ["| scene | model | local % (subsample) | position % | pose ms / frame (whole scene) | x rigid | "
             "simulate ms / frame | x rigid | loop poses (+ offsets) MB / frame | meets local <= 20% at <= 3x rigid posing |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for pb, m, p, local, meets in local_goal_rows(lab):
        lines.append(f"| {pb['scene']} ({pb['gaussians']}) | {m['name']} | {fmt(local, '.1f')} | "
                     f"{fmt(p.get('rms_error_pct'), '.2f')} | {m['pose_cpu_ms_per_frame']:.2f} | "
                     f"{m['pose_vs_rigid']:.2f} | {m['simulate_cpu_ms_per_frame']:.1f} | {m['simulate_vs_rigid']:.1f} | "
                     f"{m['loop_pose_bytes_per_frame'] / 1e6:.2f} | {'yes' if meets else 'no'} |")
    return "\n".join(lines)


def local_goal_summary_table(lab):
    """Per scene: which models meet the local-error goal, and the cheapest of them to simulate (what
    making the loop costs; the pose update, what playback repeats, is within the goal for all of them)."""
    lines = ["| scene | models meeting the goal | cheapest to simulate among them: local %, pose x rigid, simulate x rigid |",
             "| --- | --- | --- |"]
    rows = list(local_goal_rows(lab))
    for pb in lab.get("playback", []):
        meeting = [(m, local) for q, m, _, local, meets in rows if q is pb and meets]
        names = "; ".join(m["name"] for m, _ in meeting) or "none"
        cheapest = "-"
        if meeting:
            m, local = min(meeting, key=lambda t: t[0]["simulate_vs_rigid"])
            cheapest = f"{m['name']}: {local:.1f}, {m['pose_vs_rigid']:.2f}, {m['simulate_vs_rigid']:.1f}"
        lines.append(f"| {pb['scene']} | {len(meeting)} of {len(pb['models'])}: {names} | {cheapest} |")
    return "\n".join(lines)


def stability_table(stab):
    lines = ["| integrator | map | largest stable k at x1 (measured) | accurate | analytic | largest stable k per multiplier " +
             " / ".join(f"{m:g}" for m in stab["multipliers"]) + " |", "| --- | --- | --- | --- | --- | --- |"]
    for m in stab["maps"]:
        lines.append(f"| {m['integrator']} | {m['axis']} | {m['largest_stable_k']} | {m['largest_accurate_k']} | "
                     f"{m['largest_predicted_k']} | " + " / ".join(str(k) for k in m["largest_stable_k_by_row"]) + " |")
    return "\n".join(lines)


def failures_table(render):
    lines = ["| case | what | splats | PSNR dB | max abs diff | GL ms | CPU ms |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for c in render["failure_cases"]["cases"]:
        lines.append(f"| {c['name']} | {c['what']} | {c['splats']} | {c['psnr_db']:.2f} | {c['max_abs_diff']:.4f} | "
                     f"{c['gpu_ms']:.1f} | {c['cpu_ms']:.1f} |")
    return "\n".join(lines)


def scaling_table(render):
    lines = ["| splats | image | GL ms | CPU ms | CPU / GL | PSNR dB |", "| --- | --- | --- | --- | --- | --- |"]
    for p in render["scaling"]["points"]:
        lines.append(f"| {p['splats']} | {p['width']}x{p['height']} | {p['gpu_ms']:.1f} | {p['cpu_ms']:.1f} | "
                     f"{p['cpu_over_gpu']:.2f} | {p['psnr_db']:.2f} |")
    return "\n".join(lines)


def write_tables(doc_path, tables):
    text = open(doc_path, encoding="utf-8").read()
    for name, body in tables.items():
        pattern = re.compile(rf"(<!-- lab:{name} -->\n).*?(<!-- /lab:{name} -->)", re.S)
        if not pattern.search(text):
            sys.exit(f"lab_charts: {doc_path}: no markers <!-- lab:{name} --> ... <!-- /lab:{name} -->")
        text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
    tmp = doc_path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, doc_path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--doc")
    args = ap.parse_args()
    lab = json.load(open(args.json, encoding="utf-8"))
    os.makedirs(args.out, exist_ok=True)
    charts = []
    for sweep in lab["physics"]:
        charts.append(f"physics_{sweep['scene']}.png")
        physics_chart(lab, sweep, os.path.join(args.out, charts[-1]))
    if lab["physics"]:
        charts.append("estimate.png")
        estimate_chart(lab, os.path.join(args.out, charts[-1]))
        charts.append("adaptive.png")
        adaptive_chart(lab, os.path.join(args.out, charts[-1]))
    if "stability" in lab:
        charts.append("stability.png")
        stability_chart(lab, lab["stability"], os.path.join(args.out, charts[-1]))
    if "render" in lab:
        charts.append("render_failures.png")
        render_failures_chart(lab, lab["render"], os.path.join(args.out, charts[-1]))
        charts.append("render_scaling.png")
        render_scaling_chart(lab, lab["render"], os.path.join(args.out, charts[-1]))
    with open(os.path.join(args.out, "charts.txt"), "w", encoding="utf-8") as f:
        f.write("\n".join(charts) + "\n")
    if args.doc:
        tables = {"machine": machine_line(lab) + f"; lab wall time {lab['wall_seconds']:.0f} s",
                  "physics": "\n\n".join(physics_table(s) for s in lab["physics"]),
                  "summary": summary_table(lab), "estimate": estimate_table(lab), "adaptive": adaptive_table(lab),
                  "adaptive_summary": adaptive_summary_table(lab), "posing": posing_table(lab)}
        if "playback" in lab:
            tables["local_goal"] = local_goal_table(lab)
            tables["local_goal_summary"] = local_goal_summary_table(lab)
        if "stability" in lab:
            tables["stability"] = stability_table(lab["stability"])
        if "render" in lab:
            tables["render_failures"] = failures_table(lab["render"])
            tables["render_scaling"] = scaling_table(lab["render"])
        write_tables(args.doc, tables)
    print(f"lab_charts: wrote {len(charts)} charts to {args.out}" + (f", tables to {args.doc}" if args.doc else ""))


if __name__ == "__main__":
    main()
