#!/usr/bin/python3
"""Balancing experiments (issues 12, 20), real firmware against nao_sim in SIL:

  sides   the paper's pendulum (section 5.2 rig) from 8 directions (every 45 deg, 0 = from
          behind), either foot lifted, balancing on and off: falls, motions given up (a
          capture step ends the motion), capture steps, false FLAG_IMU_FAULT, max tilt,
          settling time
  mass    per direction (right foot lifted), the smallest bob mass that topples the robot
          (bisection over --pendulum-mass) with the foot staying up (capture step off): the
          one-leg stage with the PIDs (stand_left as shipped), the paper's PIDs alone, no
          balancing, and the ceiling (tools/balance_ceiling.py's ratio times the unbalanced
          toppling mass)
  faults  the forward kick with one faulty sensor during its one-leg phases (nao_sim --fault),
          balancing on: falls, the fault's status flag seen, ball distance
  steps   the largest balancer-made step: per frame, |d com_tilt| + |d gyro_offset| on each
          axis (the joints the balancers move, upper bound) over the kick and the pendulum

  kickpush the bob (0.5 kg) hits kick_long in its one-leg phase (wind-up, just after the
          strike) from behind, the front and both sides, 3 trials per cell: falls with
          balancing as shipped, with the one-leg stage, and without (nao_sim
          --pendulum-in-kick), and where the falls go

  stance  the stance choice measured: the toppling masses (one-leg stage and without) of
          stand_left with its lifted foot at another height (the 35 mm of before) and with
          other one-leg COM targets (the foot centre, 10 mm back, the unbalanced robot's own
          COM, 18 mm inwards, the push-aware stance), each stance's standing HipRoll, torso
          roll and COM over the standing sole just before the hit (an unpushed trial), and its
          falls on the 0.5 kg rig from the 8 sides (one trial each, capture step on)

  sensitivity  the toppling masses from 90 and 180 deg (stage and without) with one unsourced
          sim parameter (gear efficiency, gyro delay and lag, servo kp and kd, sole friction, bob
          restitution) at either end of its range, and with the sourced alternatives that are
          not the default (B-Human's backlash, the V3.3 masses)

  paper   the paper's experiment (section 5.2): the pendulum from behind, the paper's PIDs only
          (capture step off) against no balancing, on the V3.3 robot (and the V5 for
          reference), both bob restitutions: falls, frames to the fall, settling time

    tools/exp_balance.py [--only sides|mass|faults|kickpush|stance|sensitivity|paper]
                         [--trials N]
                         [--mass-foot right|left]
                         [--out DIR] [--work DIR] [--rewrite]

Run by `make experiments` (tools/experiments.py calls run()); writes DIR/balance.md,
DIR/balance.json and DIR/balance_mass.png. Trials run niced (they are many)."""

import argparse
import functools
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sil_run  # noqa: E402
import sil_stats  # noqa: E402
import sil_trace  # noqa: E402
import balance_ceiling  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# the URDF read independently of the engine (make check-kinematics-oracle): the stance's COM
sys.path.insert(0, os.path.join(ROOT, "tests", "oracle"))
import fk_oracle  # noqa: E402
DIRECTIONS = [0, 45, 90, 135, 180, 225, 270, 315]  # deg, swing direction in the robot frame
SETTLE_BAND_RAD_S = 0.1      # settled: |true gyro| (x and y) below this for 0.25 s
SETTLE_HOLD_FRAMES = 12
PEND_DURATION_S = 9.0        # settle ~1.5 s + 3 s wait + 4.5 s after the hit
# The 8-side rig runs until stand_left can end even after a capture step it resumes from: the
# hit comes ~3.3 s into its 7.8 s, a step stops its clock for ~3.2 s (bk_capture_params_default:
# 0.15 + 1.5 + 1.0 + 0.5 s), so it ends ~12.5 s into the trial.
SIDES_DURATION_S = 13.5
MASS_LO_KG, MASS_HI_KG, MASS_STEPS = 0.25, 5.0, 6
JOINT_NAMES = fk_oracle.LOLA  # LoLA order (firmware/engine/bk_joints.h)
KICK_ONE_LEG = ("m0.62", "m2.4")  # kick_forward: phases lift_foot .. lower_foot (0.6-2.4 s)
FAULTS = [  # (name, --fault spec, the status flag that must show it, today's result)
    ("gyro off (NaN)", "gyro:off@%s-%s", "FLAG_GYRO_FAULT"),
    ("gyro stuck", "gyro:stuck@%s-%s", "FLAG_GYRO_FAULT"),
    ("gyro garbage 20 %", "gyro:garbage:p=0.2@%s-%s", "FLAG_GYRO_FAULT"),
    ("LHipRoll encoder +0.3 rad", "joint:LHipRoll:offset:0.3@%s-%s", "FLAG_JOINT_DEVIATION"),
    ("LKneePitch encoder jump +1.0 rad", "joint:LKneePitch:jump:1.0@%s-%s", "FLAG_JOINT_DEVIATION"),
    ("LAnklePitch encoder stuck", "joint:LAnklePitch:stuck@%s-%s", None),
    ("accelerometer off", "accel:off@%s-%s", "FLAG_IMU_FAULT"),
    ("accelerometer reads zeros", "accel:zero@%s-%s", "FLAG_IMU_FAULT"),
    ("FSRs garbage", "fsr:garbage@%s-%s", "FLAG_FSR_FAULT"),
    ("sensor packets lost 20 %", "sensors:loss:p=0.2@%s-%s", None),
    ("sensor packets 2 frames late", "sensors:delay:2@%s-%s", None),
    ("command packets duplicated", "commands:dup@%s-%s", None),
]
FLAG_BITS = {"FLAG_GYRO_FAULT": 2097152, "FLAG_JOINT_FAULT": 4194304,
             "FLAG_JOINT_DEVIATION": 8388608, "FLAG_IMU_FAULT": 16777216,
             "FLAG_FSR_FAULT": 33554432, "FLAG_CAPTURE_STEP": 67108864}


# Arms of the comparison: stand_left's balance section overridden (None: as shipped).
ARM_CP_NO_STEP = {"capture_step": False}                  # the one-leg stage, foot stays up
ARM_PID_NO_STEP = {"one_leg": "pid", "capture_step": False}  # the paper's PIDs alone


def motions_variant(work, name, balance, motion="stand_left"):
    """A copy of motions/ with one motion's balance section updated by `balance` (the firmware
    loads a directory); returns its path."""
    import shutil
    d = os.path.join(work, "motions_" + name)
    if os.path.isdir(d):
        shutil.rmtree(d)
    shutil.copytree(os.path.join(ROOT, "motions"), d)
    p = os.path.join(d, motion + ".json")
    with open(p) as f:
        m = json.load(f)
    m["balance"].update(balance)
    with open(p, "w") as f:
        json.dump(m, f, indent=1)
    return d


