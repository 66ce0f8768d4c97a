#!/usr/bin/python3
"""Kick region experiments (issue 19), the planner's box and the real firmware in SIL:

  table    per foot and direction (-90..90 deg, step 15, motion "kick": the planner's pick):
           the accepted area on a 1 cm grid over the approach box a walking robot stops in
           (x 0.10-0.25 m, y -0.17..+0.07 m for the right foot, mirrored for the left;
           `bezkick-motion region` gives the box, which is exactly what the planner accepts,
           test_planner_region.c), no SIL needed; then N balls drawn uniformly over that box
           kicked in SIL with 1 cm sd perception noise (nao_sim --ball-noise 0.01): accepted,
           within tolerance (10 deg for |target| <= 45, 15 beyond), ball distance, falls
  offset   true ball at the region's centre, perceived 2 cm off in 8 directions (no other
           noise: --ball-offset, --ball-noise 0), per foot and direction (every table
           direction, both feet; --targets / --feet narrow it): accepted, falls, deviation
  either   kicking_foot FOOT_EITHER (the firmware picks the foot whose box holds the ball,
           docs/runtime.md "Either foot"), per table direction: the union of both feet's boxes on
           a 1 cm grid over both feet's approach box (x 0.10-0.25 m, y -0.17..+0.17 m), then N
           balls drawn uniformly over that union kicked in SIL with 1 cm sd perception noise:
           accepted, within tolerance, distance, falls, which foot kicked
  update   the same 2 cm offsets, corrected by updates of the request every 5 frames while the
           kick runs (--ball-updates 5, fresh perception without the offset), at -45, 0 and +45
           deg with the foot the planner kicks it with (right, but the left at -45: the right
           foot's outward 30-74.5 deg go to the other foot): within 10 deg

    tools/exp_region.py [--only table|offset|update|either] [--trials N] [--feet right,left]
                        [--targets -90,-45,0] [--out DIR] [--work DIR] [--jobs N]

Run by `make experiments ONLY=region` (tools/experiments.py calls run()); writes
DIR/region.md, DIR/region.json and DIR/region.png (top view). Trials run niced."""

import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exp_direction  # noqa: E402
import sil_run  # noqa: E402

ROOT = sil_run.ROOT
TARGETS = list(range(-90, 91, 15))
FEET = ["right", "left"]
APPROACH_X = (0.10, 0.25)
APPROACH_Y_RIGHT = (-0.17, 0.07)
NOISE_SD_M = 0.01
OFFSET_M = 0.02
# The offset sweep runs at every table direction for both feet (issue 19: "a sweep of
# true-vs-perceived offsets per direction"); the update case at three of them.
OFFSET_TARGETS = list(range(-90, 91, 15))
UPDATE_TARGETS = [-45, 0, 45]
# The foot each update direction is kicked with: the right foot where the planner gives it one
# (exp_direction.motion_for names a motion), else the left (bk_kick_choose_motion_foot).
UPDATE_FRAMES = 5
GOAL_AREA_CM2 = 60.0
# The motion files the planner's box and the firmware read (--motions; None: motions/).
MOTIONS_DIR = None


def tolerance_deg(target):
    return 10.0 if abs(target) <= 45 else 15.0


def box_contains(reg, target_deg, x, y):
    th = math.radians(target_deg)
    dx, dy = x - reg["kick_position"][0], y - reg["kick_position"][1]
    a = dx * math.cos(th) + dy * math.sin(th)
    b = -dx * math.sin(th) + dy * math.cos(th)
    e = 5e-5  # the planner's box tolerance (BK_PLAN_REGION_EPS_M)
    return -reg["back"] - e <= a <= reg["forward"] + e and -reg["right"] - e <= b <= reg["left"] + e


