#!/usr/bin/python3
"""fk_oracle.py - an independent check of the engine's forward kinematics and COM.

Reads the URDF itself (xml: joint tree, origins, axes, mimic, inertial origins and masses; it
uses nothing of the engine's C tables), computes sole points, hand points and the whole-body
COM with numpy in double precision for random joint vectors, runs the engine's fk_dump on the
same vectors and compares. Exit status 1 on any disagreement above the tolerance.

Definitions, matched to bk_kinematics.h (the engine's):
- robot frame: the URDF torso frame moved down to the midpoint of the two HipYawPitch joint
  origins (read from the URDF: 85 mm);
- sole point: the ankle link frame (child of AnkleRoll) origin moved FOOT_HEIGHT along the
  link's -z. FOOT_HEIGHT = 45.19 mm (Aldebaran, V3.3 and later); the URDF's own l_sole/r_sole
  fixed joints say 45.11 mm (V3.2), printed here for the record but not used;
- hand point: the LHand/RHand joint origin's x component (57.75 mm) along the wrist link's x
  axis, i.e. on the WristYaw axis (the URDF's -12.31/-12.13 mm z drop is not part of it);
- mass model: every link with an <inertial> of at least 1 g (the 2 mg placeholders of the
  fingers, grippers and FSR frames are left out, as in the engine; together 0.05 g).

Usage: fk_oracle.py URDF FK_DUMP [--n N] [--seed S] [--tol-mm T] [--engine-model NAME]
"""
import argparse
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

LOLA = ["HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
        "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
        "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
        "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand",
        "RHand"]
FOOT_HEIGHT = 0.04519
MIN_LINK_MASS = 1e-3


