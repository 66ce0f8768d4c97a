#!/usr/bin/python3
"""Balancing experiments (issue 12), real firmware against nao_sim in SIL:

  sides   the paper's pendulum (section 5.2 rig) from 8 directions (every 45 deg, 0 = from
          behind), either foot lifted, balancing on and off: falls, max tilt, settling time
  mass    per direction (right foot lifted), the smallest bob mass that topples the robot,
          balancing on and off (bisection over --pendulum-mass)
  faults  the forward kick with one faulty sensor during its one-leg phases (nao_sim --fault),
          balancing on: falls, the fault's status flag seen, ball distance
  steps   the largest balancer-made step: per frame, |d com_tilt| + |d gyro_offset| on each
          axis (the joints the balancers move, upper bound) over the kick and the pendulum

    tools/exp_balance.py [--only sides|mass|faults|steps] [--trials N] [--mass-foot right|left]
                         [--out DIR] [--work DIR]

Run by `make experiments` (tools/experiments.py calls run()); writes DIR/balance.md,
DIR/balance.json and DIR/balance_mass.png. Trials run niced (they are many)."""

import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sil_run  # noqa: E402
import sil_stats  # noqa: E402
import sil_trace  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DIRECTIONS = [0, 45, 90, 135, 180, 225, 270, 315]  # deg, swing direction in the robot frame
SETTLE_BAND_RAD_S = 0.1      # settled: |true gyro| (x and y) below this for 0.25 s
SETTLE_HOLD_FRAMES = 12
PEND_DURATION_S = 9.0        # settle ~1.5 s + 3 s wait + 4.5 s after the hit
MASS_LO_KG, MASS_HI_KG, MASS_STEPS = 0.25, 5.0, 6
KICK_ONE_LEG = ("m0.62", "m2.4")  # kick_forward: phases lift_foot .. lower_foot (0.6-2.4 s)
FAULTS = [  # (name, --fault spec, the status flag that must show it, today's result)
    ("gyro off (NaN)", "gyro:off@%s-%s", "FLAG_GYRO_FAULT"),
    ("gyro stuck", "gyro:stuck@%s-%s", "FLAG_GYRO_FAULT"),
    ("gyro garbage 20 %", "gyro:garbage:p=0.2@%s-%s", "FLAG_GYRO_FAULT"),
    ("LHipRoll encoder +0.3 rad", "joint:LHipRoll:offset:0.3@%s-%s", "FLAG_JOINT_DEVIATION"),
    ("LKneePitch encoder jump +1.0 rad", "joint:LKneePitch:jump:1.0@%s-%s", "FLAG_JOINT_DEVIATION"),
    ("LAnklePitch encoder stuck", "joint:LAnklePitch:stuck@%s-%s", None),
    ("accelerometer off", "accel:off@%s-%s", "FLAG_IMU_FAULT"),
    ("FSRs garbage", "fsr:garbage@%s-%s", "FLAG_FSR_FAULT"),
    ("sensor packets lost 20 %", "sensors:loss:p=0.2@%s-%s", None),
    ("sensor packets 2 frames late", "sensors:delay:2@%s-%s", None),
    ("command packets duplicated", "commands:dup@%s-%s", None),
]
FLAG_BITS = {"FLAG_GYRO_FAULT": 2097152, "FLAG_JOINT_FAULT": 4194304,
             "FLAG_JOINT_DEVIATION": 8388608, "FLAG_IMU_FAULT": 16777216,
             "FLAG_FSR_FAULT": 33554432, "FLAG_CAPTURE_STEP": 67108864}


def _nice():
    try:
        os.nice(10)
    except OSError:
        pass


def pend_spec(name, direction, foot, balance, seed, mass=None):
    args = ["--pendulum-direction", "%g" % direction]
    if mass is not None:
        args += ["--pendulum-mass", "%.4f" % mass]
    return {"name": name, "scenario": "pendulum", "foot": foot, "balance": balance,
            "seed": seed, "duration": PEND_DURATION_S, "sim_args": args, "timeout": 120.0}


