#!/usr/bin/python3
"""The paper's section 5 in SIL: bezkickd against nao_sim, trials in a private network namespace.

    tools/experiments.py [--only straight|side|mirrored|pendulum|validation] [--trials N]
                         [--jobs N] [--out DIR]

Writes DIR/results.md, DIR/results.json and DIR/results_*.png (DIR = docs by default). With
--only, the other experiments' sections of an existing results.json are kept. Every trial is
seeded (CONFIG below), so a second run writes the same files; wall-clock figures (real-time
factor, duration) go to build/experiments/timing.json only. Keys: docs/experiments.md.
--jobs N (default: JOBS from the environment, else the number of cores) runs N trials side by
side, each pair of processes in its own network namespace; the results are the same for any N.
"""

import argparse
import json
import math
import os
import shlex
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import exp_direction  # noqa: E402
import sil_run  # noqa: E402
import sil_stats  # noqa: E402
import sil_trace  # noqa: E402
import sim_validation  # noqa: E402

ROOT = sil_run.ROOT
SCHEMA = "bezkick-results/1"
EXPERIMENTS = ("straight", "side", "mirrored", "pendulum", "validation", "direction")
# Run by main() after these, in their own module and files (docs/balance.md): the pendulum from
# every side, the toppling masses and the sensor-fault table (issue 12, tools/exp_balance.py).
EXTRA_EXPERIMENTS = ("balance", "region")  # region: tools/exp_region.py (issue 19), docs/region.md

CONFIG = {
    "motion": "kick",  # the firmware chooses (exp_direction.motion_for): kick_long, kick_forward, kick_side, kick_inside, kick_cross
    "kick_trials": 25,
    "pendulum_trials": 10,
    # Seeds: the ball box draws and each trial's nao_sim --seed (base + trial index).
    "seeds": {"straight": 1000, "side": 2000, "mirrored": 3000,
              "pendulum_balance_on": 4000, "pendulum_balance_off": 5000},
    # Kick position box around the motion's nominal ball (robot frame, m): uniform in
    # [-dx, dx] x [-dy, dy], as where a robot ends up after walking to the ball.
    "ball_box_m": {"dx": 0.02, "dy": 0.02},
    # Pendulum: trial length and the band the gyro error must stay inside to count as
    # compensated (rad/s, about the torso y axis: the hit comes from behind).
    "pendulum_duration_s": 12.0,
    "gyro_band_rad_s": 0.1,
    "gyro_axis": "y",
    "trial_timeout_s": 180.0,
}

# Fallback when the motion file cannot be read: ball in front of the right foot, centre one
# radius above the ground, the standing sole being 230 mm below the hip midpoint (NAO_FACTS.md).
DEFAULT_NOMINAL_BALL = (0.15, -0.05, -0.23 + 0.0325)
# The side arm kicks with the right foot to its outer side (kick_side, the outside of the foot,
# issue 19; inward side kicks are the inner-side kicks kick_inside / kick_cross, docs/engine.md
# "Which motion").
SIDE_TARGET_DEG = -90.0



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def _nominal_ball_xyz(motion_name):
    """(x, y, z) of the motion file's nominal ball and where it came from."""
    path = os.path.join(ROOT, "motions", exp_direction.motion_for(motion_name, 0.0) + ".json")
    try:
        with open(path) as f:
            m = json.load(f)
        for key in ("nominal_ball", "nominal_ball_position", "ball"):
            v = m.get(key)
            if isinstance(v, dict):
                v = [v.get("x"), v.get("y"), v.get("z")]
            if isinstance(v, list) and len(v) >= 2 and all(isinstance(c, (int, float)) for c in v[:2]):
                z = float(v[2]) if len(v) > 2 and isinstance(v[2], (int, float)) else DEFAULT_NOMINAL_BALL[2]
                return (float(v[0]), float(v[1]), z), "%s:%s" % (os.path.relpath(path, ROOT), key)
    except (OSError, ValueError, AttributeError):
        pass
    return DEFAULT_NOMINAL_BALL, "default"


def nominal_ball(motion_name, foot):
    """The motion file's nominal ball (x, y), mirrored (y negated) for the left foot."""
    xyz, source = _nominal_ball_xyz(motion_name)
    xy = (xyz[0], xyz[1]) if foot != "left" else (xyz[0], -xyz[1])
    return xy, source


def aim_ball(motion_name, foot, target_deg=0.0):
    """Where a behaviour aims the ball for this motion, foot and direction: the middle of the
    planner's box (`bezkick-motion region`; kick_long's measured straight box reaches 20 mm
    behind its nominal ball and 50 mm beyond, docs/tuning.md), the nominal ball when the
    planner refuses the direction."""
    reg = exp_direction.region(motion_name, foot, target_deg)
    if reg["refused"]:
        return nominal_ball(motion_name, foot)[0]
    th = math.radians(target_deg)
    du, dv = (reg["forward"] - reg["back"]) / 2.0, (reg["left"] - reg["right"]) / 2.0
    return (round(reg["kick_position"][0] + du * math.cos(th) - dv * math.sin(th), 6),
            round(reg["kick_position"][1] + du * math.sin(th) + dv * math.cos(th), 6))


