#!/usr/bin/python3
"""Tune one kick motion in SIL with Optuna, across balls, perception noise and the simulator's
unsourced parameters, and compare the best candidate with the original on held-back draws.

    tools/tune_kick.py [--motion kick_long] [--trials 30] [--balls 4] [--draws 2]
                       [--directions 0] [--ball-box DX,DY] [--holdout 24] [--seed 1]
                       [--runner local|ray] [--jobs N] [--address ADDR]
                       [--out-dir build/tune/MOTION] [--report FILE]
    tools/tune_kick.py --help | --version

Parameters (what a designer touches, each bounded; PARAMS below): the kick phase's duration,
its end-speed lead (p2 behind p3 along x), its sole pitch and height, the strike-out run-up,
the lift phase's duration, and the COM / gyro balancer gains of the motion's balance section.
Every candidate must pass `bezkick-motion check` and be reachable (`bezkick-motion sample
--joints` at the nominal ball: no frame flagged); one that is not is pruned, never run.

Objective (maximised) over one candidate's trials: the mean "useful distance", the ball's
distance when the robot stayed up and the ball went within the tolerance (10 deg) of its target,
0 otherwise; a refused ball counts 0 too, so refusing cannot help. A fall is a hard limit: any
fall scores -1 - falls. Each candidate sees the same trials: BALLS balls uniform in the box
around the motion's nominal ball, nao_sim's perception noise (seeded), and DRAWS draws of the
unsourced simulator parameters in their documented ranges (SIM_RANGES; only those nao_sim
offers as options). Trials go through tools/campaign.py (fresh bezkickd per trial, private
network namespace), on this machine or a Ray cluster.

Held back: HOLDOUT trials with balls, seeds and parameter draws the optimizer never saw, run
for the original and the best candidate. The tuned file is written to OUT_DIR/MOTION.json; it
is not copied to motions/: a motion is replaced only when it beats the original there and the
experiments tables show it (docs/experiments.md "Tuning a kick"). The report (markdown + JSON
beside it) has the objective per trial, the best parameters and the held-back table.
Exit codes: 0 done, 2 usage, 3 could not run (missing build or Optuna), 130 stopped.
"""

import argparse
import copy
import json
import math
import os
import shutil
import subprocess
import sys
import time

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)

import campaign  # noqa: E402
import sil_run  # noqa: E402

ROOT = sil_run.ROOT
MOTION_TOOL = os.path.join(ROOT, "build", "bin", "bezkick-motion")
TOLERANCE_DEG = 10.0
VERSION = "tune_kick.py 1.0"

# (name, path into the motion JSON, low, high). Paths: ("phase", NAME, key...) or
# ("balance", key...). Bounds keep the motion in the designer's range: the kick phase from
# 0.12 to 0.22 s, the run-up 5-11 cm behind the hip, the sole 1.5-3 cm above the ground.
PARAMS = [
    ("kick_duration_s", ("phase", "kick", "duration"), 0.12, 0.22),
    ("kick_lead_m", ("phase", "kick", "lead"), 0.0, 0.05),
    ("kick_sole_pitch_rad", ("phase", "kick", "pitch"), -0.15, 0.0),
    ("kick_height_m", ("phase", "kick", "height"), -0.200, -0.185),
    ("runup_x_m", ("phase", "strike_out", "runup"), -0.11, -0.05),
    ("lift_duration_s", ("phase", "lift_foot", "duration"), 0.3, 0.5),
    ("com_x_kp", ("balance", "com_x", "kp"), 0.4, 1.2),
    ("gyro_pitch_kp", ("balance", "gyro_pitch", "kp"), 0.0, 0.08),
]

# Unsourced simulator parameters and their documented ranges (docs/sim.md "Parameters"):
# gear efficiency 0.59-0.81 (2-5 gear stages at 90 %); the gyro's delay and lag around the
# modelled 20 / 10 ms (named assumptions: one to two DCM frames, a first-order filter of
# 5-20 ms); sole friction 0.7-1.2 around the named 1.0; ball restitution 0.73-0.76 [ITF].
# Only the options nao_sim has are drawn.
SIM_RANGES = [
    ("gear_efficiency", 0.59, 0.81),
    ("gyro_delay", 0.01, 0.04),
    ("gyro_lag", 0.005, 0.02),
    ("sole_friction", 0.7, 1.2),
    ("ball_restitution", 0.73, 0.76),
]


