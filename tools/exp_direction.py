#!/usr/bin/python3
"""Direction sweep (issue 11) for `make experiments`: both feet, targets -90..+90 deg in 15 deg
steps, balls drawn uniformly over the region the kick planner accepts for that direction
(`bezkick-motion region`: the kick position b_nom(theta) and the box back/forward/side in the
kick frame), several seeded trials per cell, plus balls outside the region that must be
refused with a reason.

    tools/exp_direction.py [--trials N] [--feet right,left] [--targets -90,-45,0]
                           [--out DIR] [--work DIR]

As a module: run(...) returns the results dict that experiments.py stores under
results["direction"]; markdown_section(...) and plot(...) render it. A cell's figures count
accepted requests only (the planner refuses directions the foot cannot turn to: those cells
show the refusal reason instead)."""

import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import sil_run  # noqa: E402

ROOT = sil_run.ROOT
MOTION_TOOL = os.path.join(ROOT, "build", "bin", "bezkick-motion")
CONFIG = {
    # "kick": the firmware's motion choice (bezkickd's bk_kick_choose_motion_foot, asked of
    # bezkick-motion: motion_for); the region comes from the chosen motion's file.
    "motion": "kick",
    "targets_deg": list(range(-90, 91, 15)),
    "feet": ["right", "left"],
    "trials": 5,
    "seed": 6000,           # cell seed = seed + 100 * foot index + target index (see cell_seed)
    "within_deg": [10.0, 15.0],
    "trial_timeout_s": 120.0,
    # True balls are drawn over this fraction of the region's box (centred), so that the
    # perception noise (sigma about 8 mm at this range) mostly keeps them inside; a ball the
    # noise carries out is refused and counted as refused.
    "sample_fraction": 0.5,
    # Kick power: straight requests for these distances (right foot, motion choice "kick").
    "distances_m": [1.0, 2.0, 3.0, 4.0],
    # The fast kick (kick_fast, 2.0 s) straight ahead, right foot.
    "fast_trials": 10,
}
# Balls outside the region (robot frame, right foot; mirrored for the left): the cases.
# Run without perception noise, so they test the region, not the noise. A ball ON the toe
# cannot be placed in the sim (the contact throws it out), so the near case is a ball right
# beside the kicking foot's outer side.
OUTSIDE = [("behind", (-0.10, -0.05)), ("beside the foot", (0.05, -0.14)), ("too far", (0.30, -0.05)),
           ("too far sideways", (0.17, -0.12))]


# What `bezkick-motion region --motion kick` (and bezkickd) says when the planner gives the
# direction to the other foot ("... refused: the left foot kicks it (kick_cross); ...").
OTHER_FOOT_MARK = "foot kicks it"


def motion_for(motion, target_deg, foot=None, tool=MOTION_TOOL, motions_dir=None):
    """The motion file a request runs. "kick" lets the firmware choose; the choice is asked of
    the planner itself (`bezkick-motion region --motion kick` prints the motion
    bk_kick_choose_motion_foot picks, as bezkickd does), so it cannot drift from the firmware's
    band edges. foot None: the right foot (the tool's default). None when the planner gives the
    direction to the other foot (outward 30-74.5 deg: the tool refuses it naming that foot)."""
    if motion != "kick":
        return motion
    argv = [tool, "region", "--motion", "kick", "--direction", "%.9f" % target_deg,
            "--motions", motions_dir or os.path.join(ROOT, "motions")]
    if foot == "left":
        argv += ["--foot", "left"]
    try:
        p = subprocess.run(argv, capture_output=True, text=True)
    except OSError as e:
        raise RuntimeError("cannot run %s (make all builds it): %s" % (tool, e))
    words = (p.stdout + p.stderr).split()
    if p.returncode != 0 and OTHER_FOOT_MARK in p.stderr:
        return None
    if "motion" in words[:-1]:
        return words[words.index("motion") + 1]
    raise RuntimeError("%s names no motion for %.1f deg (%s foot): %s"
                       % (" ".join(argv[:4]), target_deg, foot or "right", (p.stderr or p.stdout).strip()))