def nominal_ball_z(motion_name):
    return _nominal_ball_xyz(motion_name)[0][2]


def kick_specs(name, n, seed, foot, target_deg, nominal, box, motion, timeout):
    """n kick trials with ball positions drawn uniformly from the box around nominal."""
    rng = np.random.RandomState(seed)
    specs = []
    for k in range(n):
        dx = float(rng.uniform(-box["dx"], box["dx"]))
        dy = float(rng.uniform(-box["dy"], box["dy"]))
        specs.append({"name": "%s_%02d" % (name, k), "scenario": "kick", "motion": motion,
                      "foot": foot, "ball": (round(nominal[0] + dx, 6), round(nominal[1] + dy, 6)),
                      "target_angle_deg": float(target_deg), "balance": True, "seed": seed + k,
                      "timeout": timeout})
    return specs


def pendulum_specs(n, seed, balance, duration, timeout):
    tag = "on" if balance else "off"
    return [{"name": "pendulum_%s_%02d" % (tag, k), "scenario": "pendulum", "balance": balance,
             "seed": seed + k, "duration": duration, "timeout": timeout} for k in range(n)]


# --------------------------------------------------------------------------- analysis

def kick_trial_record(r):
    o = r["outcome"] or {}
    rec = {"name": r["name"], "seed": r["spec"]["seed"], "ball_true_m": list(r["spec"]["ball"]),
           "error": r["error"], "fell": o.get("fell"),
           "ball_direction_deg": o.get("ball_direction_deg"),
           "target_direction_deg": o.get("target_direction_deg"),
           "ball_distance_m": o.get("ball_distance_m"),
           "max_torso_tilt_deg": o.get("max_torso_tilt_deg")}
    for k in ("ball_perceived", "perceived_ball", "ball_perceived_m"):
        if k in o:
            rec["ball_perceived_m"] = o[k]
    try:
        rec["signed_deviation_deg"] = sil_stats.signed_deviation_deg(o)
    except (KeyError, ValueError):
        rec["signed_deviation_deg"] = None
    return rec


REQUEST_OUT_OF_REGION = -6  # engine_status_t: the planner refused the (perceived) ball


def refused_by_planner(r):
    """A trial whose request the planner refused (the perception noise carried the ball out of
    the region): not a runner error, counted apart."""
    o = r.get("outcome") or {}
    return o.get("request_result") == REQUEST_OUT_OF_REGION


def analyze_kick(results):
    ok = [r for r in results if r["error"] is None and r["outcome"] is not None]
    s = sil_stats.kick_summary([r["outcome"] for r in ok])
    s.pop("realtime_factor")  # wall clock: timing.json only, so results.json is reproducible
    s["refused"] = sum(1 for r in results if refused_by_planner(r))
    s["errors"] = len(results) - len(ok) - s["refused"]
    s["per_trial"] = [kick_trial_record(r) for r in results]
    return s


def gyro_error_series(trace, axis):
    """Measured gyro about the axis minus the reference. The robot stands on one leg with no
    motion running, so the reference angular velocity is 0 (as in the paper's 5.2)."""
    g = sil_trace.find(trace, "gyro_meas_" + axis)
    if g is None:
        raise ValueError("trace has no measured gyro about %s (columns: %s)"
                         % (axis, ", ".join(sorted(trace))))
    return [0.0 if math.isnan(v) else v for v in g]


def impact_index(outcome, trace):
    """The frame of the hit: from the outcome (impact_time_s / impact_frame) or the trace's
    contact column; None when neither says (then the first frame outside the band is used)."""
    t = sil_trace.find(trace, "t")
    fr = trace.get("frame")
    imp = outcome.get("impact_frame")
    if isinstance(imp, int) and imp >= 0:
        if fr is not None and imp in fr:
            return fr.index(imp)  # the trace's frame column is the sensor sequence number
        return imp
    it = outcome.get("impact_time_s", outcome.get("pendulum_impact_time_s"))
    if isinstance(it, (int, float)) and t is not None:
        return int(np.argmin(np.abs(np.asarray(t) - it)))
    c = sil_trace.find(trace, "pendulum_contact")
    if c is not None:
        return sil_trace.first_index(c, lambda v: v > 0.5)
    return None


