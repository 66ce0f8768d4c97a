#!/usr/bin/python3
"""The ceiling of one-leg balancing (issue 20): per push direction, how much further the capture
point may start beyond the standing sole's edge and still be brought back without a step, with
the ankle and hip strategies under the servo model's torque, speed and range limits.

    tools/balance_ceiling.py [--json]

Model (rigid-body capturability; Pratt et al., "Capture Point: A Step toward Humanoid Push
Recovery", Humanoids 2006, the linear inverted pendulum with a flywheel):
- Ankle strategy: the centre of pressure anywhere in the sole. A stiff position-controlled
  ankle already puts it on the edge when the robot starts to tip (the unbalanced robot does
  that too), so the ankle's part of the ceiling is the sole margin D0 itself: the distance from
  the COM's ground point to the sole edge along the push. Its torque is not the bound: the ankle
  servos' e * tau_stall (7.78 Nm roll, 5.06 Nm pitch, docs/sim.md "Servo model") exceed m g D0
  (2.3 Nm sideways to 4.8 Nm forward).
- Hip strategy: the standing hip turns everything above it (torso, head, arms, the lifted leg:
  inertia J about the hip axis, from the MJCF's masses and inertias) into the fall with the
  servo's torque-speed line tau(w) = e tau_stall (1 - w / w0), then brakes it (at most
  e tau_stall) to rest within the joint's range from the stance. The centroidal moment pivot
  moves by u = tau / (m g); the capture point xi obeys xi' = w_n (xi - edge) - w_n u, so a
  start Delta beyond the edge is recoverable when Delta <= integral w_n u(t) e^(-w_n t) dt,
  maximised here over the switching time.
- Ceiling ratio per direction: R = D(expanded) / D0, the distance to the sole outline grown by
  the hip's Delta_x, Delta_y along the push; the capture point's initial excess grows
  linearly with the bob's impulse, so the largest survivable bob mass is R times the mass the
  unbalanced robot survives (exp_balance.py multiplies R with the measured toppling mass
  without balancing).
What is assumed (named): the COM's ground point at the COM balancer's target (the foot centre,
20 mm ahead of and 4 mm outwards of the sole point, bk_com_balancer.h, moved by stand_left's
stance: balance.one_leg_gains stance_x / stance_y, read from motions/stand_left.json), the COM
height 0.245 m (stand_left's sole 0.215 m below the torso origin plus the body's COM above it),
the stance's hip angles of stand_left in nao_sim (LHipRoll -0.310 rad, 0.069 rad above its
limit -0.379, LHipPitch -0.380 rad: measured with the one-leg stage just before the hit,
stance 20 mm forward and 6 mm inwards (exp_balance.py's stance probe); with the earlier
stance 10 mm forward and 12 mm inwards -0.313 / -0.466, with the foot centre as the target
-0.341 / -0.485),
the ceiling's mass scale: the unbalanced robot's toppling mass, whose COM is where the motion
alone puts it (not the target): a stance change moves the ratio, not that scale,
the zero pose's mass distribution for J (arms and the lifted leg as in the MJCF's zero pose),
the hip's turn capped at HIP_TURN_CAP_RAD (below)."""

import json
import math
import os
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MJCF = os.path.join(ROOT, "sim_host", "models", "nao_v5.xml")
G = 9.81
COM_HEIGHT_M = 0.245
FOOT_CENTRE = (0.020, 0.004)        # bk_com_balancer.h: x forward, y outwards of the sole point, m


def stance_offset(path=os.path.join(ROOT, "motions", "stand_left.json")):
    """stand_left's stance (balance.one_leg_gains stance_x, stance_y, m; 0 when not set): the
    one-leg COM target's offset from the foot centre (bk_com_balancer.h, "Stance")."""
    with open(path) as f:
        g = (json.load(f).get("balance") or {}).get("one_leg_gains") or {}
    return float(g.get("stance_x", 0.0)), float(g.get("stance_y", 0.0))