def grid_area(reg, target_deg, foot):
    """Accepted area, cm^2: 1 cm grid points of the approach box inside the planner's box."""
    ylo, yhi = APPROACH_Y_RIGHT if foot == "right" else (-APPROACH_Y_RIGHT[1], -APPROACH_Y_RIGHT[0])
    n = 0
    for ix in range(int(round(APPROACH_X[0] * 100)), int(round(APPROACH_X[1] * 100)) + 1):
        for iy in range(int(round(ylo * 100)), int(round(yhi * 100)) + 1):
            if box_contains(reg, target_deg, ix / 100.0, iy / 100.0):
                n += 1
    return n


def inward_deg(foot, target_deg):
    """The direction as the right foot's: + inward (to the left for the right foot, to the
    right for the left foot)."""
    return int(round(target_deg if foot == "right" else -target_deg))


def draw_ball(reg, target_deg, foot, rng):
    """A ball uniform over the planner's box (kick frame: u along the target, w across it,
    + inward), redrawn (up to 50 times) where nao_sim cannot place it (on a stand-pose foot).
    The draws depend on the foot only through the mirror: the left foot's ball for target -t
    is the right foot's for +t with y negated (when the boxes are mirror images)."""
    th = math.radians(target_deg)
    inward_left = foot == "right"  # +v (left of the kick line) is inward for the right foot
    w_in = reg["left"] if inward_left else reg["right"]
    w_out = reg["right"] if inward_left else reg["left"]
    for _ in range(50):
        u = -reg["back"] + (reg["back"] + reg["forward"]) * rng.uniform()
        w = -w_out + (w_in + w_out) * rng.uniform()
        v = w if inward_left else -w
        x = reg["kick_position"][0] + u * math.cos(th) - v * math.sin(th)
        y = reg["kick_position"][1] + u * math.sin(th) + v * math.cos(th)
        if exp_direction.clear_of_feet(x, y):
            break
    return (round(x, 6), round(y, 6))


APPROACH_Y_EITHER = (APPROACH_Y_RIGHT[0], -APPROACH_Y_RIGHT[0])  # both feet's approach boxes


def _in_either(regs, target_deg, x, y):
    return any(r is not None and box_contains(r, target_deg, x, y) for r in regs)


def either_grid_area(regs, target_deg):
    """cm^2: 1 cm grid points of both feet's approach box inside either foot's box."""
    n = 0
    for ix in range(int(round(APPROACH_X[0] * 100)), int(round(APPROACH_X[1] * 100)) + 1):
        for iy in range(int(round(APPROACH_Y_EITHER[0] * 100)), int(round(APPROACH_Y_EITHER[1] * 100)) + 1):
            n += _in_either(regs, target_deg, ix / 100.0, iy / 100.0)
    return n


def draw_either_ball(regs, target_deg, rng):
    """A ball uniform over the union of the feet's boxes inside both feet's approach box (where
    a walk that aims for either foot's box leaves it), clear of the stand-pose feet; None when
    the union holds no such point."""
    for _ in range(5000):
        x = APPROACH_X[0] + (APPROACH_X[1] - APPROACH_X[0]) * rng.uniform()
        y = APPROACH_Y_EITHER[0] + (APPROACH_Y_EITHER[1] - APPROACH_Y_EITHER[0]) * rng.uniform()
        if _in_either(regs, target_deg, x, y) and exp_direction.clear_of_feet(x, y):
            return (round(x, 6), round(y, 6))
    return None


def _deviation(o):
    d = o.get("ball_direction_deg")
    if d is None:
        return None
    return (d - o["target_direction_deg"] + 180.0) % 360.0 - 180.0


def _spec(name, foot, target, ball, seed, sim_args):
    return {"name": name, "scenario": "kick", "motion": "kick", "foot": foot, "ball": ball,
            "target_angle_deg": float(target), "balance": True, "seed": seed, "timeout": 120.0,
            "sim_args": sim_args}