def analyze_pendulum_trial(r, band, axis):
    o = r["outcome"] or {}
    rec = {"name": r["name"], "seed": r["spec"]["seed"], "balance": r["spec"]["balance"],
           "error": r["error"], "fell": o.get("fell"), "max_torso_tilt_deg": o.get("max_torso_tilt_deg"),
           "compensation_frames": None, "impact_frame": None, "fall_frame": None}
    series = None
    if r["error"] is None and os.path.exists(r["trace"]):
        tr = sil_run.read_trace(r["trace"])
        err = gyro_error_series(tr, axis)
        imp = impact_index(o, tr)
        frames, imp = sil_stats.compensation_frames(err, band, imp)
        rec["impact_frame"] = imp
        if not o.get("fell"):
            rec["compensation_frames"] = frames
        else:
            ft = o.get("fall_time_s")
            t = sil_trace.find(tr, "t")
            if isinstance(ft, (int, float)) and t is not None:
                fi = int(np.argmin(np.abs(np.asarray(t) - ft)))
            else:
                tilt = sil_trace.find(tr, "torso_tilt_deg")
                fi = sil_trace.first_index(tilt, lambda v: v > 45.0) if tilt is not None else None
            if fi is not None and imp is not None:
                rec["fall_frame"] = fi - imp
        # The balancing joint (Fig. 5's orange line): the standing (left) leg's commanded hip
        # pitch (roll for axis x), relative to the frame of the hit. From the command, not the
        # trace's status columns: nao_sim logs the newest status, whose arrival races the
        # command, so those columns differ between identical runs.
        start = imp if imp is not None else 0
        hip = sil_trace.joint(tr, "cmd", "LHipPitch" if axis == "y" else "LHipRoll")
        off = None if hip is None else [v - hip[start] for v in hip]
        lo = max(0, start - 10)
        series = {"frames": list(range(lo - start, len(err) - start)), "error": err[lo:],
                  "joint": off[lo:] if off is not None else None, "fell": bool(o.get("fell")),
                  "label": r["name"]}
    return rec, series


def analyze_pendulum(results, band, axis):
    recs, series = [], []
    for r in results:
        rec, s = analyze_pendulum_trial(r, band, axis)
        recs.append(rec)
        if s is not None:
            series.append(s)
    ok = [x for x in recs if x["error"] is None]
    out = sil_stats.pendulum_summary(ok)
    out["errors"] = len(recs) - len(ok)
    out["per_trial"] = recs
    return out, series


# --------------------------------------------------------------------------- the table

def _fmt(v, nd=2):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    return "%.*f" % (nd, v)


