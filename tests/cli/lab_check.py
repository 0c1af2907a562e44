#!/usr/bin/python3
"""Checks a lab run (scripts/lab.sh): the JSON schema (every expected key, numbers finite, the
sweeps complete) and that every chart is a valid, non-blank PNG.
    lab_check.py DIR [DOC]     DIR holds lab.json, charts.txt and the PNGs; DOC the rewritten docs page
"""
import json
import math
import os
import struct
import sys
import zlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def keys(obj, names, where):
    for k in names:
        check(isinstance(obj, dict) and k in obj, f"{where}: key {k!r}")


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def finite_everywhere(v, where):
    if isinstance(v, dict):
        for k, x in v.items():
            finite_everywhere(x, f"{where}/{k}")
    elif isinstance(v, list):
        for i, x in enumerate(v):
            finite_everywhere(x, f"{where}/{i}")
    elif isinstance(v, float):
        check(math.isfinite(v), f"{where}: finite number")


POINT = ["group", "label", "default", "voxel_size", "per_gaussian", "steps_per_frame", "integrator", "force_sampling",
         "posing", "sigma_voxels", "graph_mode", "graph_k", "clusters", "edges", "build_seconds", "diverged",
         "simulate_seconds", "pose_seconds", "cost_seconds", "simulate_cpu_seconds", "pose_cpu_seconds",
         "cost_cpu_seconds", "loop_seconds", "rms_error_pct", "local_error_pct",
         "seam_step_ratio", "seam_accel_ratio", "speedup_vs_reference"]
MEASURED = ["simulate_seconds", "pose_seconds", "cost_seconds", "cost_cpu_seconds", "rms_error_pct", "local_error_pct", "seam_step_ratio",
            "seam_accel_ratio"]
GROUPS = {"default", "resolution", "substeps", "integrator", "force_sampling", "posing", "graph", "grid", "adaptive", "auto"}


def coefficient_reading(sweep):
    """The sweep's "coefficients"; runs written before the lab recorded it: the reading of the project
    it names (assets/lab/scenes.json), "absolute" where the file does not name one (docs/physics.md)."""
    if "coefficients" in sweep:
        return sweep["coefficients"]
    lab_assets = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "assets", "lab")
    scenes = json.load(open(os.path.join(lab_assets, "scenes.json"), encoding="utf-8"))["scenes"]
    entry = next((s for s in scenes if s["name"] == sweep.get("scene")), None)
    if entry is None:
        return None
    project = json.load(open(os.path.join(lab_assets, entry["project"]), encoding="utf-8"))
    return project.get("physics", {}).get("coefficients", "absolute")