def _kw_for(kw, work, arm, motion="stand_left", name=None):
    """Runner kwargs for an arm (None: the shipped motions)."""
    if arm is None:
        return kw
    k = dict(kw)
    name = name or ("cp" if arm is ARM_CP_NO_STEP else "pid")
    cmd = list(kw.get("firmware_cmd") or sil_run.firmware_argv(kw.get("transport", "lcm")))
    mdir = motions_variant(work, name, arm, motion)
    if "--motions" in cmd and cmd.index("--motions") + 1 < len(cmd):
        cmd[cmd.index("--motions") + 1] = mdir
    else:
        cmd += ["--motions", mdir]
    k["firmware_cmd"] = cmd
    return k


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
                    sp = pend_spec("side_%03d_%s_%s_%02d" % (d, foot, "on" if bal else "off", k),
                                   d, foot, bal, 7000 + k)
                    sp["duration"] = SIDES_DURATION_S
                    specs.append(sp)
    rs = sil_run.run_batch(specs, os.path.join(work, "sides"), **kw)
    cells = {}
    worst_step = 0.0
    for r in rs:
        s = r["spec"]
        key = "%d/%s/%s" % (int(float(s["sim_args"][1])), s["foot"], "on" if s["balance"] else "off")
        c = cells.setdefault(key, {"trials": 0, "falls": 0, "errors": 0, "tilt": [], "settle": [],
                                   "steps": 0, "given_up": 0, "given_up_step": 0, "imu": 0,
                                   "done": 0, "done_step": 0})
        o = r["outcome"] or {}
        if r["error"] is not None:
            c["errors"] += 1
            continue
        c["trials"] += 1
        c["falls"] += 1 if o.get("fell") else 0
        c["steps"] += 1 if _log_has_flag(r, FLAG_BITS["FLAG_CAPTURE_STEP"]) else 0
        c["imu"] += 1 if _log_has_flag(r, FLAG_BITS["FLAG_IMU_FAULT"]) else 0
        # Given up: the engine ended stand_left before its end (a capture step's hold, or a fall);
        # by a step: the ones that did not fall (the motion given up for a step).
        c["given_up"] += 1 if o.get("request_state") == "aborted" else 0
        c["given_up_step"] += 1 if o.get("request_state") == "aborted" and not o.get("fell") else 0
        # Done: stand_left ran to its end (after a capture step too: the motion resumed).
        stepped = _log_has_flag(r, FLAG_BITS["FLAG_CAPTURE_STEP"])
        c["done"] += 1 if o.get("request_state") == "done" and not o.get("fell") else 0
        c["done_step"] += 1 if o.get("request_state") == "done" and not o.get("fell") and stepped else 0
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
                    "capture_steps": c["steps"], "given_up": c["given_up"],
                    "given_up_by_step": c["given_up_step"],
                    "done": c["done"], "done_after_step": c["done_step"],
                    "imu_fault_trials": c["imu"]}
    return {"cells": out, "largest_balancer_step_rad": worst_step, "trials_per_cell": n,
            "duration_s": SIDES_DURATION_S}


def _falls(direction, foot, balance, mass, seeds, work, kw, tag, extra=()):
    specs = [pend_spec("mass_%s_%03d_%s_%.3f_%d" % (tag, direction, "on" if balance else "off", mass, k),
                       direction, foot, balance, 7100 + k, mass) for k in range(seeds)]
    for s in specs:
        s["sim_args"] += list(extra)
    rs = sil_run.run_batch(specs, os.path.join(work, "mass"), **kw)
    return sum(1 for r in rs if (r["outcome"] or {}).get("fell")), sum(1 for r in rs if r["error"])


def _bisect(d, foot, bal, seeds, work, kw, tag, extra=()):
    """Smallest toppling mass in [MASS_LO_KG, MASS_HI_KG] (geometric bisection, MASS_STEPS)."""
    lo, hi = MASS_LO_KG, MASS_HI_KG
    f_hi, _ = _falls(d, foot, bal, hi, seeds, work, kw, tag + "hi", extra)
    if f_hi == 0:
        return {"topple_kg": None, "above_kg": hi}
    f_lo, _ = _falls(d, foot, bal, lo, seeds, work, kw, tag + "lo", extra)
    if f_lo > 0:
        return {"topple_kg": lo, "above_kg": None}
    for _ in range(MASS_STEPS):
        mid = math.sqrt(lo * hi)
        f, _ = _falls(d, foot, bal, mid, seeds, work, kw, tag + "mid", extra)
        if f > 0:
            hi = mid
        else:
            lo = mid
    return {"topple_kg": hi, "holds_kg": lo}


def run_mass(seeds, work, kw, foot="right"):
    """Bisection per direction: the smallest mass with a fall in any of `seeds` trials, for the
    one-leg stage (capture step off: the foot stays up), the paper's PIDs alone (capture step
    off) and no balancing; the ceiling from tools/balance_ceiling.py."""
    ceil = balance_ceiling.ceiling(DIRECTIONS)
    kw_cp = _kw_for(kw, work, ARM_CP_NO_STEP)
    kw_pid = _kw_for(kw, work, ARM_PID_NO_STEP)
    out = {}
    for d in DIRECTIONS:
        row = {"on": _bisect(d, foot, True, seeds, work, kw_cp, "cp"),
               "pid": _bisect(d, foot, True, seeds, work, kw_pid, "pid"),
               "off": _bisect(d, foot, False, seeds, work, kw, "off")}
        on, off, pid = row["on"].get("topple_kg"), row["off"].get("topple_kg"), row["pid"].get("topple_kg")
        row["ratio"] = (on / off) if on and off else None
        row["ratio_pid"] = (pid / off) if pid and off else None
        r = ceil["directions"][str(d)]["ratio"]
        row["ceiling_ratio"] = r
        row["ceiling_kg"] = off * r if off else None
        out[str(d)] = row
    return {"foot_lifted": foot, "seeds": seeds, "range_kg": [MASS_LO_KG, MASS_HI_KG],
            "directions": out, "ceiling_model": ceil["model"]}


# Stances of stand_left's one-leg phases compared (issue 20, "the stance is a documented
# quantity"): the lifted foot's sole height in lift_foot and hold (m below the hip midpoint; the
# standing sole is at -0.215). The shipped one is what motions/stand_left.json says.
STANCE_LIFT_Z = [("lifted 35 mm (before)", -0.180)]
# ...and the one-leg COM target (balance.one_leg_gains stance_x / stance_y, m: forward /
# outwards of the foot centre; the capture-point mode only, so the arm without balancing is
# the mass table's): the shipped one against the foot centre itself (before) and 10 mm back;
# and the shipped target with the push-aware stance on (bk_push_lean.h; stand_left keeps it
# off: it lengthened the pendulum's settling, docs/engine.md).
# (name, stance_x, stance_y or None: the shipped one minus 10 mm / "shipped", other gains)
STANCE_COM = [("COM target at the foot centre (before)", 0.0, 0.0, {}),
              ("COM target 10 mm behind the shipped one", None, None, {}),
              # where the unbalanced robot's own COM is before the hit (the probe's COM column:
              # ~9 mm ahead of the sole point, the shipped target puts it ~31 mm; stance_x
              # -0.005 measured to put the stage's there): the stance difference alone
              ("COM target at the unbalanced robot's own COM (stance_x -0.005)", -0.005,
               "shipped", {}),
              # 18 mm further inwards (towards the lifted foot): the HipRoll further off its
              # limit, more outer-edge margin; the side that loses it has the lifted foot
              ("COM target 18 mm further inwards (stance_y -0.024)", "shipped", -0.024, {}),
              ("shipped COM target with the push-aware stance (push_max 0.03, push_trigger 0.02)",
               "shipped", None, {"push_max": 0.03, "push_trigger": 0.02})]
STANCE_PROBE_MASS_KG = 0.05  # a bob too light to move the robot: the stance before the hit
STANCE_RIG_MASS_KG = 0.5     # the paper's bob: each stance's falls on the 8-side rig
URDF = os.path.join(ROOT, "sim_host", "models", "source", "naoV50.urdf")


def com_in_sole(q, foot="left"):
    """The whole-body COM (eq. 7) in the standing sole's frame (m: x forward, y outwards of
    that foot) from one joint vector (LoLA order), by tests/oracle/fk_oracle.py (the URDF read
    independently of the engine; the engine's bk_com_eq7_in_sole agrees within 0.01 mm, make
    check-kinematics-oracle)."""
    u = _urdf()
    qd, cache = fk_oracle.joint_angles(q), {}
    com, _ = fk_oracle.whole_body_com(u, qd, cache)
    r, sole = fk_oracle.sole_frame(u, "L" if foot == "left" else "R", qd, cache)
    v = r.T @ (com - sole)
    return float(v[0]), float(v[1]) if foot == "left" else -float(v[1])


@functools.lru_cache(maxsize=1)
def _urdf():
    """The V5 URDF, parsed once."""
    return fk_oracle.Urdf(URDF)


def stance_variant(work, name, lift_z, balance=None):
    """A copy of motions/ whose stand_left lifts the foot to lift_z (lift_foot's and hold's
    end points; lower_foot starts from there) and whose balance section is updated."""
    d = motions_variant(work, name, balance or {})
    p = os.path.join(d, "stand_left.json")
    with open(p) as f:
        m = json.load(f)
    for ph in m["phases"]:
        if ph["name"] in ("lift_foot", "hold"):
            for k in ("p2", "p3"):
                ph["curves"]["right_foot_pos"][k][2] = lift_z
    with open(p, "w") as f:
        json.dump(m, f, indent=1)
    return d


def _with_motions(kw, mdir):
    k = dict(kw)
    cmd = list(kw.get("firmware_cmd") or sil_run.firmware_argv(kw.get("transport", "lcm")))
    if "--motions" in cmd and cmd.index("--motions") + 1 < len(cmd):
        cmd[cmd.index("--motions") + 1] = mdir
    else:
        cmd += ["--motions", mdir]
    k["firmware_cmd"] = cmd
    return k