def comparison(res):
    """Rows: key, label, paper, ours (text), target (text), met (True/False/None = no target)."""
    P = sil_stats.PAPER
    rows = []

    def row(key, label, paper, ours, target, met):
        rows.append({"key": key, "label": label, "paper": paper, "ours": ours, "target": target,
                     "met": met})

    st = res.get("straight")
    if st:
        dm, ds = st["deviation_deg"]["mean"], st["deviation_deg"]["std"]
        row("straight.deviation_deg.mean", "straight kick: mean deviation (deg)",
            "%.2f" % P["straight_deviation_mean_deg"], _fmt(dm), "<= 3.32",
            None if dm is None else dm <= P["straight_deviation_mean_deg"])
        row("straight.deviation_deg.std", "straight kick: std of deviation (deg)",
            "%.2f" % P["straight_deviation_std_deg"], _fmt(ds), "<= 2.11",
            None if ds is None else ds <= P["straight_deviation_std_deg"])
        row("straight.within_one_sigma", "straight kick: trials within mean +/- std",
            "16/25", "%s/%d" % (_fmt(st["within_one_sigma"]), st["deviation_deg"]["n"]), "-", None)
        ks = st["ks"]
        row("straight.ks.normal", "straight kick: KS normality at 0.05 (p)", "normal",
            "-" if ks["normal"] is None else "%s (p %.3f)" % ("normal" if ks["normal"] else "not normal",
                                                              ks["p_value"]), "-", None)
        row("straight.distance_m.mean", "straight kick: mean distance (m)",
            "%.3f" % P["straight_distance_mean_m"], _fmt(st["distance_m"]["mean"], 3), "-", None)
        row("straight.distance_m.std", "straight kick: std of distance (m)",
            "%.3f" % P["straight_distance_std_m"], _fmt(st["distance_m"]["std"], 3), "-", None)
        row("straight.falls", "straight kick: falls", "-", "%d/%d" % (st["falls"], st["trials"]),
            "0", st["falls"] == 0 and st["trials"] > 0)
        # Issue 11's goals for the straight kick.
        dmean, dstd = st["distance_m"]["mean"], st["distance_m"]["std"]
        row("straight.deviation_deg", "straight kick: mean / std deviation (issue 11)", "-",
            "%s / %s" % (_fmt(dm), _fmt(ds)), "<= 1.5 / <= 1.0",
            None if dm is None or ds is None else (dm <= 1.5 and ds <= 1.0))
        row("straight.distance_m", "straight kick: mean / std distance, m (issue 11)", "5.44 / 0.25",
            "%s / %s" % (_fmt(dmean), _fmt(dstd)), ">= 4.5 / <= 0.5",
            None if dmean is None or dstd is None else (dmean >= 4.5 and dstd <= 0.5))
    sd = res.get("side")
    if sd:
        m = sd["deviation_deg"]["mean"]
        row("side.deviation_deg.mean", "side kick (%g deg): mean deviation (deg)" % SIDE_TARGET_DEG, "-", _fmt(m),
            "< 10", None if m is None else m < 10.0)
        row("side.deviation_deg.std", "side kick (%g deg): std of deviation (deg)" % SIDE_TARGET_DEG, "-",
            _fmt(sd["deviation_deg"]["std"]), "-", None)
        row("side.distance_m.mean", "side kick (%g deg): mean distance (m)" % SIDE_TARGET_DEG, "-",
            _fmt(sd["distance_m"]["mean"], 3), "-", None)
        row("side.falls", "side kick: falls", "-", "%d/%d" % (sd["falls"], sd["trials"]), "0",
            sd["falls"] == 0 and sd["trials"] > 0)
    mi = res.get("mirrored")
    if mi:
        m = mi["deviation_deg"]["mean"]
        ref = st["deviation_deg"]["mean"] if st else None
        met = None
        if m is not None and ref is not None:
            met = abs(m - ref) <= 1.0 and mi["falls"] <= st["falls"]
        row("mirrored.deviation_deg.mean", "mirrored (left foot): mean deviation (deg)", "-",
            _fmt(m), "straight +/- 1" if ref is None else "%.2f +/- 1" % ref, met)
        row("mirrored.deviation_deg.std", "mirrored (left foot): std of deviation (deg)", "-",
            _fmt(mi["deviation_deg"]["std"]), "-", None)
        row("mirrored.distance_m.mean", "mirrored (left foot): mean distance (m)", "-",
            _fmt(mi["distance_m"]["mean"], 3), "-", None)
        row("mirrored.falls", "mirrored: falls", "-", "%d/%d" % (mi["falls"], mi["trials"]), "0",
            mi["falls"] == 0 and mi["trials"] > 0)
    di = res.get("direction")
    if di:
        g = di["goals"]
        for foot in ("right", "left"):
            v = g[foot]["within10_small"]
            row("direction.goals.%s.within10_small" % foot,
                "direction sweep, %s foot: within 10 deg for targets up to 45 deg either way (accepted)" % foot, "-",
                "%s of %d" % ("-" if v is None else "%.0f %%" % (100 * v), g[foot]["accepted_small"]),
                ">= 90 %", None if v is None else v >= 0.9)
            v = g[foot]["within15_large"]
            row("direction.goals.%s.within15_large" % foot,
                "direction sweep, %s foot: within 15 deg for 60-90 deg (accepted)" % foot, "-",
                "%s of %d" % ("-" if v is None else "%.0f %%" % (100 * v), g[foot]["accepted_large"]),
                ">= 80 %", None if v is None else v >= 0.8)
            row("direction.goals.%s.falls" % foot, "direction sweep, %s foot: falls" % foot, "-",
                "%d" % g[foot]["falls"], "0", g[foot]["falls"] == 0)
            refd = g[foot]["refused_directions"]
            other = g[foot].get("other_foot_directions", [])
            row("direction.goals.%s.refused_directions" % foot,
                "direction sweep, %s foot: directions refused (deg; but those the other foot kicks)" % foot, "-",
                (", ".join("%+d" % t for t in refd) or "none") +
                ("; the other foot's: %s" % ", ".join("%+d" % t for t in other) if other else ""),
                "none", not refd)
        unserved = g.get("unserved_directions", [])
        row("direction.goals.unserved_directions", "direction sweep: directions neither foot kicks (deg)", "-",
            ", ".join("%+d" % t for t in unserved) or "none", "none", not unserved)
        row("direction.goals.outside_refused", "balls outside the region refused with a reason", "-",
            "%d/%d" % (g["outside_refused"], g["outside_total"]), "100 %",
            g["outside_refused"] == g["outside_total"])
    pe = res.get("pendulum")
    if pe:
        on, off = pe["with_balance"], pe["without_balance"]
        row("pendulum.with_balance.falls", "pendulum with balancing: falls", "0/10",
            "%d/%d" % (on["falls"], on["trials"]), "0", on["falls"] == 0 and on["trials"] > 0)
        row("pendulum.without_balance.falls", "pendulum without balancing: falls", "10/10",
            "%d/%d" % (off["falls"], off["trials"]), "report", None)
        c = on["compensation_frames"]
        row("pendulum.with_balance.compensation_frames.mean",
            "pendulum with balancing: frames to compensate", "125",
            "-" if c["mean"] is None else "%.1f +/- %s (%d of %d)" % (
                c["mean"], _fmt(c["std"], 1), c["n"], on["trials"]), "report", None)
        c = off["compensation_frames"]
        row("pendulum.without_balance.compensation_frames.mean",
            "pendulum without balancing: frames to compensate", "- (fell)",
            "-" if c["mean"] is None else "%.1f +/- %s (%d of %d)" % (
                c["mean"], _fmt(c["std"], 1), c["n"], off["trials"]), "report", None)
        row("pendulum.with_balance.max_torso_tilt_deg.mean",
            "pendulum with balancing: max torso tilt (deg)", "-",
            _fmt(on["max_torso_tilt_deg"]["mean"]), "-", None)
        row("pendulum.without_balance.max_torso_tilt_deg.mean",
            "pendulum without balancing: max torso tilt (deg)", "-",
            _fmt(off["max_torso_tilt_deg"]["mean"]), "-", None)
        if off["fall_frame"]["n"]:
            row("pendulum.without_balance.fall_frame.mean",
                "pendulum without balancing: frames from hit to fall", "75",
                _fmt(off["fall_frame"]["mean"], 1), "-", None)
    return rows