def region(motion, foot, target_deg, tool=MOTION_TOOL, motions_dir=None):
    """The planner's region for one direction: dict(kick_position, stand_yaw, back, forward,
    side) or None when the direction is refused (then 'reason' says why). motions_dir: the
    motion files to read (default the project's motions/)."""
    mdir = motions_dir or os.path.join(ROOT, "motions")
    if motion == "kick":  # the planner's own choice of motion, which it prints
        argv = [tool, "region", "--motion", "kick", "--motions", mdir, "--direction", "%.9f" % target_deg]
    else:
        argv = [tool, "region", os.path.join(mdir, motion + ".json"), "--direction", "%.9f" % target_deg]
    if foot == "left":
        argv += ["--foot", "left"]
    p = subprocess.run(argv, capture_output=True, text=True)
    if p.returncode != 0:
        return {"refused": True, "reason": p.stderr.strip().split(": ")[-1]}
    f = p.stdout.split()
    vals = dict(zip(f[3::2], f[4::2]))
    side = float(vals["side"])
    return {"refused": False, "kick_position": [float(f[1]), float(f[2])],
            "stand_yaw_rad": math.radians(float(vals["stand_yaw"])), "back": float(vals["back"]),
            "forward": float(vals["forward"]), "side": side,
            # the box's sides across the kick line (bezkick-motion region: left of it, right)
            "left": float(vals.get("left", side)), "right": float(vals.get("right", side)),
            "motion": vals.get("motion", motion)}


# Where nao_sim can put a ball (sim_host/nao_sim.cpp: at least 1 mm clear of both feet at the
# rest pose; its ball radius is 33.5 mm): the stand pose's sole outlines (bk_robot_model: toe
# 114, heel 48, inner 38, outer 48 mm; feet at y = +-0.05 m), 0.5 mm more to spare.
SOLE_FRONT, SOLE_BACK, SOLE_INNER, SOLE_OUTER, FOOT_Y = 0.114, 0.048, 0.038, 0.048, 0.05
BALL_FOOT_CLEARANCE_M = 0.0335 + 0.001 + 0.0005


def clear_of_feet(x, y):
    """True when a ball at (x, y) keeps BALL_FOOT_CLEARANCE_M from both stand-pose soles."""
    for y0, lo, hi in ((FOOT_Y, FOOT_Y - SOLE_INNER, FOOT_Y + SOLE_OUTER),
                       (-FOOT_Y, -FOOT_Y - SOLE_OUTER, -FOOT_Y + SOLE_INNER)):
        dx = max(-SOLE_BACK - x, 0.0, x - SOLE_FRONT)
        dy = max(lo - y, 0.0, y - hi)
        if math.hypot(dx, dy) < BALL_FOOT_CLEARANCE_M:
            return False
    return True


def sample_ball(reg, target_deg, rng, fraction=1.0):
    """A ball uniform over the region's box shrunk to fraction about its centre (kick frame:
    u along the target, v across), redrawn (up to 50 times) where it would overlap a foot of
    the stand pose: the inward kicks' boxes reach the feet, and nao_sim cannot place a ball
    there (a draw that is clear is kept, so cells clear of the feet draw as before)."""
    th = math.radians(target_deg)
    for _ in range(50):
        u = rng.uniform(-reg["back"] * fraction, reg["forward"] * fraction)
        v = rng.uniform(-reg.get("right", reg["side"]) * fraction, reg.get("left", reg["side"]) * fraction)
        x = reg["kick_position"][0] + u * math.cos(th) - v * math.sin(th)
        y = reg["kick_position"][1] + u * math.sin(th) + v * math.cos(th)
        if clear_of_feet(x, y):
            break
    return (round(x, 6), round(y, 6))


def region_kick_specs(name, n, seed, foot, target_deg, motion, timeout, fraction=None):
    """n kick trials (experiments.py's straight / side / mirrored arms) with the true ball drawn
    over the planner's region for target_deg, as in the sweep; (specs, region)."""
    reg = region(motion, foot, target_deg)
    if reg["refused"]:
        raise sil_run.SilError("the planner refuses %s foot, %g deg: %s" % (foot, target_deg, reg["reason"]))
    rng = np.random.RandomState(seed)
    frac = CONFIG["sample_fraction"] if fraction is None else fraction
    specs = [{"name": "%s_%02d" % (name, k), "scenario": "kick", "motion": motion, "foot": foot,
              "ball": sample_ball(reg, target_deg, rng, frac), "target_angle_deg": float(target_deg),
              "balance": True, "seed": seed + k, "timeout": timeout} for k in range(n)]
    return specs, reg