def _stance_probe(work, kw_on, kw_off, tag, foot="right"):
    """The stance just before the hit (an unpushed trial's impact frame): the standing hip's
    measured roll (rad; its limit is -0.379 for the left leg) and the torso roll (deg), with
    balancing (the one-leg stage) and without."""
    out = {}
    for arm, bal, k in (("on", True, kw_on), ("off", False, kw_off)):
        s = pend_spec("stance_%s_%s" % (tag, arm), 0, foot, bal, 7400, STANCE_PROBE_MASS_KG)
        r = sil_run.run_batch([s], os.path.join(work, "stance"), **k)[0]
        o, tr = r["outcome"] or {}, _read(r)
        i = o.get("impact_frame")
        hr = sil_trace.find(tr, "meas_LHipRoll" if foot == "right" else "meas_RHipRoll") if tr else None
        ro = sil_trace.find(tr, "torso_roll") if tr else None
        if i is None or hr is None or ro is None or i >= len(hr):
            out[arm] = None
            continue
        out[arm] = {"hip_roll_rad": float(hr[i]), "torso_roll_deg": math.degrees(float(ro[i])),
                    "fell": bool(o.get("fell"))}
        q = [sil_trace.find(tr, "meas_" + n) for n in JOINT_NAMES]
        if all(c is not None and i < len(c) for c in q):
            cx, cy = com_in_sole([c[i] for c in q], "left" if foot == "right" else "right")
            out[arm]["com_mm"] = [cx * 1000.0, cy * 1000.0]
    return out


def _stance_rig(work, kw, tag, foot="right"):
    """The paper's rig for one stance: the 0.5 kg bob from the 8 sides, one trial each,
    balancing on with the capture step as shipped; the falls (a stance that holds more from one
    side may need the step, and fall, from another)."""
    specs = []
    for d in DIRECTIONS:
        sp = pend_spec("rig_%s_%03d" % (tag, d), d, foot, True, 7000, STANCE_RIG_MASS_KG)
        sp["duration"] = SIDES_DURATION_S
        specs.append(sp)
    rs = sil_run.run_batch(specs, os.path.join(work, "stance_rig"), **kw)
    return {"falls": sum(1 for r in rs if (r["outcome"] or {}).get("fell")),
            "errors": sum(1 for r in rs if r["error"] is not None), "trials": len(rs),
            "fell_from": [d for d, r in zip(DIRECTIONS, rs) if (r["outcome"] or {}).get("fell")]}


def run_stance(work, kw, foot="right"):
    """Per stance variant, the toppling masses per direction (one seed, capture step off) of
    the one-leg stage and without, and the stance probe; the shipped stance's masses are the
    mass table's."""
    rows = [{"name": "shipped (motions/stand_left.json)", "lift_z": None,
             "probe": _stance_probe(work, _kw_for(kw, work, ARM_CP_NO_STEP), kw, "shipped", foot),
             "rig": _stance_rig(work, kw, "shipped", foot)}]
    for i, (name, z) in enumerate(STANCE_LIFT_Z):
        kw_on = _with_motions(kw, stance_variant(work, "stance%d_cp" % i, z, ARM_CP_NO_STEP))
        kw_off = _with_motions(kw, stance_variant(work, "stance%d" % i, z))
        row = {"name": name, "lift_z": z, "directions": {},
               "probe": _stance_probe(work, kw_on, kw_off, "v%d" % i, foot)}
        for d in DIRECTIONS:
            row["directions"][str(d)] = {
                "on": _bisect(d, foot, True, 1, work, kw_on, "st%d" % i).get("topple_kg"),
                "off": _bisect(d, foot, False, 1, work, kw_off, "st%d" % i).get("topple_kg")}
        rows.append(row)
    gains = balance_ceiling.stance_offset()
    for i, (name, sx, sy, extra) in enumerate(STANCE_COM):
        if sx is None:
            sx, sy = gains[0] - 0.010, gains[1]
        elif sx == "shipped":
            sx, sy = gains[0], gains[1] if sy is None else sy
        if sy == "shipped":
            sy = gains[1]
        arm = dict(ARM_CP_NO_STEP)
        with open(os.path.join(ROOT, "motions", "stand_left.json")) as f:
            og = dict((json.load(f)["balance"].get("one_leg_gains") or {}))
        og.update({"stance_x": sx, "stance_y": sy})
        og.update(extra)
        arm["one_leg_gains"] = og
        kw_on = _kw_for(kw, work, arm, name="stancecom%d" % i)
        rig_arm = {"one_leg_gains": og}  # the capture step as shipped
        kw_rig = _kw_for(kw, work, rig_arm, name="stancerig%d" % i)
        row = {"name": name, "lift_z": None, "stance_m": [sx, sy], "directions": {},
               "probe": _stance_probe(work, kw_on, kw, "c%d" % i, foot),
               "rig": _stance_rig(work, kw_rig, "c%d" % i, foot)}
        for d in DIRECTIONS:
            row["directions"][str(d)] = {
                "on": _bisect(d, foot, True, 1, work, kw_on, "sc%d" % i).get("topple_kg"),
                "off": None}
        rows.append(row)
    return {"rows": rows, "foot_lifted": foot}


# Unsourced sim parameters with a nao_sim option, over their plausible ranges (docs/sim.md
# "Model options" gives each range's reason): gear efficiency 0.59-0.81 (the sourced range
# around the default 0.65), gyro transport delay 0-40 ms (default 20) and lag 0-30 ms (default
# 10), servo kp and kd 0.5-2 x (default 1: stall at 0.05 rad of error, about critical
# damping), sole friction 0.5-1.2 (default 1.0), bob restitution 0.2-0.95 (default 0.5); and
# two sourced alternatives that are not the default: B-Human's joint play (1 x; 2 x if their
# figure is the play either side rather than its width) and the V3.3 robot's masses.
SENSITIVITY = [("gear efficiency", "--gear-efficiency", ["0.59", "0.81"]),
               ("gyro delay (s)", "--gyro-delay", ["0", "0.04"]),
               ("gyro lag (s)", "--gyro-lag", ["0", "0.03"]),
               ("servo kp (x default)", "--servo-kp-scale", ["0.5", "2"]),
               ("servo kd (x default)", "--servo-kd-scale", ["0.5", "2"]),
               ("sole friction", "--sole-friction", ["0.5", "1.2"]),
               ("bob restitution", "--bob-restitution", ["0.2", "0.95"]),
               ("backlash (x B-Human's)", "--backlash", ["1", "2"]),
               ("mass model", "--mass-model", ["v33"])]
SENSITIVITY_DIRS = [90, 180]


def _bisect_many(tasks, work, kw, seed=7100):
    """_bisect (one seed) for many (direction, foot, balance, extra args) tasks at once: every
    step's probes of all tasks go into one batch, so JOBS trials run side by side. The same
    probes, seeds and outcomes as _bisect task by task (lockstep trials are deterministic)."""
    st = [{"lo": MASS_LO_KG, "hi": MASS_HI_KG, "phase": "hi", "left": MASS_STEPS, "res": None}
          for _ in tasks]
    while True:
        probes = []
        for i, (t, s) in enumerate(zip(tasks, st)):
            if s["res"] is not None:
                continue
            m = {"hi": s["hi"], "lo": s["lo"]}.get(s["phase"], math.sqrt(s["lo"] * s["hi"]))
            sp = pend_spec("sens_%03d_%s_%03d_%s_%.3f" % (i, s["phase"], t[0], "on" if t[2] else "off", m),
                           t[0], t[1], t[2], seed, m)
            sp["sim_args"] += list(t[3])
            probes.append((i, m, sp))
        if not probes:
            return [s["res"] for s in st]
        rs = sil_run.run_batch([p[2] for p in probes], os.path.join(work, "sensitivity"), **kw)
        for (i, m, _sp), r in zip(probes, rs):
            s = st[i]
            fell = bool((r["outcome"] or {}).get("fell"))
            if s["phase"] == "hi":
                if not fell:
                    s["res"] = {"topple_kg": None, "above_kg": s["hi"]}
                else:
                    s["phase"] = "lo"
            elif s["phase"] == "lo":
                if fell:
                    s["res"] = {"topple_kg": s["lo"], "above_kg": None}
                else:
                    s["phase"] = "mid"
            else:
                if fell:
                    s["hi"] = m
                else:
                    s["lo"] = m
                s["left"] -= 1
                if s["left"] == 0:
                    s["res"] = {"topple_kg": s["hi"], "holds_kg": s["lo"]}