def check_physics(sweep, where):
    keys(sweep, ["scene", "project", "field_setup", "gaussians_in_file", "stride", "gaussians", "frames", "repeats",
                 "reference", "points"], where)
    keys(sweep.get("reference", {}), ["bodies", "steps_per_frame", "build_seconds", "simulate_seconds",
                                      "simulate_cpu_seconds", "neighbour_pairs", "rms_displacement", "local_rms_motion"],
         where + "/reference")
    ref = sweep.get("reference", {})
    check(ref.get("bodies") == sweep.get("gaussians"), f"{where}: the reference has one body per Gaussian")
    check(number(ref.get("rms_displacement")) and ref["rms_displacement"] > 0, f"{where}: the reference moves")
    points = sweep.get("points", [])
    check({p.get("group") for p in points} == GROUPS, f"{where}: every sweep group present")
    check(sum(1 for p in points if p.get("default")) == 1, f"{where}: exactly one project default")
    counts = [p.get("clusters") for p in points if p.get("group") == "resolution" and number(p.get("clusters"))]
    check(len(counts) >= 4 and min(counts) < 100 and max(counts) == sweep.get("gaussians"),
          f"{where}: the resolution sweep goes from < 100 clusters to per-Gaussian")
    # The relaxed posing (cine/physics/relaxed_posing.h) relaxes the per-Gaussian elastic network towards
    # each cluster's elastic force; it knows nothing of each Gaussian's own field force. Read `absolute`,
    # every Gaussian of a cluster responds alike, the local error is the seams between clusters, and
    # relaxing must lower it. Read `per_mass`, a field's force per Gaussian moves light Gaussians
    # further than heavy ones (F / (m k)), a scatter inside every cluster that neither rigid nor relaxed
    # posing follows (the plant's full run: 96% against rigid's 95%): there relaxing must not make the
    # local error worse than rigid's by more than 5%.
    default = next((p for p in points if p.get("default")), {})
    relaxed = [p["local_error_pct"] for p in points if p.get("posing") == "relaxed" and number(p.get("local_error_pct"))]
    check(bool(relaxed), f"{where}: relaxed posing points measured")
    reading = coefficient_reading(sweep)
    check(reading in ("per_mass", "absolute"), f"{where}: the coefficient reading is known ({reading!r})")
    if default.get("posing") == "rigid" and number(default.get("local_error_pct")) and relaxed:
        rigid = default["local_error_pct"]
        if reading == "absolute":
            check(min(relaxed) < rigid, f"{where}: relaxed posing lowers the rigid default's local error "
                  f"({min(relaxed):.1f}% against {rigid:.1f}%)")
        else:
            check(min(relaxed) < 1.05 * rigid, f"{where}: relaxed posing within 5% of the rigid default's local error "
                  f"under per_mass ({min(relaxed):.1f}% against {rigid:.1f}%)")
    # Secondary motion (cine/physics/secondary_motion.h) integrates each Gaussian's own field force and
    # mass on top of the rigid clusters: it must lower the rigid default's local error under either reading.
    secondary = [p["local_error_pct"] for p in points if p.get("posing") == "secondary" and number(p.get("local_error_pct"))]
    check(bool(secondary), f"{where}: secondary motion points measured")
    if default.get("posing") == "rigid" and number(default.get("local_error_pct")) and secondary:
        check(min(secondary) < 0.8 * default["local_error_pct"], f"{where}: secondary motion lowers the rigid default's "
              f"local error by a fifth or more ({min(secondary):.1f}% against {default['local_error_pct']:.1f}%)")
    # ... and at the project's default sweeps (posing.sweeps, 8) it meets the local-error goal's 20%
    # (docs/lab.md, The local-error goal; an error, so the machine's load cannot move it).
    default_sweeps = [p for p in points if p.get("label") == "secondary, 8 sweeps"]
    check(len(default_sweeps) == 1, f"{where}: the point 'secondary, 8 sweeps' measured")
    for p in default_sweeps:
        check(number(p.get("local_error_pct")) and p["local_error_pct"] <= 20.0,
              f"{where}: secondary motion at the default 8 sweeps within the local goal's 20% ({p.get('local_error_pct')})")
    for i, p in enumerate(points):
        w = f"{where}/points/{i} ({p.get('label')})"
        keys(p, POINT, w)
        if p.get("diverged"):
            check("message" in p, w + ": a diverged point says why")
            continue
        for k in MEASURED:
            check(number(p.get(k)) and p[k] >= 0, f"{w}: {k} a number >= 0")
        check(not number(p.get("rms_error_pct")) or p["rms_error_pct"] < 1000, w + ": position error below 1000%")
    # The estimate on every resolution, sub-step, grid and adaptive point; "auto" meets its tolerance.
    keys(sweep.get("estimate", {}), ["pilot_gaussians", "pilot_seconds", "base_steps", "time_error_pct", "time_factor",
                                     "resolution_factor", "margin", "tolerance"], where + "/estimate")
    for p in points:
        if p.get("group") in ("resolution", "substeps", "grid", "adaptive", "auto") and not p.get("diverged"):
            check(number(p.get("estimate_pct")) and p["estimate_pct"] >= 0, f"{where}/{p.get('label')}: estimate_pct")
    adaptive = [p for p in points if p.get("group") == "adaptive"]
    check(len(adaptive) >= 3, f"{where}: adaptive points at >= 3 resolutions")
    auto = sweep.get("auto", {})
    keys(auto, ["tolerance_pct", "label", "clusters", "steps_per_frame", "estimate_pct", "measured_pct", "cost_cpu_seconds",
                "meets_tolerance"], where + "/auto")
    check(auto.get("meets_tolerance") is True, f"{where}: voxel_size auto meets its tolerance "
          f"({auto.get('measured_pct')}% against {auto.get('tolerance_pct')}%)")
    ok = [p for p in points if not p.get("diverged")]
    check(all(p["integrator"] != "implicit_euler" for p in points if p.get("diverged")),
          f"{where}: the implicit integrator never diverges")
    check(len(ok) >= len(points) - 4, f"{where}: at most the explicit-integrator points diverge")