def cell_seed(cfg, fi, ti):
    return cfg["seed"] + 100 * fi + ti


def specs_for(cfg, trials):
    """All trial specs of the sweep, and the per-cell region info."""
    specs, cells = [], []
    for fi, foot in enumerate(cfg["feet"]):
        for ti, tgt in enumerate(cfg["targets_deg"]):
            reg = region(cfg["motion"], foot, tgt)
            cell = {"foot": foot, "target_deg": tgt, "region": reg, "names": []}
            rng = np.random.RandomState(cell_seed(cfg, fi, ti))
            if reg["refused"]:
                # Still ask the firmware: the request must come back refused, with the reason.
                nominal = region(cfg["motion"], foot, 0.0)["kick_position"]
                balls = [tuple(nominal)]
            else:
                balls = [sample_ball(reg, tgt, rng, cfg["sample_fraction"]) for _ in range(trials)]
            for k, b in enumerate(balls):
                name = "dir_%s_%+03d_%d" % (foot, tgt, k)
                cell["names"].append(name)
                specs.append({"name": name, "scenario": "kick", "motion": cfg["motion"], "foot": foot,
                              "ball": b, "target_angle_deg": float(tgt), "balance": True,
                              "seed": cell_seed(cfg, fi, ti) * 10 + k,
                              "timeout": cfg["trial_timeout_s"]})
            cells.append(cell)
    reg0 = region(cfg["motion"], "right", 0.0)
    rng = np.random.RandomState(cfg["seed"] + 999)
    for di, dist in enumerate(cfg.get("distances_m", [])):
        for k in range(cfg["trials"]):
            specs.append({"name": "dist_%.1f_%d" % (dist, k), "scenario": "kick", "motion": cfg["motion"],
                          "foot": "right", "ball": sample_ball(reg0, 0.0, rng, cfg["sample_fraction"]),
                          "target_angle_deg": 0.0, "distance_m": dist, "balance": True,
                          "seed": cfg["seed"] + 5000 + 10 * di + k, "timeout": cfg["trial_timeout_s"],
                          "distance_request": dist})
    regf = region("kick_fast", "right", 0.0)
    for k in range(cfg.get("fast_trials", 0)):
        specs.append({"name": "fast_%02d" % k, "scenario": "kick", "motion": "kick_fast", "foot": "right",
                      "ball": sample_ball(regf, 0.0, rng, cfg["sample_fraction"]), "target_angle_deg": 0.0,
                      "balance": True, "seed": cfg["seed"] + 7000 + k,
                      "timeout": cfg["trial_timeout_s"], "fast": True})
    for foot in cfg["feet"]:
        for label, (x, y) in OUTSIDE:
            name = "out_%s_%s" % (foot, label.replace(" ", "_"))
            specs.append({"name": name, "scenario": "kick", "motion": cfg["motion"], "foot": foot,
                          "ball": (x, y if foot == "right" else -y), "target_angle_deg": 0.0,
                          "balance": True, "seed": 7, "timeout": cfg["trial_timeout_s"],
                          "outside": label, "sim_args": ["--no-noise"]})
    return specs, cells


def _deviation(o):
    d = o.get("ball_direction_deg")
    if d is None:
        return None
    return (d - o["target_direction_deg"] + 180.0) % 360.0 - 180.0