def _lookup(res, dotted):
    v = res
    for part in dotted.split("."):
        v = v[part]
    return v


# --------------------------------------------------------------------------- report

def markdown(res):
    """docs/results.md from the results dict (pure: unit-tested)."""
    cfg = res["config"]
    L = ["# bezkick SIL results (paper section 5)", "",
         "Generated by `make experiments` (tools/experiments.py); do not edit by hand. Every "
         "trial is seeded, so a second run gives the same figures. The figures are explained in "
         "docs/experiments.md; every number here is also in docs/results.json under the key "
         "shown.", "",
         "Motion `%s`; kick position: uniform over the central %.0f %% of the region the kick "
         "planner accepts for the arm's direction (`bezkick-motion region`: its centre moves "
         "with the direction; for 0 deg it is the nominal ball %s of %s, box 20 mm back, 15 mm "
         "forward, 20 mm either side); the ball position the firmware is told is nao_sim's "
         "perceived position (its noise model), and a ball the noise carries out of the region "
         "is refused (counted as a runner error in that arm). Deviation = |ball direction - "
         "target direction|, the ball direction being nao_sim's least-squares line through the "
         "ball's path."
         % (cfg["motion"], 100.0 * exp_direction.CONFIG["sample_fraction"],
            "(%.3f, %.3f) m" % tuple(cfg["nominal_ball_m"]), cfg["nominal_ball_source"]), "",
         "| figure | paper | bezkick SIL | target | met | key |", "|---|---|---|---|---|---|"]
    for r in res["comparison"]:
        met = {True: "yes", False: "**no**", None: ""}[r["met"]]
        L.append("| %s | %s | %s | %s | %s | `%s` |" % (r["label"], r["paper"], r["ours"], r["target"],
                                                        met, r["key"]))
    L.append("")
    for name, title, fig in (("straight", "Straight kick, target 0 deg, right foot (paper 5.1)",
                              "results_straight.png"),
                             ("side", "Side kick, right foot, target %g deg, same motion" % SIDE_TARGET_DEG,
                              "results_side.png"),
                             ("mirrored", "Straight kick with the left foot (mirrored motion)",
                              "results_mirrored.png")):
        s = res.get(name)
        if not s:
            continue
        d, sg, ds, ks = s["deviation_deg"], s["signed_deviation_deg"], s["distance_m"], s["ks"]
        L += ["## " + title, "",
              "%d trials, %d falls, %d without a ball direction, %d refused by the planner (the "
              "perceived ball outside its region), %d runner errors. "
              % (s["trials"], s["falls"], s["no_direction"], s.get("refused", 0), s.get("errors", 0)),
              "Deviation mean %s deg, std %s deg (min %s, max %s); signed (left of target "
              "positive) mean %s deg, std %s deg. Distance mean %s m, std %s m."
              % (_fmt(d["mean"]), _fmt(d["std"]), _fmt(d["min"]), _fmt(d["max"]),
                 _fmt(sg["mean"]), _fmt(sg["std"]), _fmt(ds["mean"], 3), _fmt(ds["std"], 3)), ""]
        if ks["statistic"] is not None:
            L += ["KS test of the deviations against N(mean, std) of the sample: D = %.3f, "
                  "p = %.3f (Lilliefors-corrected p = %.3f), critical D at %.2f = %.3f: %s."
                  % (ks["statistic"], ks["p_value"], ks["p_value_lilliefors"], ks["alpha"],
                     ks["critical_d"], "normality not rejected" if ks["normal"] else
                     "normality rejected"), ""]
        L += ["![%s](%s)" % (name, fig), "",
              "| trial | seed | ball x, y (m) | direction (deg) | deviation (deg) | distance (m) | fell |",
              "|---|---|---|---|---|---|---|"]
        for t in s["per_trial"]:
            L.append("| %s | %d | %.3f, %.3f | %s | %s | %s | %s |" % (
                t["name"], t["seed"], t["ball_true_m"][0], t["ball_true_m"][1],
                _fmt(t["ball_direction_deg"]), _fmt(t["signed_deviation_deg"]),
                _fmt(t["ball_distance_m"], 3),
                t["error"] if t["error"] else _fmt(t["fell"])))
        L.append("")
    if res.get("direction"):
        L.append(exp_direction.markdown_section(res["direction"]))
    pe = res.get("pendulum")
    if pe:
        L += ["## Pendulum (paper 5.2)", "",
              "Robot on one leg, 500 g on a 45 cm rope released from 90 deg, hit from behind. "
              "Time to compensate: frames from the hit until the gyro error about %s stays "
              "inside +/- %.2f rad/s to the end of the %.1f s trial (reference angular velocity "
              "0: no motion runs)." % (cfg["gyro_axis"], cfg["gyro_band_rad_s"],
                                       cfg["pendulum_duration_s"]), "",
              "![pendulum](results_pendulum.png)", "",
              "| trial | seed | balancing | fell | max tilt (deg) | hit frame | frames to compensate | frames to fall |",
              "|---|---|---|---|---|---|---|---|"]
        for arm in ("with_balance", "without_balance"):
            for t in pe[arm]["per_trial"]:
                L.append("| %s | %d | %s | %s | %s | %s | %s | %s |" % (
                    t["name"], t["seed"], "on" if t["balance"] else "off",
                    t["error"] if t["error"] else _fmt(t["fell"]), _fmt(t["max_torso_tilt_deg"]),
                    _fmt(t["impact_frame"]),
                    "not compensated" if (t["compensation_frames"] is None and not t["fell"]
                                          and not t["error"]) else _fmt(t["compensation_frames"]),
                    _fmt(t["fall_frame"])))
        L.append("")
    L += sim_validation.markdown(res)
    return "\n".join(L)