def _bk_version():
    import bk_version
    return bk_version.version()


# --------------------------------------------------------------------------- motion edits

def _phase(m, name):
    for p in m["phases"]:
        if p.get("name") == name:
            return p
    raise KeyError("the motion has no phase %r" % name)


def apply_params(base, values):
    """A copy of the motion with the parameters set (values: name -> number)."""
    m = copy.deepcopy(base)
    for name, path, _lo, _hi in PARAMS:
        if name not in values:
            continue
        v = float(values[name])
        if path[0] == "balance":
            m.setdefault("balance", {}).setdefault(path[1], {})[path[2]] = round(v, 5)
            continue
        ph = _phase(m, path[1])
        what = path[2]
        pos = ph["curves"]["right_foot_pos"] if "right_foot_pos" in ph["curves"] else None
        if what == "duration":
            ph["duration"] = round(v, 3)
        elif what == "lead":  # p2 lies this far behind p3 along x: the foot is fast at the end
            pos["p2"][0] = round(pos["p3"][0] - v, 4)
        elif what == "pitch":
            for k in ("p2", "p3"):
                ph["curves"]["right_foot_rot"][k][1] = round(v, 4)
        elif what == "height":
            for k in ("p2", "p3"):
                pos[k][2] = round(v, 4)
        elif what == "runup":
            for k in ("p2", "p3"):
                pos[k][0] = round(v, 4)
    return m  # the description stays the designer's; the report says what was tuned


def motion_defaults(base):
    """The original motion's value of each parameter (the optimizer's first candidate)."""
    out = {}
    for name, path, lo, hi in PARAMS:
        try:
            if path[0] == "balance":
                v = base["balance"][path[1]][path[2]]
            else:
                ph = _phase(base, path[1])
                pos = ph["curves"]["right_foot_pos"]
                v = {"duration": lambda: ph["duration"],
                     "lead": lambda: pos["p3"][0] - pos["p2"][0],
                     "pitch": lambda: ph["curves"]["right_foot_rot"]["p3"][1],
                     "height": lambda: pos["p3"][2],
                     "runup": lambda: pos["p3"][0]}[path[2]]()
        except (KeyError, IndexError):
            continue
        if lo <= v <= hi:
            out[name] = float(v)
    return out


def write_candidate(m, motion_name, d):
    """A motion folder for bezkickd: the shipped motions with this candidate in place."""
    if os.path.isdir(d):
        shutil.rmtree(d)
    shutil.copytree(os.path.join(ROOT, "motions"), d)
    p = os.path.join(d, motion_name + ".json")
    with open(p, "w") as f:
        json.dump(m, f, indent=2)
        f.write("\n")
    return p


def candidate_ok(path):
    """(ok, why): bezkick-motion check passes and no frame at the nominal ball is flagged."""
    r = subprocess.run([MOTION_TOOL, "check", path], capture_output=True, text=True)
    if r.returncode != 0:
        return False, "check: " + (r.stdout + r.stderr).strip().splitlines()[-1]
    with open(path) as f:
        ball = json.load(f).get("nominal_ball")
    args = [MOTION_TOOL, "sample", path, "--joints"]
    if ball:
        args += ["--ball", ",".join("%g" % v for v in ball)]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        return False, "sample: " + r.stderr.strip()[-200:]
    rows = [line.split(",") for line in r.stdout.splitlines()[1:] if line]
    bad = [row for row in rows if row and row[-1].strip() != "ok"]
    if bad:
        return False, "%d frames flagged by the IK (%s)" % (len(bad), bad[0][-1].strip())
    return True, ""


# --------------------------------------------------------------------------- trials