def run_sensitivity(work, kw, foot="right"):
    """Toppling masses (one seed) from the weakest sides, one-leg stage and without, with one
    unsourced parameter at either end of its range (all bisections of an arm side by side)."""
    kw_cp = _kw_for(kw, work, ARM_CP_NO_STEP)
    cases = [(name, flag, v) for name, flag, values in SENSITIVITY for v in values]
    res = {}
    for arm, bal, k in (("on", True, kw_cp), ("off", False, kw)):
        tasks = [(d, foot, bal, (flag, v)) for _n, flag, v in cases for d in SENSITIVITY_DIRS]
        for (d, _f, _b, (flag, v)), r in zip(tasks, _bisect_many(tasks, work, k)):
            res[(flag, v, d, arm)] = r.get("topple_kg")
    rows = []
    for name, flag, v in cases:
        rows.append({"parameter": name, "flag": flag, "value": v, "directions": {
            str(d): {"on": res[(flag, v, d, "on")], "off": res[(flag, v, d, "off")]} for d in SENSITIVITY_DIRS}})
    return {"rows": rows, "directions": SENSITIVITY_DIRS}


# The paper's experiment (section 5.2): the 0.5 kg pendulum from behind, the robot on one leg,
# ten trials with balancing and ten without; the paper's robot (V3.3) fell in 10 of 10 without
# (after about 75 frames) and stood in 10 of 10 with it, compensated after 125 frames (2.5 s).
# Here: the paper's balancing alone (balance.one_leg "pid", capture step off), the V3.3 masses,
# the bob's restitution at the default and at the elastic end of its range; the V3.3 robot with
# B-Human's joint play too (every sourced physics option on), and the V5 robot for reference.
PAPER_RESTITUTIONS = ["0.5", "0.95"]
PAPER_ROBOTS = [("v33", "V3.3 (the paper's)", ["--mass-model", "v33"]),
                ("v33_play", "V3.3 with B-Human's joint play", ["--mass-model", "v33", "--backlash", "1"]),
                ("v5", "V5 (nao_sim's default)", ["--mass-model", "v5"])]


def run_paper(n, work, kw, foot="right"):
    """The paper's pendulum from behind, PIDs only vs no balancing, per robot (mass model, joint
    play) and bob restitution: falls, frames from the hit to the fall, settling time, max tilt."""
    kw_pid = _kw_for(kw, work, ARM_PID_NO_STEP)
    cells = []
    for model, _label, robot_args in PAPER_ROBOTS:
        for e in PAPER_RESTITUTIONS:
            cell = {"mass_model": model, "bob_restitution": float(e)}
            for arm, bal, k in (("pid", True, kw_pid), ("off", False, kw)):
                specs = []
                for j in range(n):
                    sp = pend_spec("paper_%s_e%s_%s_%02d" % (model, e, arm, j), 0, foot, bal, 7400 + j)
                    sp["sim_args"] += list(robot_args) + ["--bob-restitution", e]
                    specs.append(sp)
                rs = sil_run.run_batch(specs, os.path.join(work, "paper"), **k)
                ok = [r for r in rs if r["error"] is None]
                fall_frames, settle, tilt = [], [], []
                for r in ok:
                    o = r["outcome"] or {}
                    tilt.append(o.get("max_torso_tilt_deg"))
                    if o.get("fell") and o.get("fall_time_s") is not None and o.get("impact_time_s") is not None:
                        fall_frames.append((o["fall_time_s"] - o["impact_time_s"]) / 0.02)
                    elif not o.get("fell"):
                        tr = _read(r)
                        if tr is not None:
                            settle.append(settle_time_s(tr, o))
                got = [v for v in settle if v is not None]
                cell[arm] = {"trials": len(ok), "errors": len(rs) - len(ok),
                             "falls": sum(1 for r in ok if (r["outcome"] or {}).get("fell")),
                             "given_up": sum(1 for r in ok if (r["outcome"] or {}).get("request_state") == "aborted"),
                             "fall_frames": float(np.mean(fall_frames)) if fall_frames else None,
                             "settle_s": float(np.mean(got)) if got else None,
                             "settle_max_s": float(np.max(got)) if got else None,
                             "unsettled": len(settle) - len(got),
                             "max_tilt_deg": float(np.mean([v for v in tilt if v is not None])) if tilt else None}
            cells.append(cell)
    # How far the paper's 0.5 kg is from toppling each robot from behind: the smallest toppling
    # mass (one seed, the bisection of the toppling table), PIDs only and without.
    for arm, bal, k in (("pid", True, kw_pid), ("off", False, kw)):
        tasks = [(0, foot, bal, list(robot_args) + ["--bob-restitution", e])
                 for _m, _l, robot_args in PAPER_ROBOTS for e in PAPER_RESTITUTIONS]
        for c, r in zip(cells, _bisect_many(tasks, work, k)):
            c[arm]["topple_kg"] = r.get("topple_kg")
    return {"trials": n, "foot_lifted": foot, "mass_kg": 0.5, "from_deg": 0, "cells": cells}


KICK_PUSH_MOTION = "kick_long"
# (name, release after the request (s), what the bob hits): it hits ~0.4 s after the release;
# kick_long's one-leg phases run 0.6-2.35 s (lift 0.6, strike_out 1.0-1.4, kick 1.4-1.55,
# take_foot_back 1.55-1.95), the request's motion starts with it.
KICK_PUSH_TIMES = [("wind-up", 0.8, "strike_out, 1.22 s into the motion"),
                   ("after the strike", 1.25, "take_foot_back, 1.66 s into the motion")]
KICK_PUSH_DIRS = [(0, "behind"), (180, "front"), (90, "right"), (270, "left")]
ARM_KICK_CP = {"one_leg": "capture_point", "capture_step": True}
ARM_KICK_NO_STEP = {"capture_step": False}  # the PIDs alone (kick_long's balancing before the step)
KICK_PUSH_TRIALS = 3   # seeds 7300.. per cell and arm (the goal is 0 falls: one trial hid
                       # the cells that fall in some seeds, e.g. the wind-up from the right)
FALL_TILT_DEG = 40.0   # the torso past this: the fall's heading is read here


def fall_heading(trace):
    """Where a fallen robot went (deg in the robot frame: 0 forward, 90 left, 180 back, -90
    right; torso roll > 0 is the right side down) and how long after the hit (s), read at the
    first frame with the torso tilted FALL_TILT_DEG; (None, None) when it never got there."""
    tilt, roll, pitch = (sil_trace.find(trace, k) for k in ("torso_tilt_deg", "torso_roll", "torso_pitch"))
    t, c = sil_trace.find(trace, "t"), sil_trace.find(trace, "pendulum_contact")
    if tilt is None or roll is None or pitch is None:
        return None, None
    i = sil_trace.first_index(tilt, lambda v: v >= FALL_TILT_DEG)
    if i is None:
        return None, None
    heading = math.degrees(math.atan2(-roll[i], pitch[i]))
    imp = sil_trace.first_index(c, lambda v: v > 0.5) if c is not None else None
    after = t[i] - t[imp] if t is not None and imp is not None and imp <= i else None
    return heading, after


def mean_heading(degs):
    """Circular mean of headings (deg, in (-180, 180]), None for none."""
    if not degs:
        return None
    x = sum(math.cos(math.radians(d)) for d in degs)
    y = sum(math.sin(math.radians(d)) for d in degs)
    return math.degrees(math.atan2(y, x))