def write_outputs(res, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
        f.write("\n")
    with open(os.path.join(out_dir, "results.md"), "w") as f:
        f.write(markdown(res))


# --------------------------------------------------------------------------- progress

class Progress:
    def __init__(self, total):
        self.total = total
        self.done = 0
        self.t0 = time.monotonic()

    def __call__(self, exp, k, n, r):
        self.done += 1
        el = time.monotonic() - self.t0
        left = el / self.done * (self.total - self.done)
        o = r["outcome"] or {}
        if r["error"]:
            what = "ERROR " + r["error"]
        elif r["spec"]["scenario"] == "kick":
            try:
                what = "%.1f deg off, %.2f m" % (sil_stats.signed_deviation_deg(o),
                                                o.get("ball_distance_m", float("nan")))
            except (KeyError, ValueError):
                what = "no ball direction"
            what += ", fell" if o.get("fell") else ""
        else:
            what = "fell" if o.get("fell") else "stayed up (max tilt %.1f deg)" % o.get(
                "max_torso_tilt_deg", float("nan"))
        sys.stderr.write("[%s] trial %d of %d: %s  | %d/%d done, %s elapsed, ~%s left\n"
                         % (exp, k, n, what, self.done, self.total, _hms(el), _hms(left)))
        sys.stderr.flush()


def _hms(s):
    s = int(round(s))
    return "%d:%02d" % (s // 60, s % 60)


# --------------------------------------------------------------------------- main

def run(only, trials_override, out_dir, transport, work_dir, runner_kwargs=None):
    """Run the selected experiments; runner_kwargs go to sil_run.run_batch (tests pass fake
    programs there). Returns (results, number of trials that failed to run)."""
    runner_kwargs = runner_kwargs or {}
    import plot_results
    cfg = dict(CONFIG)
    n_kick = trials_override or cfg["kick_trials"]
    n_pend = trials_override or cfg["pendulum_trials"]
    nominal_r, src = nominal_ball(cfg["motion"], "right")
    nominal_l, _ = nominal_ball(cfg["motion"], "left")
    cfg["nominal_ball_m"] = list(nominal_r)
    cfg["nominal_ball_source"] = src
    cfg["kick_trials"], cfg["pendulum_trials"] = n_kick, n_pend
    selected = [only] if only else list(EXPERIMENTS)
    os.makedirs(out_dir, exist_ok=True)
    total = sum(_trial_count(e, n_kick, n_pend) for e in selected)
    prog = Progress(total)
    res_path = os.path.join(out_dir, "results.json")
    res = {}
    if only and os.path.exists(res_path):
        with open(res_path) as f:
            res = json.load(f)
        if res.get("schema") != SCHEMA:
            res = {}
    res["schema"] = SCHEMA
    res["config"] = cfg
    res["paper"] = sil_stats.PAPER
    timing = {}
    errors = 0
    kick_defs = {"straight": ("right", 0.0, nominal_r, "Straight kick, right foot, target 0 deg"),
                 "side": ("right", SIDE_TARGET_DEG, nominal_r,
                          "Side kick, right foot, target %g deg" % SIDE_TARGET_DEG),
                 "mirrored": ("left", 0.0, nominal_l, "Straight kick, left foot (mirrored), target 0 deg")}
    for exp in selected:
        t0 = time.monotonic()
        if exp == "direction":
            d = exp_direction.run(trials=trials_override, work_dir=os.path.join(work_dir, "direction"),
                                  transport=transport, runner_kwargs=runner_kwargs)
            res["direction"] = d
            exp_direction.plot(d, os.path.join(out_dir, "results_direction.png"))
            import plot_paths  # top view of the sweep's ball paths and landing points (issue 23)
            plot_paths.plot_sweep_paths(os.path.join(work_dir, "direction"),
                                        os.path.join(out_dir, "results_direction_paths.png"))
        elif exp in kick_defs:
            foot, tgt, nom, title = kick_defs[exp]
            # Balls over the planner's region for that direction (issue 11), not a fixed box.
            specs, _reg = exp_direction.region_kick_specs(exp, n_kick, cfg["seeds"][exp], foot, tgt,
                                                          cfg["motion"], cfg["trial_timeout_s"])
            rs = sil_run.run_batch(specs, os.path.join(work_dir, exp), transport=transport,
                                   progress=lambda k, n, r, e=exp: prog(e, k, n, r),
                                   **runner_kwargs)
            s = analyze_kick(rs)
            errors += s["errors"]
            res[exp] = s
            plot_results.plot_kick_experiment(s, title, os.path.join(out_dir, "results_%s.png" % exp))
            timing[exp] = _timing(rs)
        elif exp == "validation":
            straight, _reg = exp_direction.region_kick_specs("straight", n_kick, cfg["seeds"]["straight"],
                                                             "right", 0.0, cfg["motion"],
                                                             cfg["trial_timeout_s"])
            res["validation"], rs = run_validation(straight, work_dir, transport, prog, runner_kwargs)
            res["validation"]["strong_pendulum"], rs2 = run_strong_pendulum(
                cfg, n_pend, work_dir, transport, prog, runner_kwargs)
            rs = rs + rs2
            errors += sum(1 for r in rs if r["error"] and not refused_by_planner(r))
            timing[exp] = _timing(rs)
        elif exp == "pendulum":
            arms = {}
            series = {}
            for bal in (True, False):
                key = "pendulum_balance_%s" % ("on" if bal else "off")
                specs = pendulum_specs(n_pend, cfg["seeds"][key], bal, cfg["pendulum_duration_s"],
                                       cfg["trial_timeout_s"])
                rs = sil_run.run_batch(specs, os.path.join(work_dir, key), transport=transport,
                                       progress=lambda k, n, r, e=key: prog(e, k, n, r),
                                       **runner_kwargs)
                arm, ser = analyze_pendulum(rs, cfg["gyro_band_rad_s"], cfg["gyro_axis"])
                errors += arm["errors"]
                arms["with_balance" if bal else "without_balance"] = arm
                series[bal] = ser
                timing[key] = _timing(rs)
            res["pendulum"] = arms
            plot_results.plot_pendulum(series[True], series[False], cfg["gyro_band_rad_s"],
                                       os.path.join(out_dir, "results_pendulum.png"))
        timing[exp + "_wall_s"] = time.monotonic() - t0
    res["comparison"] = comparison(res)
    res["validation_table"] = sim_validation.rows(res)
    write_outputs(res, out_dir)
    os.makedirs(work_dir, exist_ok=True)
    n, sim_s, wall_s = throughput(timing)
    timing["sim_seconds_per_wall_second"] = sim_s / wall_s if wall_s > 0 else None
    sys.stderr.write("experiments: %d trials, %.0f s simulated in %.0f s wall: %.1f sim-seconds per "
                     "wall-second (jobs %s)\n" % (n, sim_s, wall_s, sim_s / wall_s if wall_s > 0 else 0.0,
                                                  runner_kwargs.get("jobs", 1)))
    with open(os.path.join(work_dir, "timing.json"), "w") as f:
        json.dump(timing, f, indent=1, sort_keys=True)
    return res, errors


def _trial_count(exp, n_kick, n_pend):
    if exp == "pendulum":
        return 2 * n_pend
    if exp == "direction":
        return 0  # tools/exp_direction.py runs its own batch (no per-trial progress lines)
    if exp == "validation":
        return len(sim_validation.CONVERGENCE_VARIANTS) * min(n_kick, sim_validation.CONVERGENCE_TRIALS) + \
            2 * n_pend
    return n_kick


def run_validation(straight_specs, work_dir, transport, prog, runner_kwargs):
    """Issue 10's simulator validation: physics figures (sim_validate) and the convergence kicks.
    Returns (the results' "validation" dict, the kick results)."""
    out = {}
    if "sim_bin" not in runner_kwargs:  # a real run, not the unit tests' fake programs
        out["physics"] = sim_validation.physics()
    specs = sim_validation.convergence_specs(straight_specs)
    rs = sil_run.run_batch(specs, os.path.join(work_dir, "validation"), transport=transport,
                           progress=lambda k, n, r: prog("validation", k, n, r), **runner_kwargs)
    out["convergence"] = sim_validation.analyze_convergence(rs)
    return out, rs


def run_strong_pendulum(cfg, n_pend, work_dir, transport, prog, runner_kwargs):
    """Sensitivity for the validation table: the paper's pendulum trials (same seeds) with a bob
    of sim_validation.STRONG_BOB_KG instead of 0.5 kg. Returns (arms, results)."""
    arms, allr = {"bob_kg": sim_validation.STRONG_BOB_KG}, []
    for bal in (True, False):
        key = "pendulum_balance_%s" % ("on" if bal else "off")
        specs = pendulum_specs(n_pend, cfg["seeds"][key], bal, cfg["pendulum_duration_s"],
                               cfg["trial_timeout_s"])
        for sp in specs:
            sp["name"] = "strong_" + sp["name"]
            sp["sim_args"] = ["--pendulum-mass", "%g" % sim_validation.STRONG_BOB_KG]
        rs = sil_run.run_batch(specs, os.path.join(work_dir, "validation_strong_pendulum"),
                               transport=transport,
                               progress=lambda k, n, r, e=key: prog("strong_" + e, k, n, r),
                               **runner_kwargs)
        arm, _series = analyze_pendulum(rs, cfg["gyro_band_rad_s"], cfg["gyro_axis"])
        arms["with_balance" if bal else "without_balance"] = arm
        allr += rs
    return arms, allr


def _timing(rs):
    rtf = [r["outcome"].get("realtime_factor") for r in rs if r["outcome"]]
    rtf = [v for v in rtf if isinstance(v, (int, float))]
    sim = [r["outcome"].get("sim_seconds") for r in rs if r["outcome"]]
    return {"trials": len(rs), "wall_s": sum(r["wall_s"] or 0.0 for r in rs),
            "sim_s": sum(v for v in sim if isinstance(v, (int, float))),
            "realtime_factor": sil_stats.summary(rtf)}


def throughput(timing):
    """(trials, sim seconds, wall seconds of the experiments) from timing.json's entries."""
    n = sum(v["trials"] for v in timing.values() if isinstance(v, dict))
    sim = sum(v.get("sim_s", 0.0) for v in timing.values() if isinstance(v, dict))
    wall = sum(v for k, v in timing.items() if k.endswith("_wall_s"))
    return n, sim, wall


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 done, 1 a trial failed, 2 usage or could not run, 130 interrupted')
    ap.add_argument("--only", choices=EXPERIMENTS + EXTRA_EXPERIMENTS,
                    help="run one experiment alone")
    ap.add_argument("--trials", type=int, help="trials per experiment arm (default: the paper's)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments"),
                    help="per-trial outcome, trace and log files")
    ap.add_argument("--transport", default="lcm", choices=["lcm", "dds"])
    ap.add_argument("--jobs", type=int, help="trials side by side (default: JOBS, else the cores)")
    ap.add_argument("--runner", choices=["local", "ray"],
                    default=os.environ.get("RUNNER") or "local",
                    help="where trials run: this machine, or a Ray cluster (tools/campaign.py; "
                    "default: RUNNER from the environment, else local)")
    ap.add_argument("--address", help="a running Ray cluster for --runner ray (default: a "
                    "local cluster for this run)")
    ap.add_argument("--firmware", help="firmware command line instead of build/bin/bezkickd "
                    "--motions motions (for diagnosis)")
    a = ap.parse_args(argv)
    if a.trials is not None and a.trials < 1:
        ap.error("--trials must be at least 1")
    sil_run.install_signal_handlers()
    kw = {"firmware_cmd": shlex.split(a.firmware)} if a.firmware else {}
    if a.jobs is not None and a.jobs < 1:
        ap.error("--jobs must be at least 1")
    kw["jobs"] = a.jobs or sil_run.default_jobs()
    if a.address and a.runner != "ray":
        ap.error("--address needs --runner ray")
    if a.runner != "local":
        kw["runner"] = a.runner
        kw["address"] = a.address
    try:
        if a.only == "region":
            import exp_region
            print(exp_region.run(None, a.trials, a.out, os.path.join(a.work, "region"), kw))
            return 0
        if a.only in EXTRA_EXPERIMENTS:
            import exp_balance
            print(exp_balance.run(None, a.trials, a.out, os.path.join(a.work, "balance"), kw))
            return 0
        res, errors = run(a.only, a.trials, a.out, a.transport, a.work, kw)
        if a.only is None:
            import exp_balance
            import exp_region
            print(exp_balance.run(None, a.trials, a.out, os.path.join(a.work, "balance"), kw))
            print(exp_region.run(None, None, a.out, os.path.join(a.work, "region"), kw))
    except sil_run.SilError as e:
        print("experiments: %s" % e, file=sys.stderr)
        return 2
    except (KeyboardInterrupt, sil_run.Terminated):
        print("experiments: interrupted; nothing written for the unfinished experiment",
              file=sys.stderr)
        return 130
    for r in res["comparison"]:
        flag = {True: "met", False: "MISSED", None: ""}[r["met"]]
        print("%-55s paper %-8s ours %-28s %s" % (r["label"], r["paper"], r["ours"], flag))
    for r in res.get("validation_table", []):
        flag = {True: "met", False: "MISSED", None: ""}[r["met"]]
        print("%-55s source %-28s sim %-34s %s" % (r["label"], r["source"], r["sim"], flag))
    print("wrote %s and %s" % (os.path.join(a.out, "results.md"), os.path.join(a.out, "results.json")))
    if errors:
        print("experiments: %d trials failed to run (see the per-trial error column)" % errors,
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