def _summ(rs, target):
    acc = [r for r in rs if r["outcome"] and r["outcome"].get("request_state") in ("done", "aborted")]
    devs = [_deviation(r["outcome"]) for r in acc]
    within = sum(1 for d in devs if d is not None and abs(d) <= tolerance_deg(target))
    dists = [r["outcome"].get("ball_distance_m", 0.0) for r in acc]
    falls = sum(1 for r in rs if r["outcome"] and r["outcome"].get("fell"))
    errors = sum(1 for r in rs if r["error"] and not (r["outcome"] and r["outcome"].get("request_state") == "refused"))
    # the legs met in the physics (nao_sim legs_contact_*: the model's leg geoms collide)
    legs = [r["outcome"] for r in rs if r["outcome"] and (r["outcome"].get("legs_contact_frames") or 0) > 0]
    return {"trials": len(rs), "accepted": len(acc), "within": within, "falls": falls,
            "legs_touched": len(legs),
            "legs_depth_max_mm": max((o.get("legs_contact_depth_max_m", 0.0) * 1000 for o in legs), default=0.0),
            "errors": errors,
            "distance_mean_m": float(np.mean(dists)) if dists else None,
            "distance_sd_m": float(np.std(dists)) if dists else None,
            "deviation_abs_max_deg": max((abs(d) for d in devs if d is not None), default=None)}


def run_table(trials, feet, targets, work, kw):
    rows, specs = [], []
    for foot in feet:
        for tgt in targets:
            reg = exp_direction.region("kick", foot, tgt, motions_dir=MOTIONS_DIR)
            row = {"foot": foot, "target_deg": tgt, "region": reg}
            if reg["refused"]:
                row["area_cm2"] = 0
                rows.append(row)
                continue
            row["area_cm2"] = grid_area(reg, tgt, foot)
            row["box_cm2"] = round((reg["back"] + reg["forward"]) * (reg["left"] + reg["right"]) * 1e4, 1)
            # Paired feet: the same draws (and nao_sim seeds) for a direction and its mirror
            # image, so the left foot's cell is the right foot's with the balls mirrored.
            inward = inward_deg(foot, tgt)
            rng = np.random.RandomState(9000 + inward + 90)
            row["names"] = []
            for k in range(trials):
                b = draw_ball(reg, tgt, foot, rng)
                name = "reg_%s_%+03d_%02d" % (foot, tgt, k)
                row["names"].append(name)
                specs.append(_spec(name, foot, tgt, b, 90000 + 10 * (inward + 90) + k,
                                   ["--ball-noise", "%g" % NOISE_SD_M]))
            rows.append(row)
    rs = {r["name"]: r for r in sil_run.run_batch(specs, os.path.join(work, "table"), **kw)} if specs else {}
    for row in rows:
        names = row.pop("names", [])
        if names:
            row["sil"] = _summ([rs[n] for n in names], row["target_deg"])
            row["balls"] = [{"ball": rs[n]["spec"]["ball"],
                             "state": (rs[n]["outcome"] or {}).get("request_state"),
                             "fell": bool((rs[n]["outcome"] or {}).get("fell")),
                             "deviation_deg": _deviation(rs[n]["outcome"]) if rs[n]["outcome"] else None}
                            for n in names]
    return rows


def run_either(trials, targets, work, kw):
    rows, specs = [], []
    for tgt in targets:
        regs = []
        for foot in FEET:
            reg = exp_direction.region("kick", foot, tgt, motions_dir=MOTIONS_DIR)
            regs.append(None if reg["refused"] else reg)
        row = {"target_deg": tgt, "area_cm2": either_grid_area(regs, tgt), "names": []}
        rng = np.random.RandomState(9500 + tgt + 90)
        for k in range(trials):
            b = draw_either_ball(regs, tgt, rng)
            if b is None:
                break
            name = "eit_%+03d_%02d" % (tgt, k)
            row["names"].append(name)
            specs.append(_spec(name, "either", tgt, b, 95000 + 10 * (tgt + 90) + k,
                               ["--ball-noise", "%g" % NOISE_SD_M]))
        rows.append(row)
    rs = {r["name"]: r for r in sil_run.run_batch(specs, os.path.join(work, "either"), **kw)}
    for row in rows:
        names = row.pop("names")
        row["sil"] = _summ([rs[n] for n in names], row["target_deg"])
        feet = [(rs[n]["outcome"] or {}).get("kicked_with") for n in names]
        row["sil"]["right_foot"] = feet.count("right")
        row["sil"]["left_foot"] = feet.count("left")
    return rows