def run_kickpush(n, work, kw, mass=0.5):
    """The bob hits kick_long (right foot kicking) in its one-leg phase: falls with balancing
    as shipped (the PIDs and the capture step), with the PIDs alone, with the one-leg stage and
    the gated capture step, and without."""
    arms = [("on", True, kw),
            ("nostep", True, _kw_for(kw, work, ARM_KICK_NO_STEP, KICK_PUSH_MOTION, "kick_nostep")),
            ("stage", True, _kw_for(kw, work, ARM_KICK_CP, KICK_PUSH_MOTION, "kick_cp")),
            ("off", False, kw)]
    out = {"mass_kg": mass, "motion": KICK_PUSH_MOTION, "trials": n, "cells": []}
    for tname, wait, what in KICK_PUSH_TIMES:
        for d, dname in KICK_PUSH_DIRS:
            cell = {"time": tname, "what": what, "from_deg": d, "from": dname}
            for arm, bal, k in arms:
                specs = [{"name": "kickpush_%s_%d_%s_%d" % (tname.replace(" ", "_"), d, arm, j),
                          "scenario": "kick", "motion": KICK_PUSH_MOTION, "foot": "right",
                          "balance": bal, "seed": 7300 + j, "timeout": 120.0, "duration": 8.0,
                          "sim_args": ["--pendulum-in-kick", "--pendulum-wait", "%g" % wait,
                                       "--pendulum-direction", "%g" % d,
                                       "--pendulum-mass", "%.3f" % mass]} for j in range(n)]
                rs = sil_run.run_batch(specs, os.path.join(work, "kickpush"), **k)
                ok = [r for r in rs if r["error"] is None]
                heads, afters = [], []
                for r in ok:
                    tr = _read(r) if (r["outcome"] or {}).get("fell") else None
                    if tr is not None:
                        hd, af = fall_heading(tr)
                        if hd is not None:
                            heads.append(hd)
                        if af is not None:
                            afters.append(af)
                cell[arm] = {"trials": len(ok),
                             "falls": sum(1 for r in ok if (r["outcome"] or {}).get("fell")),
                             "steps": sum(1 for r in ok if _log_has_flag(r, FLAG_BITS["FLAG_CAPTURE_STEP"])),
                             "kicked": sum(1 for r in ok if (r["outcome"] or {}).get("ball_distance_m")),
                             "fall_heading_deg": mean_heading(heads),
                             "fall_after_hit_s": float(np.mean(afters)) if afters else None}
            out["cells"].append(cell)
    return out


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
    lines = ["# Balancing (issues 12, 20): pendulum from every side, toppling masses, the ceiling, "
             "the stance, sensor faults, the sim's sensitivity, the paper comparison", "",
             "Real firmware (bezkickd) against nao_sim in lockstep over LCM; written by "
             "tools/exp_balance.py (`make experiments`). Settling: from the hit until |true "
             "gyro x, y| < %.2f rad/s for %d frames." % (SETTLE_BAND_RAD_S, SETTLE_HOLD_FRAMES), "",
             "What balances a one-leg phase is the motion's choice (balance.one_leg): the paper's "
             "PIDs alone (\"pid\", equations 7-13, the baseline and every kick's default) or the "
             "capture-point stage beside them (\"capture_point\", stand_left: "
             "firmware/engine/bk_one_leg_balancer.h - the push e = capture point minus the "
             "motion's own undisturbed one, a hip turn into the fall as a pulse within the "
             "servo's speed, an optional ankle lean and swing-leg counterweight). The capture "
             "step stays behind it as the last resort: it needs the capture point 25 mm beyond "
             "the sole (the hip's reach) and a push of 10 mm, so an unpushed motion never steps, "
             "and makes no step where a low lifted foot (at most 25 mm up) catches the roll by "
             "itself, none outwards over the standing sole's outer side (out of the lifted "
             "foot's reach) and none on a rebound the stage is catching (the capture point "
             "beyond the side opposite to the push's direction, more than 120 deg from it, "
             "with its excess shrinking or within 50 mm, unless it rests there for 8 frames; "
             "on the paper's PIDs too: kick_long) (docs/engine.md).", ""]
    sd = res.get("sides")
    if sd:
        lines += ["## Pendulum from 8 directions (%d trials per cell)" % sd["trials_per_cell"], "",
                  "Balancing on: stand_left as shipped (the one-leg stage beside the paper's PIDs, "
                  "the capture step behind it as the last resort). \"given up\": trials with "
                  "balancing in which the firmware ended the motion early, by a capture step's "
                  "hold (the robot up) / by a fall; \"steps\": trials with balancing in which the "
                  "capture step acted (FLAG_CAPTURE_STEP); \"never\": trials up that did not "
                  "settle before the trial's end; \"done\": trials with balancing in "
                  "which stand_left ran to its end, up (\"after a step\": it resumed after a "
                  "capture step: the foot back up, its clock on from where it stopped); trials "
                  "of %s s; \"false IMU fault\": trials (on and "
                  "off) with FLAG_IMU_FAULT, none of which has a faulty IMU; settle: the mean, "
                  "and the slowest trial with balancing (goal 2.5 s, the paper)." %
                  ("%g" % sd["duration_s"] if sd.get("duration_s") else "%g" % PEND_DURATION_S), "",
                  "| from (deg) | foot lifted | falls on | falls off | given up (step / fall) | done (after a step) | steps | false IMU fault | max tilt on / off (deg) | settle on / off (s) | slowest settle on (s) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        tot = {"cells": 0, "falls": 0, "steps": 0, "slow": 0, "imu": 0, "trials": 0,
               "done": 0, "resumed": 0, "on_trials": 0}
        for d in DIRECTIONS:
            for foot in ("right", "left"):
                on, off = sd["cells"].get("%d/%s/on" % (d, foot)), sd["cells"].get("%d/%s/off" % (d, foot))
                if not on or not off:
                    continue
                f = lambda v: "-" if v is None else "%.2f" % v  # noqa: E731
                by_step = on.get("given_up_by_step")
                # (a balance.json from before the split: the total only)
                given = ("%d (step or fall)" % on.get("given_up", 0) if by_step is None else
                         "%d / %d" % (by_step, on.get("given_up", 0) - by_step))
                if by_step is None:
                    by_step = on.get("given_up", 0) - on["falls"]
                done = ("-" if on.get("done") is None else
                        "%d/%d (%d)" % (on["done"], on["trials"], on.get("done_after_step", 0)))
                lines.append("| %d | %s | %d/%d | %d/%d | %s | %s | %d/%d | %d/%d | %s / %s | %s / %s | %s |" % (
                    d, foot, on["falls"], on["trials"], off["falls"], off["trials"], given, done,
                    on.get("capture_steps", 0), on["trials"],
                    on.get("imu_fault_trials", 0) + off.get("imu_fault_trials", 0),
                    on["trials"] + off["trials"],
                    f(on["max_tilt_deg"]), f(off["max_tilt_deg"]), f(on["settle_s"]), f(off["settle_s"]),
                    f(on.get("settle_max_s")) + (" (%d never)" % on["unsettled"] if on.get("unsettled") else "")))
                tot["cells"] += 1
                tot["falls"] += 1 if on["falls"] else 0
                tot["steps"] += 1 if by_step else 0
                tot["slow"] += 1 if (on["falls"] == 0 and (on.get("settle_max_s") is None or
                                                           on["settle_max_s"] > 2.5 or
                                                           on.get("unsettled"))) else 0
                tot["imu"] += on.get("imu_fault_trials", 0) + off.get("imu_fault_trials", 0)
                tot["trials"] += on["trials"] + off["trials"]
                tot["done"] += on.get("done", 0)
                tot["resumed"] += on.get("done_after_step", 0)
                tot["on_trials"] += on["trials"]
        lines += ["", "With balancing (goal: 0 falls, 0 motions given up, settled within 2.5 s): "
                  "cells with a fall %d of %d, cells with a motion given up for a step %d, cells "
                  "that stayed up but settled later than 2.5 s (or never) %d; false IMU faults "
                  "%d of %d trials." % (tot["falls"], tot["cells"], tot["steps"], tot["slow"],
                                        tot["imu"], tot["trials"]) +
                  (" Motions done with balancing: %d of %d trials, %d of them after a capture step "
                   "(resumed)." % (tot["done"], tot["on_trials"], tot["resumed"])
                   if any("done" in c for c in sd["cells"].values()) else ""), "",
                  "Largest balancer-made step over the pendulum trials: %.4f rad/frame." %
                  sd["largest_balancer_step_rad"], ""]
        # Where the rig's 0.5 kg is beyond the one-leg ceiling (the mass table below): a fall
        # there is physics unless a step catches it (docs/engine.md "Capture step").
        ceil = {d: ((res.get("mass") or {}).get("directions", {}).get(str(d)) or {}).get("ceiling_kg")
                for d in DIRECTIONS}
        over = ["%d deg (%.2f kg)" % (d, c) for d, c in sorted(ceil.items()) if c is not None and c < 0.5]
        if over:
            lines += ["The rig's 0.5 kg is beyond the computed one-leg ceiling (right foot lifted, "
                      "the mass table below) from %s: there only a step can keep the robot up." %
                      ", ".join(over), ""]
    ms = res.get("mass")
    if ms:
        lines += ["## Smallest toppling bob mass (%s foot lifted, %d seeds per mass; fall in any)" %
                  (ms["foot_lifted"], ms["seeds"]), "",
                  "The foot stays up (capture step off). \"one-leg stage\": stand_left's "
                  "capture-point stage beside the PIDs; \"PIDs only\": the paper's balancing "
                  "(balance.one_leg \"pid\"), the paper comparison; \"ceiling\": the "
                  "unbalanced toppling mass times tools/balance_ceiling.py's ratio (rigid body, "
                  "ankle and hip strategies within the servo model's torque, speed and range).", "",
                  "| from (deg) | one-leg stage (kg) | PIDs only (kg) | without (kg) | ceiling (kg) | ratio stage / without (goal >= 1.3 or within 10 % of the ceiling) | ratio PIDs / without | goal met (ratio or ceiling; >= 0.6 kg) |",
                  "|---|---|---|---|---|---|---|---|"]
        met = [0, 0]
        for d in DIRECTIONS:
            row = ms["directions"].get(str(d))
            if not row:
                continue
            def g(x):
                if x is None:
                    return "-"
                if x.get("topple_kg") is None:
                    return "> %.2f" % x["above_kg"]
                return "%.2f" % x["topple_kg"]
            def h(v):
                return "-" if v is None else "%.2f" % v
            on_kg, ck, ra = (row.get("on") or {}).get("topple_kg"), row.get("ceiling_kg"), row.get("ratio")
            g1 = on_kg is not None and ((ra is not None and ra >= 1.3) or
                                        (ck is not None and on_kg >= 0.9 * ck))
            g2 = on_kg is not None and on_kg >= 0.6
            met[0] += g1
            met[1] += g2
            lines.append("| %d | %s | %s | %s | %s | %s | %s | %s; %s |" % (
                d, g(row.get("on")), g(row.get("pid")), g(row.get("off")), h(row.get("ceiling_kg")),
                h(row.get("ratio")), h(row.get("ratio_pid")), "yes" if g1 else "no",
                "yes" if g2 else "no"))
        lines += ["", "Goals met: the ratio or the ceiling in %d of %d directions, >= 0.6 kg in %d "
                  "of %d." % (met[0], len(DIRECTIONS), met[1], len(DIRECTIONS)),
                  "", "![toppling masses](balance_mass.png)", ""]
    kp = res.get("kickpush")
    if kp:
        lines += ["## Pushes during a kick (%s, right foot kicking, %.1f kg bob, %d trial(s) per cell)" %
                  (kp["motion"], kp["mass_kg"], kp["trials"]), "",
                  "nao_sim --pendulum-in-kick: the rig of the paper hits the robot in the kick's "
                  "one-leg phase. \"as shipped\": kick_long's balancing (the paper's PIDs and "
                  "the capture step as the last resort, no step on a rebound the PIDs hold; a "
                  "step ends the kick: status aborted, reason capture step); "
                  "\"PIDs alone\": balance.capture_step false; \"one-leg stage\": kick_long "
                  "with balance.one_leg \"capture_point\" and the capture step behind it; "
                  "\"steps\": trials in which the capture step acted; \"kicked\": trials in "
                  "which the ball moved; \"falls go\": the mean heading of the falls (deg in the "
                  "robot frame: 0 forward, 90 left, 180 back, -90 right) when the torso passed "
                  "%.0f deg, and how long after the hit (s)." % FALL_TILT_DEG, "",
                  "| push | from | falls as shipped (steps) | falls with the PIDs alone | falls with the one-leg stage (steps) | falls without balancing | kicked (shipped / PIDs / stage / off) | falls go: shipped / PIDs / stage / off (deg, s) |",
                  "|---|---|---|---|---|---|---|---|"]

        def went(a):
            hd, af = a.get("fall_heading_deg"), a.get("fall_after_hit_s")
            if hd is None:
                return "-"
            return "%.0f, %s" % (hd, "%.2f" % af if af is not None else "-")
        none = {"falls": 0, "trials": 0, "steps": 0, "kicked": 0}
        for c in kp["cells"]:
            on, ns, st, off = c["on"], c.get("nostep", none), c["stage"], c["off"]
            lines.append("| %s (%s) | %s | %d/%d (%d) | %d/%d | %d/%d (%d) | %d/%d | %d / %d / %d / %d | %s / %s / %s / %s |" % (
                c["time"], c["what"], c["from"], on["falls"], on["trials"], on["steps"],
                ns["falls"], ns["trials"], st["falls"], st["trials"], st["steps"], off["falls"],
                off["trials"], on["kicked"], ns["kicked"], st["kicked"], off["kicked"],
                went(on), went(ns), went(st), went(off)))
        # The last resort (issue 20): a step where the PIDs alone stay up is a motion given up
        # for nothing.
        spare = [c for c in kp["cells"] if c.get("nostep") and c["nostep"]["falls"] == 0]
        lines += ["", "The capture step as the last resort: in the %d cells where the PIDs alone "
                  "never fell, the shipped kick stepped in %d of %d trials." % (
                      len(spare), sum(c["on"]["steps"] for c in spare),
                      sum(c["on"]["trials"] for c in spare))]
        lines += [""]
    se = res.get("sensitivity")
    if se:
        ms0 = (res.get("mass") or {}).get("directions", {})
        hdr = " | ".join("from %d: stage / without (kg)" % d for d in se["directions"])
        lines += ["## Sensitivity to the unsourced sim parameters (one seed, right foot lifted)", "",
                  "stand_left as shipped (the lifted foot 20 mm up), the capture step off. "
                  "The smallest toppling bob mass from the weakest sides with one parameter at "
                  "either end of its plausible range (docs/sim.md \"Model options\" gives each "
                  "range and its reason), the rest at the defaults; the first row is the default "
                  "(the toppling table above). Backlash and the V3.3 masses are sourced "
                  "alternatives, not the default (docs/sim.md). \"> 5\": no fall up to the "
                  "bisection's 5 kg. The bisection (%d steps from %.2f-%.1f kg) resolves %.0f %%: "
                  "masses that close are the same." % (
                      MASS_STEPS, MASS_LO_KG, MASS_HI_KG,
                      100 * ((MASS_HI_KG / MASS_LO_KG) ** (0.5 ** MASS_STEPS) - 1)), "",
                  "| parameter | value | " + hdr + " |", "|---|---|" + "---|" * len(se["directions"])]
        def kg(v):
            return "> 5" if v is None else "%.2f" % v
        lines.append("| (defaults) | | " + " | ".join(
            "%s / %s" % (kg((ms0.get(str(d), {}).get("on") or {}).get("topple_kg")),
                         kg((ms0.get(str(d), {}).get("off") or {}).get("topple_kg")))
            for d in se["directions"]) + " |")
        for r in se["rows"]:
            lines.append("| %s | %s | %s |" % (r["parameter"], r["value"], " | ".join(
                "%s / %s" % (kg(r["directions"][str(d)]["on"]), kg(r["directions"][str(d)]["off"]))
                for d in se["directions"])))
        lines += [""]
    pc = res.get("paper")
    if pc:
        lines += paper_section(pc)
    lines += ["## Before the one-leg stage (docs/balance.md at main 0c945ff, the same runs)", "",
              "PIDs plus the capture step on every one-leg hit: the 0.5 kg rig from 8 sides with the "
              "right foot lifted fell at 90, 135 and 225 deg and the capture step acted in 48 of 48 "
              "balanced trials (every direction, also from behind, where the unbalanced robot stays "
              "up), so every trial that stayed up was a motion given up; FLAG_IMU_FAULT was raised "
              "by the hit itself (12 of 12 hits from behind and the front in one run). Smallest "
              "toppling masses with / without balancing (capture step on, right foot lifted): "
              "0.81 / 0.84 (0 deg), 0.73 / 0.73 (45), 0.44 / 0.48 (90), 0.36 / 0.30 (135), "
              "0.53 / 0.40 (180), 0.42 / 0.30 (225), 0.88 / 0.46 (270), 0.73 / 0.81 (315) kg.", ""]
    lines += ceiling_section()
    lines += stance_section(res)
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