def rpy_matrix(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle(axis, a):
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx


def vec(text, default="0 0 0"):
    return np.array([float(v) for v in (text if text is not None else default).split()])


class Urdf:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.joints = {}      # child link -> joint record
        self.by_name = {}
        for j in root.findall("joint"):
            o = j.find("origin")
            a = j.find("axis")
            m = j.find("mimic")
            rec = {
                "name": j.get("name"), "type": j.get("type"),
                "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
                "xyz": vec(o.get("xyz") if o is not None else None),
                "rpy": vec(o.get("rpy") if o is not None else None),
                "axis": vec(a.get("xyz") if a is not None else None, "1 0 0"),
                "mimic": None if m is None else (m.get("joint"), float(m.get("multiplier", "1")),
                                                 float(m.get("offset", "0"))),
            }
            self.joints[rec["child"]] = rec
            self.by_name[rec["name"]] = rec
        self.inertial = {}
        for link in root.findall("link"):
            i = link.find("inertial")
            if i is None:
                continue
            o = i.find("origin")
            self.inertial[link.get("name")] = (float(i.find("mass").get("value")),
                                               vec(o.get("xyz") if o is not None else None))
        self.links = set(self.joints) | {j["parent"] for j in self.joints.values()}
        roots = [l for l in self.links if l not in self.joints]
        self.root = "torso" if "torso" in self.links else roots[0]

    def angle(self, name, q):
        rec = self.by_name[name]
        if rec["type"] not in ("revolute", "continuous"):
            return 0.0
        if rec["mimic"] is not None:
            src, mult, off = rec["mimic"]
            return mult * self.angle(src, q) + off
        return q.get(name, 0.0)

    def frame(self, link, q, cache):
        """Pose (R, p) of a link frame in the torso frame."""
        if link in cache:
            return cache[link]
        if link == self.root or link not in self.joints:
            res = (np.eye(3), np.zeros(3))
        else:
            j = self.joints[link]
            rp, pp = self.frame(j["parent"], q, cache)
            r0 = rpy_matrix(j["rpy"])
            rot = axis_angle(j["axis"], self.angle(j["name"], q)) if j["type"] in ("revolute", "continuous") else np.eye(3)
            res = (rp @ r0 @ rot, pp + rp @ j["xyz"])
        cache[link] = res
        return res


def joint_angles(qvec):
    """Joint name -> angle from a LoLA-order vector of 25."""
    q = {LOLA[i]: float(qvec[i]) for i in range(25)}
    q["RHipYawPitch"] = q["LHipYawPitch"]  # the URDF's mimic does this too; explicit for clarity
    return q


def sole_frame(u, side, q, cache):
    """(R, p) of the sole point of side "L" or "R" in the torso frame (R: the ankle link's)."""
    r, p = u.frame(u.by_name[side + "AnkleRoll"]["child"], q, cache)
    return r, p + r @ np.array([0, 0, -FOOT_HEIGHT])


def whole_body_com(u, q, cache):
    """(COM in the torso frame, total mass) over the links of at least MIN_LINK_MASS (eq. 7)."""
    msum, c = 0.0, np.zeros(3)
    for link, (m, com) in u.inertial.items():
        if m < MIN_LINK_MASS:
            continue
        r, p = u.frame(link, q, cache)
        c += m * (p + r @ com)
        msum += m
    return c / msum, msum


def oracle(u, qvec):
    q = joint_angles(qvec)
    cache = {}
    # Robot frame origin: midpoint of the two HipYawPitch joint origins.
    origin = 0.5 * (u.by_name["LHipYawPitch"]["xyz"] + u.by_name["RHipYawPitch"]["xyz"])
    out = [sole_frame(u, side, q, cache)[1] - origin for side in ("L", "R")]
    for hand in ("LHand", "RHand"):
        j = u.by_name[hand]
        r, p = u.frame(j["parent"], q, cache)
        out.append(p + r @ np.array([j["xyz"][0], 0, 0]) - origin)
    com, msum = whole_body_com(u, q, cache)
    out.append(com - origin)
    return np.concatenate(out), msum


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("urdf")
    ap.add_argument("fk_dump")
    ap.add_argument("--n", type=int, default=500)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--tol-mm", type=float, default=0.01)
    ap.add_argument("--engine-model", default="nao_v5",
                    help="model name passed to fk_dump (a wrong one must make the check fail)")
    a = ap.parse_args()

    u = Urdf(a.urdf)
    limits = []
    root = ET.parse(a.urdf).getroot()
    lim = {j.get("name"): j.find("limit") for j in root.findall("joint")}
    for n in LOLA:
        limits.append((float(lim[n].get("lower")), float(lim[n].get("upper"))))
    rng = np.random.default_rng(a.seed)
    qs = [np.zeros(25)]                                     # zero posture first
    qs += [np.array([rng.uniform(l, h) for l, h in limits]) for _ in range(a.n)]
    text = "".join(" ".join("%.9g" % v for v in q) + "\n" for q in qs)
    # The engine computes in float: feed it exactly the float values, so both sides see the
    # same angles.
    qs = [np.array([float(np.float32(v)) for v in q]) for q in qs]
    run = subprocess.run([a.fk_dump, a.engine_model], input=text, capture_output=True, text=True)
    if run.returncode != 0:
        print("fk_oracle: %s failed: %s" % (a.fk_dump, run.stderr.strip()), file=sys.stderr)
        return 1
    rows = [np.array([float(v) for v in line.split()]) for line in run.stdout.splitlines()]
    if len(rows) != len(qs):
        print("fk_oracle: %d rows for %d vectors" % (len(rows), len(qs)), file=sys.stderr)
        return 1
    names = ["left sole", "right sole", "left hand", "right hand", "COM"]
    worst = np.zeros(5)
    mass = None
    for q, row in zip(qs, rows):
        ref, mass = oracle(u, q)
        err = np.linalg.norm((row[:15] - ref).reshape(5, 3), axis=1) * 1e3
        worst = np.maximum(worst, err)
    engine_mass = rows[0][15]
    sole_urdf = -u.by_name["LLeg_effector_fixedjoint"]["xyz"][2] if "LLeg_effector_fixedjoint" in u.by_name else float("nan")
    print("fk_oracle: %d joint vectors, URDF %s" % (len(qs), a.urdf))
    print("  zero posture: left sole %s mm, COM %s mm" % (
        np.round(oracle(u, qs[0])[0][0:3] * 1e3, 3), np.round(oracle(u, qs[0])[0][12:15] * 1e3, 3)))
    print("  URDF sole frame %.2f mm below the ankle (not used); engine/oracle foot height %.2f mm"
          % (sole_urdf * 1e3, FOOT_HEIGHT * 1e3))
    print("  total mass: URDF links >= 1 g %.5f kg, engine %.5f kg" % (mass, engine_mass))
    ok = True
    for n, w in zip(names, worst):
        flag = "ok" if w <= a.tol_mm else "FAIL"
        ok &= w <= a.tol_mm
        print("  %-10s max |engine - oracle| %.5f mm  (tolerance %.3f mm) %s" % (n, w, a.tol_mm, flag))
    if abs(mass - engine_mass) > 1e-4:
        print("  total mass differs", file=sys.stderr)
        ok = False
    print("fk_oracle: %s" % ("agree" if ok else "DISAGREE"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