def planner_region(motion_path, direction_deg):
    """The planner's region for the motion file and direction (`bezkick-motion region`):
    dict kick_position (x, y), back, forward, left, right (m, along / across the kick line)."""
    r = subprocess.run([MOTION_TOOL, "region", motion_path, "--direction", "%g" % direction_deg],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise sil_run.SilError("bezkick-motion region: %s" % (r.stdout + r.stderr).strip())
    f = r.stdout.split()
    kv = {f[i]: f[i + 1] for i in range(0, len(f) - 1)}
    out = {k: float(kv[k]) for k in ("back", "forward", "left", "right")}
    out["kick_position"] = (float(f[f.index("kick_position") + 1]),
                            float(f[f.index("kick_position") + 2]))
    return out


def draw_trials(rng, n_balls, n_draws, directions, nominal, box, options, seed0, regions=None,
                noise_m=None):
    """Trial option dicts (without motions_dir): balls x draws x directions. Balls uniform in the
    planner's region of each direction (regions: direction -> planner_region), or in the box
    +/-box around the nominal ball; perception noise noise_m (nao_sim --ball-noise) if given."""
    direction_key = "direction" if "direction" in options else "target_angle"
    ranges = [(k, lo, hi) for k, lo, hi in SIM_RANGES if k.replace("_", "-") in options]
    out = []
    k = 0
    for _ in range(n_balls):
        u, v = rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)
        for _ in range(n_draws):
            sim = {name: round(rng.uniform(lo, hi), 4) for name, lo, hi in ranges}
            for d in directions:
                if regions is not None:
                    g = regions[d]
                    a = -g["back"] + u * (g["back"] + g["forward"])    # along the kick line
                    c = -g["right"] + v * (g["right"] + g["left"])     # to its left
                    th = math.radians(d)
                    bx = g["kick_position"][0] + a * math.cos(th) - c * math.sin(th)
                    by = g["kick_position"][1] + a * math.sin(th) + c * math.cos(th)
                else:
                    bx = nominal[0] + (2 * u - 1) * box[0]
                    by = nominal[1] + (2 * v - 1) * box[1]
                t = {"scenario": "kick", "foot": "right", "ball": [round(bx, 4), round(by, 4)],
                     direction_key: d, "seed": seed0 + k}
                if noise_m is not None and "ball-noise" in options:
                    t["ball_noise"] = noise_m
                t.update(sim)
                out.append(t)
                k += 1
    return out


def score(recs, directions_of):
    """(objective, summary) of one candidate's trial records."""
    useful, dist, errs, falls, refused, failed = [], [], [], 0, 0, 0
    for rec, target in zip(recs, directions_of):
        o = rec["outcome"]
        if o is None:
            failed += 1
            useful.append(0.0)
            continue
        if o.get("fell"):
            falls += 1
        if o.get("request_error") and o.get("ball_direction_deg") is None:
            refused += 1
            useful.append(0.0)
            continue
        d = o.get("ball_distance_m") or 0.0
        a = o.get("ball_direction_deg")
        err = abs(((a - target) + 180.0) % 360.0 - 180.0) if a is not None else 180.0
        dist.append(d)
        errs.append(err)
        useful.append(d if (err <= TOLERANCE_DEG and not o.get("fell")) else 0.0)
    n = len(recs)
    summary = {"trials": n, "falls": falls, "refused": refused, "failed": failed,
               "useful_m": [round(u, 4) for u in useful],
               "mean_useful_m": sum(useful) / n if n else 0.0,
               "mean_distance_m": (sum(dist) / len(dist)) if dist else None,
               "sd_distance_m": (math.sqrt(sum((x - sum(dist) / len(dist)) ** 2 for x in dist)
                                           / (len(dist) - 1)) if len(dist) > 1 else None),
               "within_tol": (sum(1 for e in errs if e <= TOLERANCE_DEG) / len(errs))
               if errs else None,
               "mean_dir_err_deg": (sum(errs) / len(errs)) if errs else None}
    obj = summary["mean_useful_m"] if falls == 0 else -1.0 - falls
    return obj, summary


class Evaluator:
    def __init__(self, runner, motion_name, work, timeout_s):
        self.runner, self.motion, self.work = runner, motion_name, work
        self.timeout_s = timeout_s
        self.count = 0

    def run(self, motion_json, trials, label):
        self.count += 1
        d = os.path.join(self.work, "%04d-%s" % (self.count, label))
        mdir = os.path.join(d, "motions")
        path = write_candidate(motion_json, self.motion, mdir)
        ok, why = candidate_ok(path)
        if not ok:
            return None, {"pruned": why}
        specs = [dict(t, motion=self.motion, motions_dir=mdir) for t in trials]
        opts = campaign.sim_options()
        ts = [campaign.trial_of(s, i, opts, "%s trial %d" % (label, i)) for i, s in enumerate(specs)]
        recs = self.runner.map(ts, os.path.join(d, "trials"), self.timeout_s, lambda i, r: None)
        dirs = [t.get("direction", t.get("target_angle", 0.0)) for t in trials]
        return score(recs, dirs)


