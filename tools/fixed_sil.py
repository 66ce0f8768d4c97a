#!/usr/bin/python3
"""fixed_sil.py - the same SIL kicks with bezkickd (float) and bezkickd-fixed (Q16.16).

Usage: fixed_sil.py [--n N] [--seed S] [--direction DEG] [--out DIR] [--check]

Runs N straight kicks of the motion in tools/experiments.py's CONFIG from the motion's nominal
ball, seeds S..S+N-1 (nao_sim's sensor noise and ball placement noise), once against each
firmware, through tools/sil_run.run_batch (a private network namespace, LCM). Prints per
firmware: falls, ball distance and direction deviation (mean, standard deviation, min, max
over the seeds) and, per seed, both outcomes side by side.

"Within the seed spread": the fixed firmware's mean of each figure lies inside the float
firmware's [min, max] over the same seeds, and it falls no more often. --check exits 1 when
that does not hold (2 when the trials could not run).
"""
import argparse
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import bk_version  # noqa: E402
import experiments  # noqa: E402
import sil_run  # noqa: E402

FIRMWARES = {"float": os.path.join(ROOT, "build", "bin", "bezkickd"),
             "fixed": os.path.join(ROOT, "build", "bin", "bezkickd-fixed")}


def figures(res, target_deg):
    out = []
    for r in res:
        o = r.get("outcome") or {}
        d = o.get("ball_direction_deg")
        out.append({"seed": r["spec"]["seed"], "error": r["error"], "fell": bool(o.get("fell")),
                    "distance_m": o.get("ball_distance_m"),
                    "deviation_deg": None if d is None else abs(d - target_deg)})
    return out


def stats(vals):
    v = [x for x in vals if x is not None]
    if not v:
        return None
    return {"mean": statistics.mean(v), "sd": statistics.pstdev(v), "min": min(v), "max": max(v),
            "n": len(v)}


def fmt(s, unit):
    if s is None:
        return "-"
    return "%.3f +- %.3f %s (%.3f .. %.3f, n %d)" % (s["mean"], s["sd"], unit, s["min"], s["max"],
                                                   s["n"])


def main():
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 done (with --check: within the float spread), 1 --check missed, 2 usage or could not run')
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--seed", type=int, default=500)
    ap.add_argument("--direction", type=float, default=0.0, metavar="DEG",
                    help="target direction, degrees, 0 straight, +90 left (default 0)")
    bk_version.renamed(ap, "--target-angle", "--direction DEG")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "sil", "fixed"))
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    sil_run.install_signal_handlers()
    motion = experiments.CONFIG["motion"]
    ball, _ = experiments.nominal_ball(motion, "right")
    specs = [{"name": "kick_%02d" % k, "scenario": "kick", "motion": motion, "foot": "right",
              "ball": ball, "target_angle_deg": a.direction, "balance": True,
              "seed": a.seed + k, "timeout": 120.0} for k in range(a.n)]
    table = {}
    for name, fw in FIRMWARES.items():
        try:
            res = sil_run.run_batch([dict(s) for s in specs], os.path.join(a.out, name),
                                    firmware_cmd=sil_run.firmware_argv(firmware_bin=fw))
        except sil_run.SilError as e:
            print("fixed_sil: could not run %s: %s" % (name, e), file=sys.stderr)
            return 2
        table[name] = figures(res, a.direction)
    print("| seed | float: distance (m) | float: deviation (deg) | float: fell | "
          "fixed: distance (m) | fixed: deviation (deg) | fixed: fell |")
    print("|---|---|---|---|---|---|---|")
    for f, x in zip(table["float"], table["fixed"]):
        cell = lambda v, p: "-" if v is None else ("%." + str(p) + "f") % v
        print("| %d | %s | %s | %s | %s | %s | %s |" % (
            f["seed"], cell(f["distance_m"], 3), cell(f["deviation_deg"], 1),
            f["error"] or f["fell"], cell(x["distance_m"], 3), cell(x["deviation_deg"], 1),
            x["error"] or x["fell"]))
    ok = True
    summary = {}
    for name in FIRMWARES:
        t = table[name]
        summary[name] = {"falls": sum(1 for r in t if r["fell"]),
                         "errors": sum(1 for r in t if r["error"]),
                         "distance": stats([r["distance_m"] for r in t]),
                         "deviation": stats([r["deviation_deg"] for r in t])}
        s = summary[name]
        print("%s: %d trials, %d falls, %d errors; ball distance %s; direction deviation %s"
              % (name, len(t), s["falls"], s["errors"], fmt(s["distance"], "m"),
                 fmt(s["deviation"], "deg")))
    fl, fx = summary["float"], summary["fixed"]
    if fx["errors"] or fl["errors"]:
        ok = False
        print("fixed_sil: runner errors (see %s)" % a.out)
    if fx["falls"] > fl["falls"]:
        ok = False
        print("fixed_sil: the fixed firmware fell more often (%d vs %d)" % (fx["falls"], fl["falls"]))
    for key in ("distance", "deviation"):
        if fl[key] is None or fx[key] is None:
            ok = False
            print("fixed_sil: no %s figures" % key)
            continue
        inside = fl[key]["min"] <= fx[key]["mean"] <= fl[key]["max"]
        print("fixed_sil: fixed mean %s %.3f %s the float seed spread [%.3f, %.3f]"
              % (key, fx[key]["mean"], "inside" if inside else "OUTSIDE", fl[key]["min"],
                 fl[key]["max"]))
        ok &= inside
    print("fixed_sil: %s" % ("the fixed firmware kicks within the float one's seed spread" if ok
                              else "NOT within the float one's seed spread"))
    return 0 if ok or not a.check else 1


if __name__ == "__main__":
    sys.exit(main())