def paper_section(pc):
    """The paper comparison table (run_paper)."""
    labels = {k: lab for k, lab, _a in PAPER_ROBOTS}
    lines = ["## The paper comparison: the pendulum from behind, the paper's balancing (%d trials per cell)" %
             pc["trials"], "",
             "The paper's experiment (section 5.2): %.1f kg bob on a 45 cm rope from an 80 cm rack, "
             "released at 90 deg, hitting the robot from behind at 35 cm while it stands on the "
             "left leg (the %s foot lifted, stand_left). Balancing as in the paper: the PIDs alone "
             "(balance.one_leg \"pid\", capture step off); the robot's masses the V3.3's "
             "(nao_sim --mass-model v33; the firmware's robot model stays the V5's: it does not "
             "know which robot it is on), also with B-Human's joint play (--backlash 1), and the "
             "V5 robot for reference; the bob's restitution at the default and at the elastic "
             "end of its range (nao_sim --bob-restitution). \"frames to fall\": from the hit, "
             "20 ms frames; settling as above, over the trials that stayed up; the toppling mass "
             "from behind by the bisection of the toppling table (one seed, 4.8 %%). The paper's robot: "
             "without balancing 10/10 falls after about 75 frames, with balancing 10/10 standing, "
             "compensated after 125 frames (2.5 s)." % (pc["mass_kg"], pc["foot_lifted"]), "",
             "| robot | bob restitution | falls PIDs / without | frames to fall PIDs / without | "
             "settle PIDs / without (s: mean, max; never settled) | max tilt PIDs / without (deg) | given up (PIDs) | "
             "toppling mass from behind PIDs / without (kg) |",
             "|---|---|---|---|---|---|---|---|"]

    def f(v, fmt="%.2f"):
        return "-" if v is None else fmt % v

    def t(arm):
        if "topple_kg" not in arm:
            return "-"
        return "> %.0f" % MASS_HI_KG if arm["topple_kg"] is None else "%.2f" % arm["topple_kg"]
    for c in pc["cells"]:
        a, b = c["pid"], c["off"]
        lines.append("| %s | %.2f | %d/%d / %d/%d | %s / %s | %s, %s; %d / %s, %s; %d | %s / %s | %d/%d | %s / %s |" % (
            labels.get(c["mass_model"], c["mass_model"]), c["bob_restitution"],
            a["falls"], a["trials"], b["falls"], b["trials"],
            f(a["fall_frames"], "%.0f"), f(b["fall_frames"], "%.0f"),
            f(a["settle_s"]), f(a["settle_max_s"]), a["unsettled"],
            f(b["settle_s"]), f(b["settle_max_s"]), b["unsettled"],
            f(a["max_tilt_deg"], "%.1f"), f(b["max_tilt_deg"], "%.1f"), a["given_up"], a["trials"],
            t(a), t(b)))
    lines += [""]
    return lines