def paired_gain(so, sb):
    """(mean, standard error) of best - original over the same held-back trials (same balls,
    seeds and draws for both, so the difference is paired); (None, None) without data. The
    optimizer picked the best of many noisy candidates, so only a gain beyond twice its
    standard error on trials it never saw counts."""
    a, b = (so or {}).get("useful_m") or [], (sb or {}).get("useful_m") or []
    if not a or len(a) != len(b):
        return None, None
    d = [y - x for x, y in zip(a, b)]
    m = sum(d) / len(d)
    if len(d) < 2:
        return m, float("inf")
    var = sum((x - m) ** 2 for x in d) / (len(d) - 1)
    return m, math.sqrt(var / len(d))


# --------------------------------------------------------------------------- report

def _f(v, nd=2):
    return "-" if v is None else ("%.*f" % (nd, v))


def write_report(path, info):
    lines = ["# Tuning %s (tools/tune_kick.py)" % info["motion"], "",
             "Written by `%s` on bezkick %s; %d Optuna trials (TPE, seed %d), %d SIL trials per "
             "candidate (%d balls x %d parameter draws x %d directions), held back: %d trials. "
             "Wall time %.0f s, runner %s with %d jobs." %
             (info["command"], info["version"], info["n_trials"], info["seed"],
              info["per_candidate"], info["balls"], info["draws"], len(info["directions"]),
              info["holdout"], info["wall_s"], info["runner"], info["jobs"]),
             "", "Simulator parameters drawn: " +
             (", ".join("%s %g-%g" % r for r in info["sim_ranges"]) or "none") +
             "; " + info["balls_where"] + ".", "",
             "## Objective per candidate", "",
             "| # | objective (m) | best so far | falls | refused | within 10 deg | mean distance m | note |",
             "|---|---|---|---|---|---|---|---|"]
    best = None
    for i, t in enumerate(info["history"]):
        s = t.get("summary") or {}
        if t["objective"] is not None and (best is None or t["objective"] > best):
            best = t["objective"]
        lines.append("| %d | %s | %s | %s | %s | %s | %s | %s |" %
                     (i, _f(t["objective"]), _f(best), s.get("falls", "-"), s.get("refused", "-"),
                      _f(s.get("within_tol")), _f(s.get("mean_distance_m")),
                      t.get("note", "")))
    lines += ["", "## Best parameters", "", "| parameter | original | best |", "|---|---|---|"]
    for name, *_ in PARAMS:
        lines.append("| %s | %s | %s |" % (name, _f(info["original_params"].get(name), 4),
                                            _f(info["best_params"].get(name), 4)))
    lines += ["", "## Held back (balls, seeds and parameter draws the optimizer never saw)", "",
              "| motion | objective (m) | mean distance m | sd m | within 10 deg | falls | refused |",
              "|---|---|---|---|---|---|---|"]
    for label in ("original", "best"):
        o, s = info["holdout_results"][label]
        lines.append("| %s | %s | %s | %s | %s | %s | %s |" %
                     (label, _f(o), _f(s.get("mean_distance_m")), _f(s.get("sd_distance_m")),
                      _f(s.get("within_tol")), s.get("falls"), s.get("refused")))
    lines += ["", "Verdict: " + info["verdict"], ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))
    with open(os.path.splitext(path)[0] + ".json", "w") as f:
        json.dump(info, f, indent=1, sort_keys=True)
        f.write("\n")


# --------------------------------------------------------------------------- main