def analyze(cfg, cells, results):
    by = {r["name"]: r for r in results}
    out_cells = []
    for c in cells:
        trials = []
        for n in c["names"]:
            r = by[n]
            o = r["outcome"] or {}
            trials.append({"name": n, "ball_true_m": list(r["spec"]["ball"]),
                           "accepted": o.get("request_result", 0) > 0,
                           "request_error": o.get("request_error"), "error": r["error"]
                           if not o.get("request_error") else None,
                           "fell": bool(o.get("fell")), "direction_deg": o.get("ball_direction_deg"),
                           "deviation_deg": _deviation(o) if o else None,
                           "distance_m": o.get("ball_distance_m")})
        acc = [t for t in trials if t["accepted"] and t["error"] is None]
        devs = [abs(t["deviation_deg"]) if t["deviation_deg"] is not None else 180.0 for t in acc]
        dists = [t["distance_m"] for t in acc if t["distance_m"] is not None]
        signed = [t["deviation_deg"] for t in acc if t["deviation_deg"] is not None]
        cell = {"foot": c["foot"], "target_deg": c["target_deg"], "region": c["region"],
                "trials": len(trials), "accepted": len(acc),
                "refused": sum(1 for t in trials if not t["accepted"]),
                "falls": sum(1 for t in acc if t["fell"]),
                "within": {("%g" % w): (sum(1 for d in devs if d <= w) / len(acc) if acc else None)
                           for w in cfg["within_deg"]},
                "mean_signed_deviation_deg": float(np.mean(signed)) if signed else None,
                "mean_abs_deviation_deg": float(np.mean(devs)) if devs else None,
                "mean_direction_deg": (float(np.mean([t["direction_deg"] for t in acc
                                                      if t["direction_deg"] is not None]))
                                       if signed else None),
                "mean_distance_m": float(np.mean(dists)) if dists else None,
                "refusal_reasons": sorted({t["request_error"] for t in trials if t["request_error"]}),
                "per_trial": trials}
        out_cells.append(cell)
    outside = []
    for r in results:
        if "outside" not in r["spec"]:
            continue
        o = r["outcome"] or {}
        outside.append({"foot": r["spec"]["foot"], "case": r["spec"]["outside"],
                        "ball_m": list(r["spec"]["ball"]), "refused": o.get("request_result", 0) < 0,
                        "reason": o.get("request_error"), "fell": bool(o.get("fell"))})
    dist = []
    for d in cfg.get("distances_m", []):
        rs = [r for r in results if r["spec"].get("distance_request") == d]
        got = [r["outcome"]["ball_distance_m"] for r in rs
               if r["outcome"] and r["outcome"].get("request_result", 0) > 0 and r["error"] is None]
        errs = [abs(g - d) / d for g in got]
        dist.append({"requested_m": d, "trials": len(rs), "accepted": len(got),
                     "mean_m": float(np.mean(got)) if got else None,
                     "std_m": float(np.std(got, ddof=1)) if len(got) > 1 else None,
                     "within_20pct": (sum(1 for e in errs if e <= 0.2) / len(errs)) if errs else None,
                     "falls": sum(1 for r in rs if r["outcome"] and r["outcome"].get("fell"))})
    fast = analyze_fast([r for r in results if r["spec"].get("fast")])
    return {"config": cfg, "cells": out_cells, "outside": outside, "goals": goals(out_cells, outside),
            "distance": dist, "fast": fast}


def analyze_fast(rs):
    """The fast kick: motion time measured from the trace (frames in STATE_RUNNING), the
    robot's stillness before (nao_sim's settle test) and after (largest true gyro over the
    last 10 frames, when the motion has ended and the ball has stopped)."""
    motion_s, after, dists, devs, falls, settled = [], [], [], [], 0, 0
    for r in rs:
        o = r["outcome"]
        if not o or o.get("request_result", 0) <= 0 or r["error"]:
            continue
        falls += bool(o.get("fell"))
        settled += bool(o.get("settled"))
        if o.get("ball_distance_m") is not None:
            dists.append(o["ball_distance_m"])
        d = _deviation(o)
        if d is not None:
            devs.append(abs(d))
        try:
            tr = sil_run.read_trace(r["trace"])
        except (OSError, StopIteration):
            continue
        st = tr.get("state", [])
        motion_s.append(0.02 * sum(1 for v in st if v == 1))
        g = list(zip(tr.get("gyro_true_x", []), tr.get("gyro_true_y", []), tr.get("gyro_true_z", [])))
        if g:
            after.append(max(math.sqrt(x * x + y * y + z * z) for x, y, z in g[-10:]))
    return {"trials": len(rs), "accepted": len(motion_s), "falls": falls, "settled_before": settled,
            "motion_time_s": float(np.mean(motion_s)) if motion_s else None,
            "motion_time_max_s": max(motion_s) if motion_s else None,
            "gyro_after_max_rad_s": max(after) if after else None,
            "distance_mean_m": float(np.mean(dists)) if dists else None,
            "deviation_mean_deg": float(np.mean(devs)) if devs else None}