def _offsets():
    return [(OFFSET_M * math.cos(math.radians(a)), OFFSET_M * math.sin(math.radians(a))) for a in range(0, 360, 45)]


def run_offsets(cells, work, kw, updates=False):
    """cells: (foot, target deg) pairs, in the order of the table's rows."""
    rows, specs = [], []
    for foot, tgt in cells:
        reg = exp_direction.region("kick", foot, tgt, motions_dir=MOTIONS_DIR)
        if reg["refused"]:
            continue
        names = []
        for k, (dx, dy) in enumerate(_offsets()):
            name = "%s_%s_%+03d_%d" % ("upd" if updates else "off", foot, tgt, k)
            args = ["--ball-noise", "0", "--ball-offset", "%.4f,%.4f" % (dx, dy)]
            if updates:
                args += ["--ball-updates", str(UPDATE_FRAMES)]
            specs.append(_spec(name, foot, tgt, tuple(reg["kick_position"]), 7 + k, args))
            names.append((name, dx, dy))
        rows.append({"foot": foot, "target_deg": tgt, "names": names})
    rs = {r["name"]: r for r in sil_run.run_batch(specs, os.path.join(work, "update" if updates else "offset"), **kw)}
    for row in rows:
        names = row.pop("names")
        row["sil"] = _summ([rs[n] for n, _, _ in names], row["target_deg"])
        row["cases"] = [{"offset_m": [dx, dy], "state": (rs[n]["outcome"] or {}).get("request_state"),
                         "fell": bool((rs[n]["outcome"] or {}).get("fell")),
                         "updates": (rs[n]["outcome"] or {}).get("ball_updates"),
                         "deviation_deg": _deviation(rs[n]["outcome"]) if rs[n]["outcome"] else None,
                         "error": rs[n]["error"]}
                        for n, dx, dy in names]
        if updates:
            row["sil"]["within_10"] = sum(1 for c in row["cases"] if c["deviation_deg"] is not None and abs(c["deviation_deg"]) <= 10)
    return rows


def _f(v, fmt="%.2f"):
    return "-" if v is None else fmt % v


def either_foot_table(table):
    """Per direction the foot whose box covers more of the approach grid: what a request with
    kicking_foot FOOT_EITHER (docs/runtime.md "Either foot") or a behaviour that picks the foot
    can use; directions measured for one foot only are left out."""
    by = {}
    for r in table:
        reg = r["region"]
        cell = (0.0, 0, "-") if reg["refused"] else (r.get("box_cm2") or 0.0, r["area_cm2"], reg.get("motion", "-"))
        by.setdefault(r["target_deg"], {})[r["foot"]] = cell
    rows = [(t, f) for t, f in sorted(by.items()) if len(f) == 2]
    if not rows:
        return []
    out = ["## Either foot", "",
           "Per direction the foot whose box covers more of its approach grid (the other foot kicks",
           "the directions 30-74.5 deg outward: refused above); box cm^2 (grid cm^2). Goal >= %g cm^2." % GOAL_AREA_CM2, "",
           "| target deg | right | left | best |", "|---|---|---|---|"]
    met = 0

    def cell_text(c):
        return "refused" if c[2] == "-" else "%s %.1f (%d)" % (c[2], c[0], c[1])

    for t, f in rows:
        best = f["right"] if f["right"][1] >= f["left"][1] else f["left"]
        met += best[0] >= GOAL_AREA_CM2
        out.append("| %+d | %s | %s | %.1f (%d) |" % (t, cell_text(f["right"]), cell_text(f["left"]), best[0], best[1]))
    out += ["", "Best box >= %g cm^2 in %d of %d directions." % (GOAL_AREA_CM2, met, len(rows)), ""]
    return out