COM_IN_SOLE = tuple(c + o for c, o in zip(FOOT_CENTRE, stance_offset()))  # the target, m
SOLE = {"front": 0.114, "back": 0.048, "inner": 0.038, "outer": 0.048}  # bk_robot_model, m
HIP_AXIS_IN_TORSO = (0.0, 0.05, -0.085)  # the left hip (MJCF LPelvis), torso frame, m
# The servo model (docs/sim.md "Servo model"): e * tau_stall (Nm), no-load speed w0 (rad/s),
# the speed cap v_max (rad/s).
SERVO = {"roll": (7.78, 4.162, 4.1), "pitch": (5.06, 6.402, 6.4)}
# stand_left's standing-hip angles in nao_sim (rad) and the joint ranges (bk_robot_model).
STANCE = {"roll": (-0.310, -0.379, 0.790), "pitch": (-0.380, -1.535, 0.484)}
# The flywheel model keeps the turning body's COM in place; a torso turning about the hip moves
# its COM into the fall by about (m_above / m) * 0.1 m * angle, which the model leaves out. The
# turn counted is therefore capped at 0.4 rad (23 deg, the COM moving ~30 mm): a named
# assumption that keeps the ceiling from resting on a torso lying sideways.
HIP_TURN_CAP_RAD = 0.4
STANDING_LEG = ("LPelvis", "LHip", "LThigh", "LTibia", "LAnklePitch", "l_ankle")


def _vec(s):
    return [float(v) for v in s.split()]


def bodies(path=MJCF):
    """(name, mass, com position in the torso frame (zero pose), inertia diagonal) of every
    body, by chaining the MJCF's body positions (the zero pose: no joint rotation)."""
    out = []

    def walk(el, origin, name_chain):
        for b in el.findall("body"):
            pos = [o + p for o, p in zip(origin, _vec(b.get("pos", "0 0 0")))]
            inert = b.find("inertial")
            if inert is not None:
                c = [p + q for p, q in zip(pos, _vec(inert.get("pos", "0 0 0")))]
                fi = _vec(inert.get("fullinertia", "0 0 0 0 0 0"))
                out.append((b.get("name"), float(inert.get("mass")), c, fi[:3]))
            walk(b, pos, name_chain + [b.get("name")])

    root = ET.parse(path).getroot()
    torso = root.find(".//body[@name='torso']")
    t_pos = _vec(torso.get("pos"))
    inert = torso.find("inertial")
    fi = _vec(inert.get("fullinertia"))
    out.append(("torso", float(inert.get("mass")), _vec(inert.get("pos")), fi[:3]))
    walk(torso, [0.0, 0.0, 0.0], ["torso"])
    del t_pos
    return out


def hip_inertia(bs, axis):
    """Inertia (kg m^2) of everything above the standing hip about its roll (x) or pitch (y)
    axis, and that mass."""
    j, m = 0.0, 0.0
    for name, mass, c, diag in bs:
        if name in STANDING_LEG:
            continue
        r = [ci - hi for ci, hi in zip(c, HIP_AXIS_IN_TORSO)]
        if axis == "roll":
            j += mass * (r[1] ** 2 + r[2] ** 2) + diag[0]
        else:
            j += mass * (r[0] ** 2 + r[2] ** 2) + diag[1]
        m += mass
    return j, m


def flywheel_delta(j, m_total, servo, rng, h=COM_HEIGHT_M, dt=1e-4):
    """Largest start of the capture point beyond the edge (m) the hip can bring back: full
    torque along the torque-speed line into the fall for t1, then full braking to rest; the
    turn must stay within rng (rad). Maximised over t1."""
    tau_max, w0, vmax = servo
    rng = min(rng, HIP_TURN_CAP_RAD)
    wn = math.sqrt(G / h)
    best = 0.0
    for k in range(1, 400):
        t1 = k * 0.001
        t, w, th, integ, ok = 0.0, 0.0, 0.0, 0.0, True
        while True:
            if t < t1:
                tau = tau_max * max(0.0, 1.0 - w / w0) if w < vmax else 0.0
            else:
                tau = -tau_max
            w_new = w + tau / j * dt
            if t >= t1 and w_new <= 0.0:
                break
            integ += wn * (tau / (m_total * G)) * math.exp(-wn * t) * dt
            w = w_new
            th += w * dt
            t += dt
            if th > rng or t > 2.0:
                ok = False
                break
        if ok:
            best = max(best, integ)
    return best


