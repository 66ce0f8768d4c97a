#!/usr/bin/python3
"""fixed_compare.py - the Q16.16 engine against the float engine, test by test.

Usage: fixed_compare.py --float PROBE --fixed PROBE [--fixed PROBE ...] [--only TEST ...]
                        [--n N] [--csv-dir DIR]

PROBE is tests/fixed/bk_fixed_probe.c built against a library (build/host/..., the float
reference; build/fixed/... and build/fixed-32/..., the fixed builds). Each test runs the same
probe in both builds and checks the fixed output against the float one:

  test    compared                                              tolerance (why)
  kick    every frame of the golden kick: state and phase       equal
  kick-left  the same, left foot (the motion mirrored)         as kick
          (kick-com, kick-gyro, kick-plain: one or no balancer, by hand)
          the 25 commanded joints                               2 mrad (issue 15)
          both soles by FK of the commanded joints              0.5 mm (issue 15)
  fk      soles, hands, COM of N random joint vectors           0.1 mm (Q16.16 is 0.015 mm;
                                                                 a chain of 7 frames)
  bezier  equation 1 value / derivative, N random curves        0.05 mm / 0.2 mm per unit t
  ik      leg joints where both knees are bent >= 0.4 rad       2 mrad (a straight knee turns
          and the flags agree                                    any 0.015 mm into mrad)
          sole position residual (FK of the result), fixed      0.1 mm
          minus float, poses in reach
  arm     arm joints where |ElbowRoll| >= 0.4 rad, flags 0      2 mrad (same reason)
          hand residual (FK), fixed minus float, in reach       0.1 mm

Exit status 1 if any fixed build misses a tolerance; the figures are printed either way.
"""
import argparse
import csv
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bk_version  # noqa: E402

MRAD = 1e-3
MM = 1e-3
JOINTS = ["HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
          "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
          "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
          "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand",
          "RHand"]