def markdown(res):
    out = ["# Kick region (issue 19)", "",
           "Generated by `tools/exp_region.py` (`make experiments ONLY=region`). The planner's box is",
           "`bezkick-motion region --motion kick --foot F --direction D` (exactly the balls the planner",
           "accepts). Area: 1 cm grid points of the approach box (x 0.10-0.25 m, y -0.17..+0.07 m right",
           "foot, mirrored left) inside the box; goal >= %g cm^2 per cell." % GOAL_AREA_CM2, ""]
    if "table" in res:
        n = res.get("trials_per_cell")
        out += ["## Region table", "",
                "SIL: %s balls per cell drawn uniformly over the box (the same draws for a direction and its" % n,
                "mirror image on the other foot), perception noise %g cm sd (nao_sim" % (NOISE_SD_M * 100),
                "`--ball-noise`); accepted = not refused by the planner (noise moves some balls out); within",
                "= of the accepted, the ball within 10 deg (|target| <= 45) or 15 deg of the target; legs",
                "touched = trials in which nao_sim's leg geoms collided (the swing leg met the standing one",
                "in the physics; `legs_contact_*` in its outcome), with the deepest contact in mm.", "",
                "| foot | target deg | motion | box cm^2 | area on grid cm^2 | centre (m) | accepted | within | distance m | falls | legs touched (deepest mm) |",
                "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in res["table"]:
            reg = r["region"]
            if reg["refused"]:
                out.append("| %s | %+d | - | refused: %s | 0 | - | - | - | - | - | - |" % (r["foot"], r["target_deg"], reg["reason"]))
                continue
            s = r.get("sil", {})
            out.append("| %s | %+d | %s | %s | %d | (%.3f, %.3f) | %s/%s | %s/%s | %s +/- %s | %s | %s (%.1f) |" % (
                r["foot"], r["target_deg"], reg.get("motion", ""), r.get("box_cm2"), r["area_cm2"],
                reg["kick_position"][0], reg["kick_position"][1], s.get("accepted"), s.get("trials"),
                s.get("within"), s.get("accepted"), _f(s.get("distance_mean_m")), _f(s.get("distance_sd_m")),
                s.get("falls"), s.get("legs_touched", "-"), s.get("legs_depth_max_mm", 0.0)))
        out.append("")
        out += either_foot_table(res["table"])
    if "either" in res:
        n = res.get("trials_per_either_cell")
        out += ["## Either foot in SIL", "",
                "kicking_foot FOOT_EITHER: the firmware picks the foot whose box holds the ball (docs/runtime.md",
                "\"Either foot\"). Area: 1 cm grid points of both feet's approach box (x 0.10-0.25 m, y -0.17..+0.17 m)",
                "inside either foot's box. SIL: %s balls per direction drawn uniformly over that union, perception" % n,
                "noise %g cm sd; accepted = not refused (the noise moves some balls out); within as in the table." % (NOISE_SD_M * 100), "",
                "| target deg | area on grid cm^2 | accepted | within | right / left foot | distance m | falls | legs touched (deepest mm) |",
                "|---|---|---|---|---|---|---|---|"]
        met = 0
        for r in res["either"]:
            s = r["sil"]
            met += r["area_cm2"] >= GOAL_AREA_CM2
            out.append("| %+d | %d | %s/%s | %s/%s | %s / %s | %s +/- %s | %s | %s (%.1f) |" % (
                r["target_deg"], r["area_cm2"], s["accepted"], s["trials"], s["within"], s["accepted"],
                s["right_foot"], s["left_foot"], _f(s.get("distance_mean_m")), _f(s.get("distance_sd_m")),
                s["falls"], s["legs_touched"], s["legs_depth_max_mm"]))
        out += ["", "Area >= %g cm^2 in %d of %d directions." % (GOAL_AREA_CM2, met, len(res["either"])), ""]
    for key, title, note in (("offset", "Offset sweep", "true ball at the region's centre, perceived %g cm off in 8 directions (0, 45, .. 315 deg), no other noise" % (OFFSET_M * 100)),
                             ("update", "Online updates", "as the offset sweep, with the request re-sent every %d frames while the kick runs (fresh perception, no offset)" % UPDATE_FRAMES)):
        if key not in res:
            continue
        out += ["## " + title, "", note + ".", "",
                "| foot | target deg | accepted | within tolerance | falls | worst deviation deg | per offset (deg off; r = refused) |",
                "|---|---|---|---|---|---|---|"]
        for r in res[key]:
            s = r["sil"]
            per = " ".join("r" if c["state"] == "refused" else ("F" if c["fell"] else _f(c["deviation_deg"], "%+.0f"))
                           for c in r["cases"])
            out.append("| %s | %+d | %d/%d | %d | %d | %s | %s |" % (r["foot"], r["target_deg"], s["accepted"], s["trials"],
                                                                    s["within"], s["falls"],
                                                                    _f(s["deviation_abs_max_deg"], "%.1f"), per))
        out.append("")
    return "\n".join(out) + "\n"


def plot(res, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    for ax, foot in zip(axes, FEET):
        for fy in (0.05, -0.05):  # stand-pose soles (bk_robot_model: toe 114, heel 48 mm)
            inner, outer = 0.038, 0.048
            lo = fy - (inner if fy > 0 else outer)
            ax.add_patch(Rectangle((-0.048, lo), 0.162, inner + outer, fill=False, color="k"))
        ylo, yhi = APPROACH_Y_RIGHT if foot == "right" else (-APPROACH_Y_RIGHT[1], -APPROACH_Y_RIGHT[0])
        ax.add_patch(Rectangle((APPROACH_X[0], ylo), APPROACH_X[1] - APPROACH_X[0], yhi - ylo, fill=False,
                               ls="--", color="grey"))
        cmap = plt.get_cmap("viridis")
        for r in res.get("table", []):
            if r["foot"] != foot or r["region"]["refused"]:
                continue
            reg, th = r["region"], math.radians(r["target_deg"])
            c = cmap((r["target_deg"] + 90) / 180.0)
            pts = []
            for a, b in ((-reg["back"], -reg["right"]), (reg["forward"], -reg["right"]),
                         (reg["forward"], reg["left"]), (-reg["back"], reg["left"])):
                pts.append((reg["kick_position"][0] + a * math.cos(th) - b * math.sin(th),
                            reg["kick_position"][1] + a * math.sin(th) + b * math.cos(th)))
            ax.add_patch(Polygon(pts, closed=True, fill=False, color=c))
            ax.annotate("%+d" % r["target_deg"], reg["kick_position"], fontsize=6, color=c)
            for bl in r.get("balls", []):
                col = ("red" if bl["fell"] else "grey" if bl["state"] == "refused" else
                       "green" if bl["deviation_deg"] is not None and abs(bl["deviation_deg"]) <= tolerance_deg(r["target_deg"]) else "orange")
                ax.plot(bl["ball"][0], bl["ball"][1], ".", color=col, ms=3)
        ax.set_aspect("equal")
        ax.set_xlim(-0.15, 0.30)
        ax.set_ylim(-0.30, 0.30)
        ax.set_title("%s foot: planner boxes per target (-90..90 deg); balls: green within, orange off, grey refused, red fell" % foot, fontsize=7)
        ax.set_xlabel("x forward, m")
        ax.set_ylabel("y left, m")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(only, trials, out_dir, work, kw, feet=None, targets=None):
    try:
        os.nice(10)
    except OSError:
        pass
    trials = trials or 10
    # --targets / --feet narrow the offset sweep too (default: every table direction, both feet)
    offset_targets = targets if targets is not None else OFFSET_TARGETS
    offset_feet = feet or FEET
    feet = feet or FEET
    targets = targets if targets is not None else TARGETS
    res_path = os.path.join(out_dir, "region.json")
    res = {}
    if only and os.path.exists(res_path):
        with open(res_path) as f:
            res = json.load(f)
    if only in (None, "table"):
        res["table"] = run_table(trials, feet, targets, work, kw)
        res["trials_per_cell"] = trials
    if only in (None, "offset"):
        res["offset"] = run_offsets([(f, t) for f in offset_feet for t in offset_targets], work, kw)
    if only in (None, "either"):
        res["either"] = run_either(trials, targets, work, kw)
        res["trials_per_either_cell"] = trials
    if only in (None, "update"):
        res["update"] = run_offsets([("right" if exp_direction.motion_for("kick", t, "right", motions_dir=MOTIONS_DIR)
                                      is not None else "left", t) for t in UPDATE_TARGETS], work, kw, updates=True)
    os.makedirs(out_dir, exist_ok=True)
    with open(res_path, "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
    md = markdown(res)
    with open(os.path.join(out_dir, "region.md"), "w") as f:
        f.write(md)
    if "table" in res:
        plot(res, os.path.join(out_dir, "region.png"))
    return md


def run_probe(targets, work, kw, along=range(-20, 41, 10), across=range(-40, 21, 10), foot="right",
              motions_dir=None, touch=False):
    """The box probe (how BK_PLAN_TOE_* were measured): balls on a 10 mm grid around the
    region's centre (along the kick line x across it, mm), no perception noise, with a firmware
    whose planner box is large (build it with the BK_PLAN_REGION_* overrides, see --probe).
    Prints a table per target: distance m / deviation deg, F fell, a aborted, r refused
    (probe_cell; touch: the legs' contact depth too)."""
    specs = []
    for tgt in targets:
        reg = exp_direction.region("kick", foot, tgt, tool=kw.pop("motion_tool", exp_direction.MOTION_TOOL),
                                   motions_dir=motions_dir)
        if reg["refused"]:
            continue
        th = math.radians(tgt)
        c = reg["kick_position"]
        for a in along:
            for b in across:
                x = c[0] + a / 1000.0 * math.cos(th) - b / 1000.0 * math.sin(th)
                y = c[1] + a / 1000.0 * math.sin(th) + b / 1000.0 * math.cos(th)
                sp = _spec("probe_%s_%+d_%+d_%+d" % (foot, tgt, a, b), foot, tgt, (round(x, 5), round(y, 5)), 3,
                           ["--ball-noise", "0"])
                sp.update({"a": a, "b": b})
                specs.append(sp)
    rs = sil_run.run_batch(specs, os.path.join(work, "probe"), **kw)
    lines = []
    for tgt in targets:
        cell = {(r["spec"]["a"], r["spec"]["b"]): r for r in rs if r["spec"]["target_angle_deg"] == tgt}
        if not cell:
            continue
        lines.append("target %+d deg (rows: along mm, columns: across mm, + = left of the kick line)" % tgt)
        w = 17 if touch else 11  # a cell's width (probe_cell)
        lines.append("      " + " ".join("%*d" % (w, b) for b in across))
        for a in along:
            row = [probe_cell(cell[(a, b)]["outcome"], touch) for b in across]
            lines.append("%5d " % a + " ".join("%*s" % (w, c) for c in row))
    return "\n".join(lines)


def probe_cell(o, touch=False):
    """One probe cell: F fell, a aborted without a fall (the capture step ended the kick), r
    refused or not placed, else distance m / deviation deg (+999: the ball not touched); with
    touch, " t" and the legs' deepest contact in the physics (mm) when they met (nao_sim
    legs_contact_*, the swing leg against the standing one)."""
    o = o or {}
    if o.get("fell"):
        return "F"
    if o.get("request_state") == "aborted":
        return "a"
    if o.get("request_state") != "done":
        return "r"
    d = _deviation(o)
    c = "%4.1f/%+5.1f" % (o.get("ball_distance_m") or 0.0, d if d is not None else 999)
    if touch and (o.get("legs_contact_frames") or 0) > 0:
        c += " t%.1f" % ((o.get("legs_contact_depth_max_m") or 0.0) * 1000.0)
    return c


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes="0 done, 2 usage or a trial could not run")
    ap.add_argument("--only", choices=["table", "offset", "update", "either"])
    ap.add_argument("--trials", type=int, help="SIL balls per table cell (default 10)")
    ap.add_argument("--feet", help="comma-separated feet (default right,left; the probe: right)")
    ap.add_argument("--targets", help="comma-separated target directions, deg (default -90..90 step 15)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments", "region"))
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--probe", metavar="BUILD",
                    help="the box probe against a firmware built with a large planner box in BUILD, e.g. "
                    "make BUILD=build/probe CFLAGS_host='-O2 -g -ffp-contract=off "
                    "-DBK_PLAN_REGION_BACK_M=0.04f -DBK_PLAN_REGION_FORWARD_M=0.04f "
                    "-DBK_PLAN_REGION_SIDE_M=0.04f' build/probe/bin/bezkickd build/probe/bin/bezkick-motion")
    ap.add_argument("--along", default="-20,40,10", metavar="LO,HI,STEP",
                    help="the probe's grid along the kick line, mm (default -20,40,10)")
    ap.add_argument("--across", default="-40,20,10", metavar="LO,HI,STEP",
                    help="the probe's grid across it, mm, + left of the kick line (default -40,20,10)")
    ap.add_argument("--touch", action="store_true",
                    help="the probe's cells also give the legs' deepest contact in the physics, mm (\" t1.5\")")
    ap.add_argument("--motions", metavar="DIR",
                    help="the motion files the firmware and the planner's box read (default motions/), "
                    "e.g. a copy with a motion's region box opened for the probe, or the boxes before a change")
    ap.add_argument("--planner-only", action="store_true",
                    help="the table's planner columns only (no SIL): print and exit")
    a = ap.parse_args(argv)
    a.feet_given = a.feet is not None
    feet = [f for f in (a.feet or ",".join(FEET)).split(",") if f]
    targets = [int(t) for t in a.targets.split(",")] if a.targets else None
    if a.planner_only:
        for foot in feet:
            for t in targets if targets is not None else TARGETS:
                reg = exp_direction.region("kick", foot, t, motions_dir=os.path.abspath(a.motions) if a.motions else None)
                if reg["refused"]:
                    print("%-5s %+4d refused: %s" % (foot, t, reg["reason"]))
                else:
                    print("%-5s %+4d %-12s area %3d cm2 (box %.1f cm2) centre (%.3f, %.3f)" % (
                        foot, t, reg.get("motion", ""), grid_area(reg, t, foot),
                        (reg["back"] + reg["forward"]) * (reg["left"] + reg["right"]) * 1e4,
                        reg["kick_position"][0], reg["kick_position"][1]))
        return 0
    kw = {"jobs": a.jobs or sil_run.default_jobs()}
    if a.motions and not a.probe:
        global MOTIONS_DIR
        MOTIONS_DIR = os.path.abspath(a.motions)
        kw["firmware_cmd"] = sil_run.firmware_argv(motions_dir=MOTIONS_DIR)
    sil_run.install_signal_handlers()
    try:
        return _run_main(a, kw, feet, targets)
    except sil_run.SilError as e:
        print("exp_region: %s" % e, file=sys.stderr)
        return 2


def _run_main(a, kw, feet, targets):
    if a.probe:
        fw_kw = {"motions_dir": os.path.abspath(a.motions)} if a.motions else {}
        kw["firmware_cmd"] = sil_run.firmware_argv(firmware_bin=os.path.join(a.probe, "bin", "bezkickd"), **fw_kw)
        kw["motion_tool"] = os.path.join(a.probe, "bin", "bezkick-motion")
        tool = kw["motion_tool"]
        out = []
        def grid(v):
            lo, hi, step = (int(x) for x in v.split(","))
            return range(lo, hi + 1, step)
        for t in (targets if targets is not None else [0, 15, -15]):
            kw["motion_tool"] = tool
            for foot in feet if a.feet_given else ["right"]:
                out.append(("%s foot: " % foot if a.feet_given else "") +
                           run_probe([t], a.work, kw, along=grid(a.along), across=grid(a.across), foot=foot,
                                     motions_dir=a.motions, touch=a.touch))
        print("\n".join(out))
        return 0
    print(run(a.only, a.trials, a.out, a.work, kw, feet, targets))
    return 0


if __name__ == "__main__":
    sys.exit(main())