def ceiling_section():
    """The ceiling and the stance margins (tools/balance_ceiling.py; no SIL)."""
    c = balance_ceiling.ceiling(DIRECTIONS)
    m = c["model"]
    sole = balance_ceiling.SOLE
    cx, cy = balance_ceiling.COM_IN_SOLE
    lines = ["## The ceiling: the largest push survivable without a step", "",
             "tools/balance_ceiling.py (its docstring has the model and every assumption): a rigid "
             "robot of %.2f kg, COM %.3f m high, the centre of pressure anywhere in the sole (the "
             "ankle strategy: a stiff ankle already holds the edge, the unbalanced robot too), and "
             "the hip strategy: everything above the standing hip (%.2f kg, J = %.3f kg m^2 about "
             "the roll axis, %.3f about the pitch axis) turned into the fall along the servo "
             "model's torque-speed line (7.78 Nm / 4.1 rad/s roll, 5.06 Nm / 6.4 rad/s pitch, "
             "docs/sim.md) and braked within the joint's range from the stance (at most %.1f rad). "
             "The hip moves the capture point's limit beyond the sole edge by: %s. The ratio is "
             "the distance from the COM to that grown outline along the push over the distance to "
             "the sole edge; the capture point's initial excess grows linearly with the bob's "
             "impulse, so the ceiling mass is the ratio times the unbalanced toppling mass." % (
                 m["mass_kg"], m["com_height_m"], m["mass_above_hip_kg"],
                 m["hip_roll_inertia_kg_m2"], m["hip_pitch_inertia_kg_m2"],
                 balance_ceiling.HIP_TURN_CAP_RAD,
                 ", ".join("%s %.0f mm" % (k, v * 1000) for k, v in sorted(m["hip_delta_m"].items()))),
             "", "| from (deg) | sole margin along the push (mm) | with the hip strategy (mm) | ceiling ratio |",
             "|---|---|---|---|"]
    for d in DIRECTIONS:
        v = c["directions"][str(d)]
        lines.append("| %d | %.0f | %.0f | %.2f |" % (d, v["margin_m"] * 1000, v["with_hip_m"] * 1000,
                                                     v["ratio"]))
    st = balance_ceiling.stance_offset()
    lines += ["", "Towards the lifted foot (225-315 deg with the right foot lifted) the hip "
              "strategy has little room in the model: the stance puts the standing HipRoll near "
              "the joint limit (%.3f rad, limit -0.379; measured just before the hit) to carry "
              "the body over the left foot, and turning the torso into a fall to the right needs "
              "it lower still (with the foot centre as the target it was -0.341 and the reach "
              "4 mm). There the model is no bound: what it leaves out - the gyro PID's and the "
              "stage's static torso lean against the fall (room the other way: +1.1 rad), and "
              "the lifted foot, which catches a roll towards its side (stand_left lifts it 20 mm: "
              "about 11 deg of roll at 0.1 m from the standing foot; not checked per trial: a "
              "fall is the torso's tilt, docs/sim.md) - keeps the measured toppling masses "
              "there above the ceiling. The ceiling's mass scale is the unbalanced robot's "
              "toppling mass, whose COM is where the motion alone puts it: a stance change moves "
              "the ratio, not that scale." % balance_ceiling.STANCE["roll"][0], "",
              "## Stance: COM-to-edge margins of the one-leg phases", "",
              "With balancing on, the COM balancer holds the COM's ground point at its target in "
              "every one-leg phase: the foot centre (bk_com_balancer.h: the FSR centroid, 20 mm "
              "ahead of the sole point and 4 mm outwards) for the kicks' lift / wind-up / strike "
              "/ return phases (balance.one_leg \"pid\"), and for stand_left (\"capture_point\") "
              "the foot centre moved by its stance (balance.one_leg_gains stance_x %+.0f mm, "
              "stance_y %+.0f mm outwards), so the margins are the sole outline's distances from "
              "it (bk_robot_model: toe %.0f, heel %.0f, inner %.0f, outer %.0f mm from the sole "
              "point):" % (st[0] * 1000, st[1] * 1000, sole["front"] * 1000, sole["back"] * 1000,
                           sole["inner"] * 1000, sole["outer"] * 1000), "",
              "| edge | stand_left (mm) | the kicks (mm) | pushes that use it |", "|---|---|---|---|",
              "| toe | %.0f | %.0f | from behind (0 deg) |" % ((sole["front"] - cx) * 1000,
                                                            (sole["front"] - 0.020) * 1000),
              "| heel | %.0f | %.0f | from the front (180 deg) |" % ((sole["back"] + cx) * 1000,
                                                                   (sole["back"] + 0.020) * 1000),
              "| outer side | %.0f | %.0f | from the lifted foot's side (90 deg, right foot lifted) |" %
              ((sole["outer"] - cy) * 1000, (sole["outer"] - 0.004) * 1000),
              "| inner side | %.0f | %.0f | towards the lifted foot (270 deg) |" %
              ((sole["inner"] + cy) * 1000, (sole["inner"] + 0.004) * 1000),
              "", "The unpushed robot in nao_sim leans a little on top of that (stand_left: ~3 deg "
              "of roll towards the lifted foot's side; the one-leg stage learns it as its bias). "
              "stand_left's stance is chosen for the robot's sake, for the weakest direction: "
              "the pushes from the front (135-225 deg) topple it first, so the target moves "
              "forward (more heel margin: 20 mm puts the smallest toppling mass of the 8 "
              "directions above the paper's 0.5 kg bob; 10 mm left 135 and 225 deg at 0.42 kg), "
              "and a little inwards, which takes the standing HipRoll off its limit (-0.310 "
              "instead of -0.341 rad) and gives the outer edge, which no lifted foot catches, the "
              "margin; the inner side has the lifted foot. The offset is a feedforward lean as "
              "well as the COM PID's target, ramped at 0.015 m/s and out before the other foot "
              "lands (bk_com_balancer.h, \"Stance\"): before that it was left to the PID's "
              "integral, which had not reached it at the hit and had not unwound it at the "
              "motion's end. What each choice costs and gains per direction: the stance table "
              "below (the foot centre itself, and 10 mm back).", ""]
    return lines