def other_foot_serves(cell, cells):
    """True when cell's foot is refused because the planner gives its direction to the other
    foot, and the other foot's cell at that direction has a region."""
    if not cell["region"]["refused"] or OTHER_FOOT_MARK not in cell["region"].get("reason", ""):
        return False
    return any(not x["region"]["refused"] for x in cells
               if x["foot"] != cell["foot"] and x["target_deg"] == cell["target_deg"])


def goals(cells, outside):
    """The issue's direction goals over the accepted requests."""
    def pooled(sel, w):
        acc = sum(c["accepted"] for c in sel)
        hit = sum(round(c["within"]["%g" % w] * c["accepted"]) for c in sel if c["accepted"])
        return (hit / acc if acc else None), acc
    g = {}
    for foot in ("right", "left"):
        small = [c for c in cells if c["foot"] == foot and abs(c["target_deg"]) <= 45]
        large = [c for c in cells if c["foot"] == foot and 60 <= abs(c["target_deg"]) <= 90]
        p10, n10 = pooled(small, 10.0)
        p15, n15 = pooled(large, 15.0)
        g[foot] = {"within10_small": p10, "accepted_small": n10,
                   "within15_large": p15, "accepted_large": n15,
                   "falls": sum(c["falls"] for c in cells if c["foot"] == foot),
                   # refused for this foot because the planner gives the direction to the other
                   # foot (outward 30-74.5 deg, issue 27: `region` says "the left foot kicks it")
                   # and that foot's cell has a region: the direction is served, by that foot
                   "other_foot_directions": [c["target_deg"] for c in cells
                                             if c["foot"] == foot and other_foot_serves(c, cells)],
                   "refused_directions": [c["target_deg"] for c in cells
                                          if c["foot"] == foot and c["region"]["refused"]
                                          and not other_foot_serves(c, cells)]}
    g["unserved_directions"] = sorted({c["target_deg"] for c in cells if c["region"]["refused"]
                                       and all(x["region"]["refused"] for x in cells
                                               if x["target_deg"] == c["target_deg"])})
    pairs = []
    for c in cells:
        if c["foot"] != "right" or c["mean_signed_deviation_deg"] is None:
            continue
        m = [x for x in cells if x["foot"] == "left" and x["target_deg"] == -c["target_deg"]]
        if m and m[0]["mean_signed_deviation_deg"] is not None:
            # Mirrored: right at +t against left at -t, signed deviations mirrored.
            pairs.append(abs(c["mean_signed_deviation_deg"] + m[0]["mean_signed_deviation_deg"]))
    g["mirror_mean_difference_deg"] = float(np.mean(pairs)) if pairs else None
    g["outside_refused"] = sum(1 for o in outside if o["refused"])
    g["outside_total"] = len(outside)
    return g


def _pct(v):
    return "-" if v is None else "%.0f %%" % (100.0 * v)