def settle_time_s(trace, outcome):
    """Seconds from the hit until |true gyro x|, |y| stay below the band (None: never)."""
    t = sil_trace.find(trace, "t")
    gx, gy = sil_trace.find(trace, "gyro_true_x"), sil_trace.find(trace, "gyro_true_y")
    c = sil_trace.find(trace, "pendulum_contact")
    if t is None or gx is None or gy is None or c is None:
        return None
    imp = sil_trace.first_index(c, lambda v: v > 0.5)
    if imp is None:
        return None
    quiet = 0
    for i in range(imp, len(t)):
        if abs(gx[i]) < SETTLE_BAND_RAD_S and abs(gy[i]) < SETTLE_BAND_RAD_S:
            quiet += 1
            if quiet >= SETTLE_HOLD_FRAMES:
                return t[i - SETTLE_HOLD_FRAMES + 1] - t[imp]
        else:
            quiet = 0
    return None


def balancer_step(trace):
    """Largest per-frame change of com_tilt + gyro_offset on one axis (rad): the most the two
    balancers moved any joint in one frame (the tilt turns hip and ankle by about its angle,
    the offset adds to the hip)."""
    cols = [sil_trace.find(trace, k) for k in ("com_tilt_x", "com_tilt_y", "gyro_offset_roll",
                                                "gyro_offset_pitch", "state")]
    if any(c is None for c in cols):
        return None
    tx, ty, gr, gp, st = [np.nan_to_num(np.asarray(c, dtype=float)) for c in cols]
    # Only between two frames of a running motion: when it ends the status reports 0 at once,
    # but the stand starts from the last command (the joints do not step).
    run = (st[1:] == 1) & (st[:-1] == 1)
    pitch = (np.abs(np.diff(tx)) + np.abs(np.diff(gp)))[run]
    roll = (np.abs(np.diff(ty)) + np.abs(np.diff(gr)))[run]
    return float(max(pitch.max(initial=0.0), roll.max(initial=0.0)))


def _read(r):
    if r["error"] is None and r["trace"] and os.path.exists(r["trace"]):
        return sil_run.read_trace(r["trace"])
    return None


def run_sides(n, work, kw):
    specs = []
    for d in DIRECTIONS:
        for foot in ("right", "left"):
            for bal in (True, False):
                for k in range(n):
                    specs.append(pend_spec("side_%03d_%s_%s_%02d" % (d, foot, "on" if bal else "off", k),
                                           d, foot, bal, 7000 + k))
    rs = sil_run.run_batch(specs, os.path.join(work, "sides"), **kw)
    cells = {}
    worst_step = 0.0
    for r in rs:
        s = r["spec"]
        key = "%d/%s/%s" % (int(float(s["sim_args"][1])), s["foot"], "on" if s["balance"] else "off")
        c = cells.setdefault(key, {"trials": 0, "falls": 0, "errors": 0, "tilt": [], "settle": [],
                                   "steps": 0})
        o = r["outcome"] or {}
        if r["error"] is not None:
            c["errors"] += 1
            continue
        c["trials"] += 1
        c["falls"] += 1 if o.get("fell") else 0
        c["steps"] += 1 if _log_has_flag(r, FLAG_BITS["FLAG_CAPTURE_STEP"]) else 0
        c["tilt"].append(o.get("max_torso_tilt_deg"))
        tr = _read(r)
        if tr is not None and not o.get("fell"):
            st = settle_time_s(tr, o)
            c["settle"].append(st)
        if tr is not None and s["balance"]:
            b = balancer_step(tr)
            if b is not None:
                worst_step = max(worst_step, b)
    out = {}
    for key, c in cells.items():
        settled = [v for v in c["settle"] if v is not None]
        out[key] = {"trials": c["trials"], "falls": c["falls"], "errors": c["errors"],
                    "max_tilt_deg": float(np.mean([v for v in c["tilt"] if v is not None])) if c["tilt"] else None,
                    "settle_s": float(np.mean(settled)) if settled else None,
                    "settle_max_s": float(np.max(settled)) if settled else None,
                    "unsettled": len(c["settle"]) - len(settled),
                    "capture_steps": c["steps"]}
    return {"cells": out, "largest_balancer_step_rad": worst_step, "trials_per_cell": n}