def check_playback(pb, sweeps):
    where = f"playback/{pb.get('scene')}"
    keys(pb, ["scene", "gaussians", "frames", "repeats", "models"], where)
    models = pb.get("models", [])
    check(len(models) >= 4 and models[0].get("pose_vs_rigid") == 1.0, f"{where}: rigid first, then the other models")
    labels = {p.get("label") for p in sweeps.get(pb.get("scene"), {}).get("points", [])}
    for m in models:
        w = f"{where}/{m.get('name')}"
        keys(m, ["name", "sweep_label", "clusters", "build_seconds", "simulate_cpu_ms_per_frame", "pose_cpu_ms_per_frame",
                 "pose_wall_ms_per_frame", "loop_pose_bytes_per_frame", "pose_vs_rigid", "simulate_vs_rigid"], w)
        check(m.get("sweep_label") in labels, f"{w}: the sweep has its point {m.get('sweep_label')!r}")
        check(number(m.get("pose_cpu_ms_per_frame")) and m["pose_cpu_ms_per_frame"] > 0, f"{w}: posing timed")
    per_g = [m for m in models if m.get("clusters") == pb.get("gaussians")]
    check(len(per_g) == 1, f"{where}: one per-Gaussian model on the whole scene")


def check_stability(stab):
    keys(stab, ["scene", "gaussians", "base_step", "simulated_seconds", "inaccurate_bound_pct", "reference_step",
                "stiffness", "damping", "k", "multipliers", "maps"], "stability")
    maps = stab.get("maps", [])
    check(len(maps) == 6, "stability: 3 integrators x 2 axes")
    ks, mults = stab.get("k", []), stab.get("multipliers", [])
    check(1 in ks and 20 in ks and 1 in mults, "stability: k spans 1..20 and the x1 row exists")
    for m in maps:
        w = f"stability/{m.get('integrator')}/{m.get('axis')}"
        keys(m, ["integrator", "axis", "state", "error_pct", "predicted_stable", "radius", "omega_h", "gamma_h",
                 "largest_stable_k", "largest_accurate_k", "largest_predicted_k", "largest_stable_k_by_row",
                 "largest_accurate_k_by_row", "largest_predicted_k_by_row"], w)
        grid = m.get("state", [])
        check(len(grid) == len(mults) and all(len(r) == len(ks) for r in grid), w + ": grid multipliers x k")
        check(all(s in ("stable", "inaccurate", "diverged") for r in grid for s in r), w + ": cell states")
        if m.get("integrator") == "implicit_euler":
            check(all(s != "diverged" for r in grid for s in r), w + ": implicit Euler never diverges")
            check(all(p for r in m.get("predicted_stable", []) for p in r), w + ": implicit predicted stable")