def main(argv=None):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bk_version  # one-line usage errors, as every tool (docs/cli.md)
    ap = bk_version.Parser(prog="tune_kick.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--version", action="version", version="%s (bezkick %s)" %
                    (VERSION, _bk_version()))
    ap.add_argument("--motion", default="kick_long", help="motion in motions/ (default kick_long)")
    ap.add_argument("--trials", type=int, default=30, help="Optuna trials (candidates)")
    ap.add_argument("--balls", type=int, default=4, help="balls per candidate")
    ap.add_argument("--draws", type=int, default=2, help="simulator parameter draws per ball")
    ap.add_argument("--directions", default="0", help="target directions, deg, comma-separated")
    ap.add_argument("--ball-box", default="region", help="'region' (default): balls uniform in "
                    "the planner's region of the original motion (bezkick-motion region), or "
                    "DX,DY half-widths around the nominal ball, m")
    ap.add_argument("--ball-noise", type=float, default=0.01, help="perception noise sd, m "
                    "(nao_sim --ball-noise; default 0.01)")
    ap.add_argument("--holdout", type=int, default=24, help="held-back trials per motion")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runner", choices=("local", "ray"), default="local")
    ap.add_argument("--jobs", type=int, default=sil_run.default_jobs())
    ap.add_argument("--address")
    ap.add_argument("--timeout", type=float, default=180.0, help="longest trial, s")
    ap.add_argument("--out-dir", help="default build/tune/MOTION")
    ap.add_argument("--report", help="markdown report (default OUT_DIR/report.md)")
    ap.add_argument("--candidate", help="no search: a JSON file with parameter values (an object "
                    "name -> value, or an earlier report's .json, whose best_params are taken) "
                    "run against the original on the held-back trials")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        dirs = [float(x) for x in a.directions.split(",")]
        box = None if a.ball_box == "region" else [float(x) for x in a.ball_box.split(",")]
        if box is not None and (len(box) != 2 or min(box) < 0):
            raise ValueError
        if not (0.0 <= a.ball_noise <= 0.1):
            raise ValueError
    except ValueError:
        sys.stderr.write("tune_kick.py: --directions D[,D...], --ball-box region|DX,DY (m), "
                         "--ball-noise 0..0.1 m\n")
        return 2
    if min(a.trials, a.balls, a.draws, a.holdout, a.jobs) < 1:
        sys.stderr.write("tune_kick.py: --trials, --balls, --draws, --holdout, --jobs >= 1\n")
        return 2
    fixed = {}
    if a.candidate:
        try:
            with open(a.candidate) as f:
                c = json.load(f)
            fixed = c.get("best_params", c) if isinstance(c, dict) else None
            names = {n for n, *_ in PARAMS}
            if not isinstance(fixed, dict) or not fixed or set(fixed) - names or \
                    not all(isinstance(v, (int, float)) for v in fixed.values()):
                raise ValueError("parameters must be an object of %s -> number" % sorted(names))
            for n, _p, lo, hi in PARAMS:
                if n in fixed and not lo <= fixed[n] <= hi:
                    raise ValueError("%s %g is outside %g..%g" % (n, fixed[n], lo, hi))
        except (OSError, ValueError) as e:
            sys.stderr.write("tune_kick.py: --candidate %s: %s\n" % (a.candidate, e))
            return 2
    src = os.path.join(ROOT, "motions", a.motion + ".json")
    try:
        with open(src) as f:
            base = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write("tune_kick.py: %s: %s\n" % (src, e))
        return 2
    try:
        import numpy as np
        import optuna
    except ImportError:
        sys.stderr.write("tune_kick.py: optuna is missing: `make campaign-venv` and run it with "
                         "build/venv-campaign/bin/python3 (make tune-kick does)\n")
        return 3
    out_dir = a.out_dir or os.path.join(ROOT, "build", "tune", a.motion)
    os.makedirs(out_dir, exist_ok=True)
    report = a.report or os.path.join(out_dir, "report.md")
    nominal = base.get("nominal_ball", [0.17, -0.05, -0.1925])
    try:
        options = campaign.sim_options()
        sil_run._check_binaries(sil_run.SIM_BIN, [sil_run.FIRMWARE_BIN, MOTION_TOOL])
    except sil_run.SilError as e:
        sys.stderr.write("tune_kick.py: %s\n" % e)
        return 3
    try:
        regions = {d: planner_region(src, d) for d in dirs} if box is None else None
    except sil_run.SilError as e:
        sys.stderr.write("tune_kick.py: %s\n" % e)
        return 3
    rng = np.random.default_rng(a.seed)
    train = draw_trials(rng, a.balls, a.draws, dirs, nominal, box, options, 10000 * a.seed,
                        regions, a.ball_noise)
    hold_rng = np.random.default_rng(a.seed + 7919)
    n_hold_balls = max(1, a.holdout // (a.draws * len(dirs)))
    hold = draw_trials(hold_rng, n_hold_balls, a.draws, dirs, nominal, box, options,
                       10000 * a.seed + 5000, regions, a.ball_noise)
    sil_run.install_signal_handlers()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    t0 = time.monotonic()
    try:
        runner = campaign.make_runner(a.runner, a.jobs, a.address)
    except sil_run.SilError as e:
        sys.stderr.write("tune_kick.py: %s\n" % e)
        return 3
    ev = Evaluator(runner, a.motion, os.path.join(out_dir, "work"), a.timeout)
    history = []
    original = motion_defaults(base)
    try:
        if a.candidate:
            # No search: the given parameters against the original on the held-back trials.
            best_params = dict(original)
            best_params.update(fixed)
            tuned = apply_params(base, best_params)
            hold_results = {"original": ev.run(base, hold, "holdout-original"),
                            "best": ev.run(tuned, hold, "holdout-best")}
        else:
            study = optuna.create_study(direction="maximize",
                                        sampler=optuna.samplers.TPESampler(seed=a.seed))
            study.enqueue_trial(original)  # candidate 0 is the shipped motion

            def objective(trial):
                vals = {n: trial.suggest_float(n, lo, hi) for n, _p, lo, hi in PARAMS}
                obj, s = ev.run(apply_params(base, vals), train, "cand")
                if obj is None:
                    history.append({"objective": None, "summary": None, "note": s["pruned"][:80],
                                    "params": vals})
                    raise optuna.TrialPruned(s["pruned"])
                history.append({"objective": obj, "summary": s, "params": vals,
                                "note": "the original" if trial.number == 0 else ""})
                sys.stderr.write("tune_kick: candidate %d/%d objective %.3f (best %.3f)\n" %
                                 (trial.number + 1, a.trials, obj,
                                  max(h["objective"] for h in history if h["objective"] is not None)))
                return obj

            study.optimize(objective, n_trials=a.trials)
            done = [t for t in study.trials if t.value is not None]
            best = max(done, key=lambda t: t.value) if done else None
            best_params = dict(best.params) if best else dict(original)
            tuned = apply_params(base, best_params)
            hold_results = {"original": ev.run(base, hold, "holdout-original"),
                            "best": ev.run(tuned, hold, "holdout-best")}
    except (KeyboardInterrupt, sil_run.Terminated):
        sys.stderr.write("tune_kick.py: stopped; nothing written\n")
        return 130
    finally:
        runner.close()
    tuned_path = os.path.join(out_dir, a.motion + ".json")
    with open(tuned_path, "w") as f:
        json.dump(tuned, f, indent=2)
        f.write("\n")
    (oo, so), (ob, sb) = hold_results["original"], hold_results["best"]
    diff, se = paired_gain(so, sb)
    better = (ob is not None and oo is not None and sb.get("falls") == 0 and diff is not None
              and diff > 2.0 * se)
    gain = ("paired gain %+.3f m, standard error %.3f m over %d held-back trials"
            % (diff, se, len(so.get("useful_m", []))) if diff is not None else "no paired gain")
    verdict = ("the best candidate beats the original on the held-back trials (%.2f against "
               "%.2f m of useful distance; %s; no falls): a candidate for motions/ once `make "
               "experiments` shows it too" % (ob, oo, gain)) if better else \
        ("the best candidate does not beat the original on the held-back trials by more than "
         "twice the standard error (%s against %s m of useful distance; %s): the shipped "
         "motion stays" % (_f(ob), _f(oo), gain))
    info = {"motion": a.motion, "command": "tools/tune_kick.py " + " ".join(argv or sys.argv[1:]),
            "version": _bk_version(), "n_trials": a.trials, "seed": a.seed, "balls": a.balls,
            "draws": a.draws, "directions": dirs, "box": box, "nominal": nominal,
            "regions": regions, "ball_noise_m": a.ball_noise,
            "balls_where": (("balls uniform in the planner's region of the original motion (%s), "
                             "perceived with %g m noise" % (
                                 "; ".join("%g deg: centre %.3f, %.3f, back %.3f forward %.3f "
                                           "left %.3f right %.3f m" % (
                                               d, g["kick_position"][0], g["kick_position"][1],
                                               g["back"], g["forward"], g["left"], g["right"])
                                           for d, g in regions.items()), a.ball_noise))
                            if regions else
                            "balls uniform in +/-%g x +/-%g m around the nominal ball %s, "
                            "perceived with %g m noise" % (box[0], box[1], nominal, a.ball_noise)),
            "per_candidate": len(train), "holdout": len(hold),
            "sim_ranges": [r for r in SIM_RANGES if r[0].replace("_", "-") in options],
            "history": history, "original_params": original, "best_params": best_params,
            "holdout_results": {"original": [oo, so], "best": [ob, sb]}, "verdict": verdict,
            "tuned_file": os.path.relpath(tuned_path, ROOT), "runner": a.runner, "jobs": a.jobs,
            "wall_s": time.monotonic() - t0}
    write_report(report, info)
    print("tune_kick: %s; tuned file %s, report %s" % (verdict, tuned_path, report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