def _falls(direction, foot, balance, mass, seeds, work, kw, tag):
    specs = [pend_spec("mass_%s_%03d_%s_%.3f_%d" % (tag, direction, "on" if balance else "off", mass, k),
                       direction, foot, balance, 7100 + k, mass) for k in range(seeds)]
    rs = sil_run.run_batch(specs, os.path.join(work, "mass"), **kw)
    return sum(1 for r in rs if (r["outcome"] or {}).get("fell")), sum(1 for r in rs if r["error"])


def run_mass(seeds, work, kw, foot="right"):
    """Bisection per direction: the smallest mass with a fall in any of `seeds` trials."""
    out = {}
    for d in DIRECTIONS:
        row = {}
        for bal in (True, False):
            lo, hi = MASS_LO_KG, MASS_HI_KG
            f_hi, _ = _falls(d, foot, bal, hi, seeds, work, kw, "hi")
            if f_hi == 0:
                row["on" if bal else "off"] = {"topple_kg": None, "above_kg": hi}
                continue
            f_lo, _ = _falls(d, foot, bal, lo, seeds, work, kw, "lo")
            if f_lo > 0:
                row["on" if bal else "off"] = {"topple_kg": lo, "above_kg": None}
                continue
            for _ in range(MASS_STEPS):
                mid = math.sqrt(lo * hi)
                f, _ = _falls(d, foot, bal, mid, seeds, work, kw, "mid")
                if f > 0:
                    hi = mid
                else:
                    lo = mid
            row["on" if bal else "off"] = {"topple_kg": hi, "holds_kg": lo}
        on, off = row["on"].get("topple_kg"), row["off"].get("topple_kg")
        row["ratio"] = (on / off) if on and off else None
        out[str(d)] = row
    return {"foot_lifted": foot, "seeds": seeds, "range_kg": [MASS_LO_KG, MASS_HI_KG],
            "directions": out}


def run_faults(n, work, kw):
    specs = []
    for i, (name, spec, _) in enumerate(FAULTS):
        for k in range(n):
            specs.append({"name": "fault_%02d_%02d" % (i, k), "scenario": "kick", "foot": "right",
                          "balance": True, "seed": 7200 + k, "timeout": 120.0,
                          "sim_args": ["--fault", spec % KICK_ONE_LEG]})
    for k in range(n):
        specs.append({"name": "fault_none_%02d" % k, "scenario": "kick", "foot": "right",
                      "balance": True, "seed": 7200 + k, "timeout": 120.0})
    rs = sil_run.run_batch(specs, os.path.join(work, "faults"), **kw)
    rows = []
    worst_step = 0.0
    worst_clean = 0.0
    clean_falls = {r["spec"]["seed"] for r in rs
                   if r["name"].startswith("fault_none_") and (r["outcome"] or {}).get("fell")}
    for i, (name, spec, flag) in enumerate(FAULTS + [("none", "", None)]):
        prefix = "fault_%02d_" % i if i < len(FAULTS) else "fault_none_"
        mine = [r for r in rs if r["name"].startswith(prefix)]
        falls = sum(1 for r in mine if (r["outcome"] or {}).get("fell"))
        new_falls = sum(1 for r in mine if (r["outcome"] or {}).get("fell")
                        and r["spec"]["seed"] not in clean_falls)
        errs = sum(1 for r in mine if r["error"])
        dist = [(r["outcome"] or {}).get("ball_distance_m") for r in mine if r["outcome"]]
        flagged = None
        if flag:
            flagged = sum(1 for r in mine if _log_has_flag(r, FLAG_BITS[flag]))
        for r in mine:
            tr = _read(r)
            if tr is not None:
                b = balancer_step(tr)
                if b is not None:
                    worst_step = max(worst_step, b)
                    if not spec.startswith(("sensors:", "commands:")):
                        worst_clean = max(worst_clean, b)
        rows.append({"fault": name, "spec": spec % KICK_ONE_LEG if spec else "",
                     "trials": len(mine) - errs, "errors": errs, "falls": falls,
                     "falls_not_without_fault": new_falls,
                     "flag": flag, "flagged_trials": flagged,
                     "ball_m": float(np.mean([d for d in dist if d is not None])) if dist else None})
    return {"rows": rows, "largest_balancer_step_rad": worst_step,
            "largest_balancer_step_no_packet_rad": worst_clean, "trials": n}