def check_render(render):
    keys(render, ["gl_renderer", "gl_version", "failure_cases", "scaling"], "render")
    cases = render.get("failure_cases", {}).get("cases", [])
    check(len(cases) >= 8, "render: every failure case")
    for c in cases:
        keys(c, ["name", "what", "splats", "psnr_db", "max_abs_diff", "coverage", "gpu_ms", "cpu_ms"], f"render/{c.get('name')}")
        check(number(c.get("psnr_db")) and c["psnr_db"] > 0, f"render/{c.get('name')}: PSNR")
        check(number(c.get("coverage")) and c["coverage"] > 0.005, f"render/{c.get('name')}: the image shows something")
    pts = render.get("scaling", {}).get("points", [])
    check(len({p.get("splats") for p in pts}) >= 3 and len({p.get("width") for p in pts}) >= 2,
          "render/scaling: >= 3 counts x >= 2 sizes")
    for p in pts:
        keys(p, ["splats", "width", "height", "psnr_db", "max_abs_diff", "gpu_ms", "cpu_ms", "cpu_over_gpu"], "render/scaling")
        check(number(p.get("gpu_ms")) and p["gpu_ms"] > 0 and number(p.get("cpu_ms")) and p["cpu_ms"] > 0,
              "render/scaling: times > 0")


def check_png(path):
    with open(path, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: PNG signature")
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return
    length, kind = struct.unpack(">I4s", data[8:16])
    width, height = struct.unpack(">II", data[16:24])
    check(kind == b"IHDR" and width >= 400 and height >= 300, f"{path}: IHDR of a chart-sized image")
    check(zlib.crc32(data[12:16 + length]) == struct.unpack(">I", data[16 + length:20 + length])[0], f"{path}: IHDR CRC")
    img = matplotlib.image.imread(path)
    check(float(img[..., :3].std()) > 0.02, f"{path}: not blank")


def main():
    out = sys.argv[1]
    lab = json.load(open(os.path.join(out, "lab.json"), encoding="utf-8"))
    keys(lab, ["format", "version", "mode", "started_utc", "machine", "wall_seconds", "skipped", "physics",
               "playback", "stability", "render"], "lab.json")
    keys(lab.get("machine", {}), ["nproc", "cpu_model", "load_average_start", "load_average_end"], "machine")
    check(lab.get("format") == "cinesplat-lab" and lab.get("version") == 1, "lab.json: format and version")
    finite_everywhere(lab, "lab.json")
    scenes = [s.get("scene") for s in lab.get("physics", [])]
    check("plant" in scenes, "physics: the demo plant")
    check(len(scenes) + len(lab.get("skipped", [])) >= 3, "physics: three scenes (or the absent ones named in skipped)")
    for i, s in enumerate(lab.get("physics", [])):
        check_physics(s, f"physics/{s.get('scene', i)}")
    sweeps = {s.get("scene"): s for s in lab.get("physics", [])}
    check([p.get("scene") for p in lab.get("playback", [])] == scenes, "playback: every physics scene")
    for pb in lab.get("playback", []):
        check_playback(pb, sweeps)
    check_stability(lab.get("stability", {}))
    check_render(lab.get("render", {}))
    charts = open(os.path.join(out, "charts.txt"), encoding="utf-8").read().split()
    expected = ([f"physics_{s}.png" for s in scenes] + ["estimate.png", "adaptive.png", "stability.png",
                "render_failures.png", "render_scaling.png"])
    check(sorted(charts) == sorted(expected), f"charts.txt lists every chart: {charts}")
    for c in expected:
        path = os.path.join(out, c)
        check(os.path.isfile(path), f"{path} written")
        if os.path.isfile(path):
            check_png(path)
    if len(sys.argv) > 2:
        doc = open(sys.argv[2], encoding="utf-8").read()
        for name in ("machine", "physics", "estimate", "adaptive", "local_goal", "local_goal_summary", "stability", "render_failures", "render_scaling"):
            body = doc.split(f"<!-- lab:{name} -->")[-1].split(f"<!-- /lab:{name} -->")[0]
            check(len(body.strip()) > 20, f"{sys.argv[2]}: table {name} filled")
        check(lab["machine"]["cpu_model"] in doc, f"{sys.argv[2]}: names the machine")
    print(f"lab_check: {len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