def run(probe, test, n, csv_dir, tag):
    r = subprocess.run([probe, test, str(n)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("fixed_compare: %s %s failed (%d): %s" % (probe, test, r.returncode, r.stderr))
    if csv_dir:
        with open(os.path.join(csv_dir, "%s.%s.csv" % (test, tag)), "w") as f:
            f.write(r.stdout)
    return list(csv.DictReader(io.StringIO(r.stdout)))


def worst(rows_a, rows_b, cols, pick=lambda a, b: True):
    """Largest |a - b| over the columns and the picked rows: (value, row key, column), count."""
    w, n = (0.0, "-", "-"), 0
    for a, b in zip(rows_a, rows_b):
        if not pick(a, b):
            continue
        n += 1
        for c in cols:
            d = abs(float(a[c]) - float(b[c]))
            if d > w[0]:
                w = (d, a.get("frame", a.get("i")), c)
    return w, n


class Report:
    def __init__(self):
        self.rows = []
        self.failed = False

    def add(self, build, test, what, w, n, tol, unit, scale):
        ok = w[0] <= tol
        self.failed |= not ok
        self.rows.append((build, test, what, n, "%.4f" % (w[0] / scale), "%g" % (tol / scale),
                          unit, "%s %s" % (w[1], w[2]), "ok" if ok else "FAIL"))

    def fail(self, build, test, what):
        self.failed = True
        self.rows.append((build, test, what, "-", "-", "-", "-", "-", "FAIL"))

    def show(self):
        head = ("build", "test", "compared", "rows", "max error", "tolerance", "unit",
                "where (row column)", "")
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in self.rows:
            print("| " + " | ".join(str(x) for x in r) + " |")


def test_kick(rep, build, a, b, name="kick"):
    if len(a) != len(b):
        rep.fail(build, name, "frame count %d vs %d" % (len(a), len(b)))
        return
    bad = [x["frame"] for x, y in zip(a, b) if (x["state"], x["phase"]) != (y["state"], y["phase"])]
    if bad:
        rep.fail(build, name, "state/phase differ at frames %s" % ",".join(bad[:8]))
    else:
        rep.add(build, name, "state and phase (%d frames)" % len(a), (0.0, "-", "-"), len(a), 0.0,
                "-", 1.0)
    w, n = worst(a, b, JOINTS)
    rep.add(build, name, "joint commands", w, n, 2 * MRAD, "mrad", MRAD)
    soles = ["lsole_x", "lsole_y", "lsole_z", "rsole_x", "rsole_y", "rsole_z"]
    w, n = worst(a, b, soles)
    rep.add(build, name, "sole positions (FK)", w, n, 0.5 * MM, "mm", MM)


def test_fk(rep, build, a, b, name=None):
    cols = [c for c in a[0] if c != "i"]
    w, n = worst(a, b, cols)
    rep.add(build, "fk", "soles, hands, COM", w, n, 0.1 * MM, "mm", MM)


def test_bezier(rep, build, a, b, name=None):
    w, n = worst(a, b, ["x", "y", "z"])
    rep.add(build, "bezier", "eq. 1 value", w, n, 0.05 * MM, "mm", MM)
    w, n = worst(a, b, ["dx", "dy", "dz"])
    rep.add(build, "bezier", "eq. 1 derivative", w, n, 0.2 * MM, "mm/unit t", MM)


def test_ik(rep, build, a, b, name=None):
    legs = [c for c in a[0] if c not in ("i", "master", "lflags", "rflags", "lres", "rres")]
    bent = lambda x, y: (x["lflags"], x["rflags"]) == (y["lflags"], y["rflags"]) and min(
        float(x["LKneePitch"]), float(x["RKneePitch"])) >= 0.4
    w, n = worst(a, b, legs, bent)
    rep.add(build, "ik", "leg joints, knees >= 0.4 rad", w, n, 2 * MRAD, "mrad", MRAD)
    # Residuals differ from 0 where a target is out of reach or at a limit; compare them.
    w, n = worst(a, b, ["lres", "rres"], lambda x, y: not any(
        (int(x[k]) | int(y[k])) & 1 for k in ("lflags", "rflags")))
    rep.add(build, "ik", "sole position residual (FK), fixed - float, in reach", w, n, 0.1 * MM,
            "mm", MM)


def test_arm(rep, build, a, b, name=None):
    cols = ["sp", "sr", "ey", "er"]
    cond = lambda x, y: x["flags"] == "0" and y["flags"] == "0" and abs(float(x["er"])) >= 0.4
    w, n = worst(a, b, cols, cond)
    rep.add(build, "arm", "arm joints, |ElbowRoll| >= 0.4 rad", w, n, 2 * MRAD, "mrad", MRAD)
    # Out of reach (flag 1) the arm stretches to its elbow limit, where 0.015 mm of distance
    # is several mrad: such rows are not compared.
    w, n = worst(a, b, ["res"], lambda x, y: not (int(x["flags"]) | int(y["flags"])) & 1)
    rep.add(build, "arm", "hand residual (FK), fixed - float, in reach", w, n, 0.1 * MM, "mm", MM)


TESTS = {"kick": test_kick, "kick-left": test_kick, "kick-com": test_kick, "kick-gyro": test_kick, "kick-plain": test_kick, "fk": test_fk, "bezier": test_bezier, "ik": test_ik, "arm": test_arm}


def main():
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 within tolerance, 1 a fixed build missed one, 2 usage')
    ap.add_argument("--float", dest="flt", required=True)
    ap.add_argument("--fixed", action="append", required=True)
    ap.add_argument("--only", action="append", choices=sorted(TESTS))
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--csv-dir")
    a = ap.parse_args()
    rep = Report()
    for test in a.only or ["kick", "kick-left", "fk", "bezier", "ik", "arm"]:
        ref = run(a.flt, test, a.n, a.csv_dir, "float")
        for fx in a.fixed:
            build = os.path.basename(os.path.dirname(os.path.dirname(fx))) or fx
            TESTS[test](rep, build, ref, run(fx, test, a.n, a.csv_dir, build), test)
    rep.show()
    if rep.failed:
        print("fixed_compare: the fixed build misses a tolerance", file=sys.stderr)
        return 1
    print("fixed_compare: every fixed build within every tolerance")
    return 0


if __name__ == "__main__":
    sys.exit(main())