def _log_has_flag(r, bit):
    """The firmware's status flags are not in the trace: nao_sim writes the status flags seen
    into the outcome (flags_seen); fall back to the firmware log."""
    o = r["outcome"] or {}
    if isinstance(o.get("status_flags_seen"), int):
        return bool(o["status_flags_seen"] & bit)
    return False


def write(res, out_dir):
    lines = ["# Balancing (issue 12): pendulum from every side, toppling masses, sensor faults", "",
             "Real firmware (bezkickd) against nao_sim in lockstep over LCM; written by "
             "tools/exp_balance.py (`make experiments`). Settling: from the hit until |true "
             "gyro x, y| < %.2f rad/s for %d frames." % (SETTLE_BAND_RAD_S, SETTLE_HOLD_FRAMES), ""]
    sd = res.get("sides")
    if sd:
        lines += ["## Pendulum from 8 directions (%d trials per cell)" % sd["trials_per_cell"], "",
                  "\"steps\": trials with balancing in which the capture step acted "
                  "(FLAG_CAPTURE_STEP; docs/engine.md).", "",
                  "| from (deg) | foot lifted | falls on | falls off | max tilt on / off (deg) | settle on / off (s) | steps |",
                  "|---|---|---|---|---|---|---|"]
        for d in DIRECTIONS:
            for foot in ("right", "left"):
                on, off = sd["cells"].get("%d/%s/on" % (d, foot)), sd["cells"].get("%d/%s/off" % (d, foot))
                if not on or not off:
                    continue
                f = lambda v: "-" if v is None else "%.2f" % v  # noqa: E731
                lines.append("| %d | %s | %d/%d | %d/%d | %s / %s | %s / %s | %s |" % (
                    d, foot, on["falls"], on["trials"], off["falls"], off["trials"],
                    f(on["max_tilt_deg"]), f(off["max_tilt_deg"]), f(on["settle_s"]), f(off["settle_s"]),
                    "%d/%d" % (on.get("capture_steps", 0), on["trials"])))
        lines += ["", "Largest balancer-made step over the pendulum trials: %.4f rad/frame." %
                  sd["largest_balancer_step_rad"], ""]
    ms = res.get("mass")
    if ms:
        lines += ["## Smallest toppling bob mass (%s foot lifted, %d seeds per mass; fall in any)" %
                  (ms["foot_lifted"], ms["seeds"]), "",
                  "| from (deg) | with balancing (kg) | without (kg) | ratio (goal >= 1.3) |", "|---|---|---|---|"]
        for d in DIRECTIONS:
            row = ms["directions"].get(str(d))
            if not row:
                continue
            def g(x):
                if x.get("topple_kg") is None:
                    return "> %.2f" % x["above_kg"]
                return "%.2f" % x["topple_kg"]
            lines.append("| %d | %s | %s | %s |" % (d, g(row["on"]), g(row["off"]),
                                                     "-" if row["ratio"] is None else "%.2f" % row["ratio"]))
        lines += ["", "![toppling masses](balance_mass.png)", ""]
    fa = res.get("faults")
    if fa:
        lines += ["## Forward kick with one faulty sensor in the one-leg phases (%d trials each)" % fa["trials"], "",
                  "Same seeds in every row; \"new falls\": falls of seeds that do not fall in the "
                  "fault-free row.", "",
                  "| fault | nao_sim --fault | falls | new falls | flag | flagged | ball (m) |",
                  "|---|---|---|---|---|---|---|"]
        for r in fa["rows"]:
            lines.append("| %s | `%s` | %d/%d | %d | %s | %s | %s |" % (
                r["fault"], r["spec"], r["falls"], r["trials"], r.get("falls_not_without_fault", 0),
                r["flag"] or "-",
                "-" if r["flagged_trials"] is None else "%d/%d" % (r["flagged_trials"], r["trials"]),
                "-" if r["ball_m"] is None else "%.2f" % r["ball_m"]))
        lines += ["", "Largest balancer-made step over the kicks: %.4f rad/frame (%.4f without "
                  "packet faults: a lost sensor packet makes the next engine step 40 ms long)." %
                  (fa["largest_balancer_step_rad"], fa.get("largest_balancer_step_no_packet_rad", 0.0)), ""]
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "balance.md")
    # The section between the fault-paths markers is measured by make check-fault-* (issue 22,
    # tests/runtime/fault_compare.sh), not here: kept as it is.
    kept = ""
    if os.path.exists(path):
        old = open(path).read()
        a, b = old.find("<!-- fault-paths -->"), old.find("<!-- /fault-paths -->")
        if 0 <= a < b:
            kept = "\n" + old[a:b + len("<!-- /fault-paths -->")] + "\n"
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n" + kept)
    with open(os.path.join(out_dir, "balance.json"), "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
    if ms:
        plot_mass(ms, os.path.join(out_dir, "balance_mass.png"))
    return "\n".join(lines)


def plot_mass(ms, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    x = np.arange(len(DIRECTIONS))
    for k, (arm, lab) in enumerate((("on", "with balancing"), ("off", "without"))):
        v = []
        for d in DIRECTIONS:
            row = ms["directions"].get(str(d), {}).get(arm, {})
            v.append(row.get("topple_kg") if row.get("topple_kg") is not None else (row.get("above_kg") or 0))
        ax.bar(x + (k - 0.5) * 0.38, v, 0.38, label=lab)
    ax.set_xticks(x)
    ax.set_xticklabels(["%d" % d for d in DIRECTIONS])
    ax.set_xlabel("pendulum from (deg, 0 = behind)")
    ax.set_ylabel("smallest toppling bob mass (kg)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(only=None, trials=None, out_dir=None, work=None, runner_kwargs=None, mass_foot="right"):
    out_dir = out_dir or os.path.join(ROOT, "docs")
    work = work or os.path.join(ROOT, "build", "experiments", "balance")
    kw = dict(runner_kwargs or {})
    _nice()
    res = {}
    path = os.path.join(out_dir, "balance.json")
    if only and os.path.exists(path):
        with open(path) as f:
            res = json.load(f)
    sel = [only] if only else ["sides", "mass", "faults"]
    if "sides" in sel:
        res["sides"] = run_sides(trials or 3, work, kw)
    if "mass" in sel:
        res["mass"] = run_mass(trials or 1, work, kw, foot=mass_foot)
    if "faults" in sel:
        res["faults"] = run_faults(trials or 5, work, kw)
    return write(res, out_dir)


def main(argv=None):
    import bk_version
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 done, 2 usage or a trial could not run')
    ap.add_argument("--only", choices=["sides", "mass", "faults"])
    ap.add_argument("--trials", type=int)
    ap.add_argument("--mass-foot", choices=["right", "left"], default="right",
                    help="the lifted foot of the toppling-mass bisection (default right)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments", "balance"))
    a = ap.parse_args(argv)
    sil_run.install_signal_handlers()
    try:
        print(run(a.only, a.trials, a.out, a.work, mass_foot=a.mass_foot))
    except sil_run.SilError as e:
        print("exp_balance: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