def markdown_section(d):
    """The sweep's section of docs/results.md."""
    cfg, g = d["config"], d["goals"]
    L = ["## Direction sweep (issue 11)", "",
         "Motion `%s`, both feet, targets %d..%d deg in 15 deg steps, %d seeded trials per "
         "cell, balls uniform over the central %.0f %% of the region the planner accepts for that "
         "direction (`bezkick-motion region`; the kick position moves with the direction), perceived "
         "with nao_sim's noise. Figures count accepted requests; a ball the noise carries out of "
         "the region is refused and counted under 'refused'. Deviation = achieved - target."
         % (cfg["motion"], cfg["targets_deg"][0], cfg["targets_deg"][-1], cfg["trials"],
            100.0 * cfg["sample_fraction"]), "",
         "![direction sweep](results_direction.png)", "",
         "| foot | target (deg) | kick position (m) | accepted / trials | within 10 deg | within 15 deg | mean direction (deg) | mean deviation (deg) | mean distance (m) | falls |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for c in d["cells"]:
        reg = c["region"]
        if reg["refused"]:
            L.append("| %s | %+d | refused: %s | 0 / %d | - | - | - | - | - | - |"
                     % (c["foot"], c["target_deg"], reg["reason"], c["trials"]))
            continue
        L.append("| %s | %+d | %.3f, %.3f | %d / %d | %s | %s | %s | %s | %s | %d |" % (
            c["foot"], c["target_deg"], reg["kick_position"][0], reg["kick_position"][1],
            c["accepted"], c["trials"], _pct(c["within"]["10"]), _pct(c["within"]["15"]),
            "-" if c["mean_direction_deg"] is None else "%.1f" % c["mean_direction_deg"],
            "-" if c["mean_signed_deviation_deg"] is None else "%+.1f" % c["mean_signed_deviation_deg"],
            "-" if c["mean_distance_m"] is None else "%.2f" % c["mean_distance_m"], c["falls"]))
    L += ["", "| goal (issue 11) | right foot | left foot | target |", "|---|---|---|---|"]
    L.append("| within 10 deg, \\|target\\| <= 45, accepted | %s of %d | %s of %d | >= 90 %% |" % (
        _pct(g["right"]["within10_small"]), g["right"]["accepted_small"],
        _pct(g["left"]["within10_small"]), g["left"]["accepted_small"]))
    L.append("| within 15 deg, 60-90, accepted | %s of %d | %s of %d | >= 80 %% |" % (
        _pct(g["right"]["within15_large"]), g["right"]["accepted_large"],
        _pct(g["left"]["within15_large"]), g["left"]["accepted_large"]))
    L.append("| falls in the sweep | %d | %d | 0 |" % (g["right"]["falls"], g["left"]["falls"]))
    L.append("| directions refused (deg) | %s | %s | none |" % (
        ", ".join("%+d" % t for t in g["right"]["refused_directions"]) or "none",
        ", ".join("%+d" % t for t in g["left"]["refused_directions"]) or "none"))
    L.append("| directions the other foot kicks (deg; issue 27: outward 30-74.5 deg) | %s | %s | - |" % (
        ", ".join("%+d" % t for t in g["right"].get("other_foot_directions", [])) or "none",
        ", ".join("%+d" % t for t in g["left"].get("other_foot_directions", [])) or "none"))
    L.append("| directions neither foot kicks (deg) | %s | | none |" % (
        ", ".join("%+d" % t for t in g.get("unserved_directions", [])) or "none"))
    L.append("| mirrored cells, mean difference of the mean deviation | %s | | <= 2 deg |" % (
        "-" if g["mirror_mean_difference_deg"] is None else "%.1f deg" % g["mirror_mean_difference_deg"]))
    L.append("| balls outside the region refused with a reason | %d of %d | | 100 %% |"
             % (g["outside_refused"], g["outside_total"]))
    if d.get("distance"):
        L += ["", "Kick power: straight kicks (right foot, motion choice `kick`) asking for a distance; "
              "model in docs/engine.md \"Kick power\".", "",
              "| requested (m) | accepted / trials | mean (m) | std (m) | within +-20 % | falls |",
              "|---|---|---|---|---|---|"]
        for x in d["distance"]:
            L.append("| %.1f | %d / %d | %s | %s | %s | %d |" % (
                x["requested_m"], x["accepted"], x["trials"],
                "-" if x["mean_m"] is None else "%.2f" % x["mean_m"],
                "-" if x["std_m"] is None else "%.2f" % x["std_m"], _pct(x["within_20pct"]), x["falls"]))
    f = d.get("fast")
    if f and f["accepted"]:
        L += ["", "Fast kick (`kick_fast`, right foot, straight, %d trials): motion time %.2f s "
              "(longest %.2f s; goal <= 2.0 s), robot settled before %d of %d, largest gyro over "
              "the last 0.2 s after the kick %.2g rad/s, %d falls, mean distance %.2f m, mean "
              "deviation %.2f deg." % (f["accepted"], f["motion_time_s"], f["motion_time_max_s"],
                                      f["settled_before"], f["accepted"], f["gyro_after_max_rad_s"],
                                      f["falls"], f["distance_mean_m"] or 0.0,
                                      f["deviation_mean_deg"] or 0.0)]
    L += ["", "| foot | ball outside the region | ball (m) | refused | reason |", "|---|---|---|---|---|"]
    for o in d["outside"]:
        L.append("| %s | %s | %.2f, %.2f | %s | %s |" % (o["foot"], o["case"], o["ball_m"][0],
                                                       o["ball_m"][1], "yes" if o["refused"] else "**no**",
                                                       o["reason"] or "-"))
    L.append("")
    return "\n".join(L)


def plot(d, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for foot, mk in (("right", "o"), ("left", "s")):
        xs, ys, ds = [], [], []
        for c in d["cells"]:
            if c["foot"] != foot:
                continue
            for t in c["per_trial"]:
                if t["accepted"] and t["direction_deg"] is not None:
                    xs.append(c["target_deg"] + (1.5 if foot == "left" else -1.5))
                    ys.append(t["direction_deg"])
                    ds.append(t["distance_m"])
        ax[0].scatter(xs, ys, marker=mk, s=14, label="%s foot" % foot, alpha=0.8, zorder=3)
        ax[1].scatter(xs, ds, marker=mk, s=14, label="%s foot" % foot, alpha=0.7)
    lim = [-100, 100]
    ax[0].plot(lim, lim, "k-", lw=0.8, label="target")
    ax[0].fill_between(lim, [v - 10 for v in lim], [v + 10 for v in lim], color="0.85", label="+-10 deg", zorder=1)
    ax[0].set_xlabel("target direction (deg)")
    ax[0].set_ylabel("achieved direction (deg)")
    ax[0].set_xlim(lim)
    ax[0].set_ylim(-190, 190)
    ax[0].legend(fontsize=8)
    ax[1].set_xlabel("target direction (deg)")
    ax[1].set_ylabel("ball distance (m)")
    ax[1].set_xlim(lim)
    ax[1].legend(fontsize=8)
    fig.suptitle("Direction sweep: accepted kicks (refused directions have no points)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def run(trials=None, feet=None, targets=None, work_dir=None, transport="lcm", progress=None,
        runner_kwargs=None):
    cfg = dict(CONFIG)
    if trials:
        cfg["trials"] = trials
    if feet:
        cfg["feet"] = feet
    if targets:
        cfg["targets_deg"] = targets
    if not (os.path.isfile(MOTION_TOOL) and os.access(MOTION_TOOL, os.X_OK)):
        raise sil_run.SilError("%s is missing (run make first)" % MOTION_TOOL)
    specs, cells = specs_for(cfg, cfg["trials"])
    work_dir = work_dir or os.path.join(ROOT, "build", "experiments", "direction")
    results = sil_run.run_batch(specs, work_dir, transport=transport, progress=progress,
                                **(runner_kwargs or {}))
    return analyze(cfg, cells, results)


def _bk_version():
    import bk_version
    return bk_version.version()


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 done, 2 usage')
    ap.add_argument("--trials", type=int)
    ap.add_argument("--feet", help="comma list: right,left")
    ap.add_argument("--targets", help="comma list of degrees")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "direction"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments", "direction"))
    a = ap.parse_args(argv)
    sil_run.install_signal_handlers()
    d = run(a.trials, a.feet.split(",") if a.feet else None,
            [int(t) for t in a.targets.split(",")] if a.targets else None, a.work)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "direction.json"), "w") as f:
        json.dump(d, f, indent=1, sort_keys=True)
    plot(d, os.path.join(a.out, "results_direction.png"))
    import plot_paths  # the top view of the same trials' ball paths (issue 23)
    plot_paths.plot_sweep_paths(a.work, os.path.join(a.out, "results_direction_paths.png"))
    with open(os.path.join(a.out, "direction.md"), "w") as f:
        f.write(markdown_section(d))
    print(markdown_section(d))
    return 0


if __name__ == "__main__":
    sys.exit(main())