def ray_to_box(c, d, box):
    """Distance from c along unit d to the boundary of box (x0, x1, y0, y1), c inside."""
    x0, x1, y0, y1 = box
    ts = []
    if d[0] > 1e-9:
        ts.append((x1 - c[0]) / d[0])
    if d[0] < -1e-9:
        ts.append((x0 - c[0]) / d[0])
    if d[1] > 1e-9:
        ts.append((y1 - c[1]) / d[1])
    if d[1] < -1e-9:
        ts.append((y0 - c[1]) / d[1])
    return min(ts)


def ceiling(directions=(0, 45, 90, 135, 180, 225, 270, 315)):
    """Per pendulum direction (deg, 0 = from behind, 90 = from the right; the left foot
    standing, the right one lifted): sole margin D0, hip Delta, ratio R."""
    bs = bodies()
    m_total = sum(b[1] for b in bs)
    out = {"model": {"mass_kg": m_total, "com_height_m": COM_HEIGHT_M}, "directions": {}}
    delta = {}
    for axis in ("roll", "pitch"):
        j, m_up = hip_inertia(bs, axis)
        q, lo, hi = STANCE[axis]
        # Into the fall: a push forward (+x) wants the torso's nose down, hip pitch -; a push
        # backward hip pitch +; a push to the left (+y, the standing foot's outside) wants the
        # left side down, hip roll +; to the right hip roll - (bk_one_leg_balancer.c).
        if axis == "pitch":
            delta["+x"] = flywheel_delta(j, m_total, SERVO[axis], q - lo)
            delta["-x"] = flywheel_delta(j, m_total, SERVO[axis], hi - q)
        else:
            delta["+y"] = flywheel_delta(j, m_total, SERVO[axis], hi - q)
            delta["-y"] = flywheel_delta(j, m_total, SERVO[axis], q - lo)
        out["model"]["hip_%s_inertia_kg_m2" % axis] = j
        out["model"]["mass_above_hip_kg"] = m_up
    out["model"]["hip_delta_m"] = delta
    box = (-SOLE["back"], SOLE["front"], -SOLE["inner"], SOLE["outer"])
    for a in directions:
        d = (math.cos(math.radians(a)), math.sin(math.radians(a)))
        d0 = ray_to_box(COM_IN_SOLE, d, box)
        grown = (box[0] - (delta["-x"] if d[0] < -1e-9 else 0.0),
                 box[1] + (delta["+x"] if d[0] > 1e-9 else 0.0),
                 box[2] - (delta["-y"] if d[1] < -1e-9 else 0.0),
                 box[3] + (delta["+y"] if d[1] > 1e-9 else 0.0))
        d1 = ray_to_box(COM_IN_SOLE, d, grown)
        out["directions"][str(a)] = {"margin_m": d0, "with_hip_m": d1, "ratio": d1 / d0}
    return out


def main(argv=None):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0], exit_codes="0 done, 2 usage")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    a = ap.parse_args(argv)
    r = ceiling()
    if a.json:
        print(json.dumps(r, indent=1, sort_keys=True))
        return 0
    mdl = r["model"]
    print("mass %.2f kg, COM height %.3f m, above the hip %.2f kg, J roll %.4f / pitch %.4f kg m^2"
          % (mdl["mass_kg"], mdl["com_height_m"], mdl["mass_above_hip_kg"],
             mdl["hip_roll_inertia_kg_m2"], mdl["hip_pitch_inertia_kg_m2"]))
    print("hip strategy's reach beyond the edge (mm): " +
          ", ".join("%s %.1f" % (k, v * 1000) for k, v in sorted(mdl["hip_delta_m"].items())))
    for a, v in r["directions"].items():
        print("from %3s deg: sole margin %5.1f mm, with the hip %5.1f mm, ceiling ratio %.2f"
              % (a, v["margin_m"] * 1000, v["with_hip_m"] * 1000, v["ratio"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