def stance_section(res):
    """The measured stance comparison (run_stance)."""
    st = res.get("stance")
    if not st:
        return []
    ms = (res.get("mass") or {}).get("directions", {})
    f = lambda v: "-" if v is None else "%.2f" % v  # noqa: E731
    lines = ["### The stance measured: COM target and lifted-foot height (%s foot lifted, 1 "
             "seed, capture step off)" % st["foot_lifted"], "",
             "The smallest toppling bob mass per direction (kg, one-leg stage / without) for "
             "stand_left as shipped (the toppling table above), with another COM target (the "
             "capture-point mode's stance: \"without\" is the mass table's, the target is that "
             "mode's) and with the lifted foot at another height; \"before the hit\": the standing HipRoll (rad, measured; its "
             "limit -0.379), the torso roll (deg, + right side down) and the whole-body COM over "
             "the standing sole point (mm forward, outwards; eq. 7 from the measured joints) at "
             "the impact frame of a %.2f kg bob, stage / without; the rig: the paper's %.1f kg "
             "bob from the 8 sides, one trial each, balancing as shipped with that stance (the "
             "capture step on)." % (STANCE_PROBE_MASS_KG, STANCE_RIG_MASS_KG), "",
             "| stance | " + " | ".join("from %d" % d for d in DIRECTIONS) +
             " | HipRoll before the hit | torso roll before the hit | COM before the hit (mm) "
             "| %.1f kg rig: falls |" % STANCE_RIG_MASS_KG,
             "|---" * (len(DIRECTIONS) + 5) + "|"]
    for row in st["rows"]:
        cells = []
        for d in DIRECTIONS:
            own = row["lift_z"] is not None or row.get("stance_m") is not None
            v = row["directions"].get(str(d), {}) if own else ms.get(str(d), {})
            on = v.get("on") if own else v.get("on", {}).get("topple_kg")
            off = v.get("off") if own else v.get("off", {}).get("topple_kg")
            if off is None and row.get("stance_m") is not None:
                off = (ms.get(str(d), {}).get("off") or {}).get("topple_kg")
            cells.append("%s / %s" % (f(on), f(off)))
        pr = row.get("probe") or {}
        hr = " / ".join("-" if not pr.get(a) else "%.3f" % pr[a]["hip_roll_rad"] for a in ("on", "off"))
        tr = " / ".join("-" if not pr.get(a) else "%.1f" % pr[a]["torso_roll_deg"] for a in ("on", "off"))
        cm = " / ".join("-" if not (pr.get(a) or {}).get("com_mm") else
                        "%+.0f, %+.0f" % tuple(pr[a]["com_mm"]) for a in ("on", "off"))
        rig = row.get("rig")
        rg = "-" if not rig else "%d/%d%s" % (rig["falls"], rig["trials"], (
            " (from %s)" % ", ".join(str(d) for d in rig["fell_from"]) if rig["fell_from"] else ""))
        lines.append("| %s | %s | %s | %s | %s | %s |" % (row["name"], " | ".join(cells), hr, tr,
                                                          cm, rg))
    lines += ["", "The lifted foot is lowered to 20 mm for the robot's sake: towards its side "
              "(225-315 deg, right foot lifted) a low foot catches the roll before the robot "
              "is past its standing edge, with and without balancing; the other directions do "
              "not use it. The COM target trades the fore / aft directions against each other "
              "(forward: the pushes from the front hold more, those from behind less; inwards: "
              "the side of the standing foot's outer edge more, towards the lifted foot less); "
              "the shipped one is chosen for the weakest direction (the largest smallest "
              "toppling mass over the 8), which a robot that cannot know where the next push "
              "comes from needs most.", "",
              "Why the one-leg stage topples at a smaller mass than the robot without balancing "
              "from behind (0, 45, 315 deg; the toppling table above) is the stance, not its "
              "dynamics: \"without\" leaves the COM where stand_left's poses put it (the COM "
              "column: ~9 mm ahead of the sole point), the shipped target holds it ~31 mm ahead, "
              "which leaves 83 instead of 105 mm to the toe (0.79 of it; the masses from behind "
              "0.67 / 0.84 = 0.80 on main 31cc6aa). With the target at the unbalanced robot's "
              "own COM the stage is at or above \"without\" in all 8 directions, by what the "
              "dynamic strategies add on the same stance (0 to 3 steps of the 5 % bisection, "
              "+0 to +15 %), and "
              "the pushes from the front lose the heel margin they had (135-225 deg down to "
              "about the unbalanced masses), so the rig falls where the capture step must act "
              "(its column). No stance is at or above \"without\" from behind and keeps the "
              "rig up: the one-leg stage would have to add ~25 % from behind by its dynamics, "
              "what the ceiling's hip strategy allows at most there; the hip-pitch pulse, the "
              "ankle lean, the swing leg, the push-aware stance and the gyro PIDs off each moved "
              "the masses by at most one step, or lost (the ankle lean, gain 1 and 3, toppled "
              "the robot at the lightest bob, 0.25 kg, from 45, 180 and 315 deg). The inward target (its row) lifts the push from the "
              "right over the outer edge, where no lifted foot catches, and costs the rig the "
              "same way.", ""]
    return lines


def plot_mass(ms, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    x = np.arange(len(DIRECTIONS))
    arms = (("on", "one-leg stage"), ("pid", "PIDs only"), ("off", "without"))
    for k, (arm, lab) in enumerate(arms):
        v = []
        for d in DIRECTIONS:
            row = ms["directions"].get(str(d), {}).get(arm) or {}
            v.append(row.get("topple_kg") if row.get("topple_kg") is not None else (row.get("above_kg") or 0))
        ax.bar(x + (k - 1) * 0.27, v, 0.27, label=lab)
    cv = [ms["directions"].get(str(d), {}).get("ceiling_kg") or 0 for d in DIRECTIONS]
    ax.plot(x, cv, "k_", markersize=18, label="ceiling")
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
    sel = [only] if only else ["sides", "mass", "faults", "kickpush", "stance", "sensitivity",
                               "paper"]
    if "sides" in sel:
        res["sides"] = run_sides(trials or 3, work, kw)
    if "mass" in sel:
        res["mass"] = run_mass(trials or 1, work, kw, foot=mass_foot)
    if "faults" in sel:
        res["faults"] = run_faults(trials or 5, work, kw)
    if "kickpush" in sel:
        res["kickpush"] = run_kickpush(trials or KICK_PUSH_TRIALS, work, kw)
    if "stance" in sel:
        res["stance"] = run_stance(work, kw, foot=mass_foot)
    if "sensitivity" in sel:
        res["sensitivity"] = run_sensitivity(work, kw)
    if "paper" in sel:
        res["paper"] = run_paper(trials or 10, work, kw)
    return write(res, out_dir)


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 done, 2 usage or a trial could not run')
    ap.add_argument("--only", choices=["sides", "mass", "faults", "kickpush", "stance",
                                       "sensitivity", "paper"])
    ap.add_argument("--rewrite", action="store_true",
                    help="only write balance.md and the plot again from --out's balance.json (no SIL)")
    ap.add_argument("--trials", type=int)
    ap.add_argument("--mass-foot", choices=["right", "left"], default="right",
                    help="the lifted foot of the toppling-mass bisection (default right)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments", "balance"))
    a = ap.parse_args(argv)
    sil_run.install_signal_handlers()
    if a.rewrite:
        with open(os.path.join(a.out, "balance.json")) as f:
            print(write(json.load(f), a.out))
        return 0
    try:
        print(run(a.only, a.trials, a.out, a.work, mass_foot=a.mass_foot))
    except sil_run.SilError as e:
        print("exp_balance: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
