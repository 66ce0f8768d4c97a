#!/usr/bin/python3
"""gen_mjcf.py - generate the MuJoCo model of the Nao H25 V5 from the project's URDF copy.

    /usr/bin/python3 tools/gen_mjcf.py [--out DIR]

Writes DIR/nao_v5.xml (the robot) and DIR/scene.xml (floor, ball, pendulum rig, includes the
robot); DIR defaults to sim_host/models. The committed files must equal this output
(`make check-sim-mjcf`). Every number that does not come from the URDF is a named constant
below with its source or reason; docs/sim.md explains them.
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

URDF = "sim_host/models/source/naoV50.urdf"

# The 25 LoLA joints (docs/NAO_FACTS.md), plus the second HipYawPitch joint of the URDF, which
# the model keeps as a joint coupled to LHipYawPitch by an equality constraint.
LOLA = ["HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
        "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
        "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
        "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand",
        "RHand"]
MODEL_JOINTS = set(LOLA) | {"RHipYawPitch"}

# FootHeight of the V3.3+ Nao (NAO_FACTS "Lengths"); the URDF's sole frame sits at -45.11 mm,
# the V3.2 value, so the sole sites and the sole boxes use this instead.
FOOT_HEIGHT = 0.04519
# Hand point, the same as bk_fk's (firmware/engine/bk_kinematics.h): HandOffsetX 57.75 mm
# beyond WristYaw along the wrist's x axis, without the HandOffsetZ drop, so it lies on the
# WristYaw axis. (The URDF's LHand/RHand origins add -12.31 / -12.13 mm in z.)
HAND_X, HAND_Z = 0.05775, 0.0
# Sole outline from the ankle projection (NAO_FACTS, B-Human): front, back, inner, outer, m.
SOLE_FRONT, SOLE_BACK, SOLE_INNER, SOLE_OUTER = 0.114, 0.048, 0.038, 0.048
SOLE_THICK = 0.030  # box height above the sole plane: the foot's front face up to the toes
# IMU (NAO_FACTS "Sensors", Aldebaran): torso frame, m.
GYRO_POS = (-0.008, 0.006, 0.029)
ACCEL_POS = (-0.008, 0.00606, 0.027)
# FSR positions in the ankle frame, m (NAO_FACTS), on the sole plane.
FSR = {"LFsrFL": (0.07025, 0.0299), "LFsrFR": (0.07025, -0.0231),
       "LFsrRL": (-0.03025, 0.0299), "LFsrRR": (-0.02965, -0.0191),
       "RFsrFL": (0.07025, 0.0231), "RFsrFR": (0.07025, -0.0299),
       "RFsrRL": (-0.03025, 0.0191), "RFsrRR": (-0.02965, -0.0299)}

# Motor classes (docs/NAO_FACTS.md "Motors"; Aldebaran's V3.2/V3.3 motor pages): motor, gear
# ratio, stall torque at the joint = motor stall torque x gear, "without the ratio efficiency"
# (RE-max 24: 59.5 mNm, 8000 rpm no load; RE-max 17: 15.1 mNm, 11900 rpm). nao_sim's servo
# applies the gear efficiency and the torque-speed line (sim_params.cpp); ctrlrange is the
# stall torque, the bound nothing may exceed. Armature = assumed rotor inertia 1.0e-7 kg m^2
# (order of a 17-24 mm coreless DC motor; no Nao datasheet value found) times gear^2. Damping
# and friction loss: assumed gear-train losses, small against the servo's own damping.
ROTOR_INERTIA = 1.0e-7
MOTOR = {  # class: (gear, stall torque Nm, damping Nm s/rad, frictionloss Nm)
    "leg_roll": (201.3, 11.97, 0.10, 0.05),   # RE-max 24, HipYawPitch, HipRoll, AnkleRoll
    "leg_pitch": (130.85, 7.78, 0.08, 0.04),  # RE-max 24, HipPitch, KneePitch, AnklePitch
    "arm_a": (150.27, 2.27, 0.03, 0.01),      # RE-max 17, HeadYaw, ShoulderPitch, ElbowYaw
    "arm_b": (173.22, 2.61, 0.03, 0.01),      # RE-max 17, HeadPitch, ShoulderRoll, ElbowRoll
    "wrist": (50.61, 0.764, 0.02, 0.01),      # RE-max 17, WristYaw (type C: 15.1 mNm x 50.61)
    "hand": (36.24, 0.5, 0.01, 0.005),        # hand open/close (type D; 0..1 units, 0.5: a guess)
}



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def motor_class(name):
    for key in ("HipYawPitch", "HipRoll", "AnkleRoll"):
        if key in name:
            return "leg_roll"
    for key in ("HipPitch", "KneePitch", "AnklePitch"):
        if key in name:
            return "leg_pitch"
    if "Wrist" in name:
        return "wrist"
    if name.endswith("Hand"):
        return "hand"
    if name in ("HeadPitch", "LShoulderRoll", "RShoulderRoll", "LElbowRoll", "RElbowRoll"):
        return "arm_b"
    return "arm_a"


# Scene constants (docs/sim.md "Parameters": every value, its source and the test that holds it).
TIMESTEP = 0.002          # s, physics step; 10 steps per 20 ms frame. While the ball or the bob
                          # can touch something, nao_sim sub-steps (SimParams.contact_substeps).
GRAVITY = 9.81
# The paper's ball (section 5.1): "a standard orange tennis ball". ITF Rules of Tennis,
# Appendix I: mass 56.0-59.4 g, diameter 65.41-68.58 mm; the middles of both ranges.
BALL_RADIUS, BALL_MASS = 0.0335, 0.0577
# A tennis ball is a pressurised rubber shell: I = 0.55 m r^2 (Cross 2002, "Grip-slip behavior
# of a bouncing ball", Am. J. Phys. 70, 1093), not the solid sphere's 0.4.
BALL_INERTIA_FACTOR = 0.55
# ITF rebound rule: dropped from 254 cm onto a rigid surface it rebounds 135-147 cm, so
# e = sqrt(135/254) .. sqrt(147/254) = 0.73 .. 0.76; the middle.
BALL_RESTITUTION = 0.745
# ITF forward deformation 0.56-0.74 cm under an 8.165 kg load (80.07 N): static stiffness
# 80.07 N / 6.5 mm = 12.3 kN/m (the middle). As a linear spring on the ball's mass it gives a
# contact of pi sqrt(m / k) = 6.8 ms, which the sub-steps resolve.
BALL_STIFFNESS = 80.07 / 0.0065   # N/m
# Rolling resistance: constant deceleration 0.2 m/s^2 while rolling (the paper's team's own
# model of that era's ball on carpet: B-Human 2009 simulator, ballFriction 200 mm/s^2), as
# MuJoCo rolling friction (condim 6, metres): a = mu_roll g / (r (1 + I / (m r^2))).
BALL_DECEL = 0.20         # m/s^2
BALL_MU_ROLL = BALL_DECEL * BALL_RADIUS * (1 + BALL_INERTIA_FACTOR) / GRAVITY
# Sliding friction per contact pair (MuJoCo would otherwise take the larger of two geoms').
# No measurement of these surfaces was found; named assumptions (docs/sim.md):
FRICTION_FOOT_FLOOR = 1.0  # rubber-padded sole on carpet (the previous model's value)
FRICTION_BALL_FLOOR = 0.5  # felt on carpet
FRICTION_BALL_FOOT = 0.5   # felt on the foot's plastic shell
FRICTION_BOB_ROBOT = 0.3   # the bob on the robot's plastic shell
# Pendulum (paper 5.2): 500 g on a 45 cm rope from an 80 cm rack; hits at 35 cm height. The
# paper says nothing of the bob's material; named assumptions: a dense bob (r 30 mm), contact
# stiffness of a hard plastic shell hit by a mass (contact 5 ms for the 0.5 kg bob:
# k = m (pi / 5 ms)^2 = 197 kN/m) and restitution 0.5. nao_sim sets bob mass, rope length
# and release angle per run (--pendulum-mass, --pendulum-rope, --pendulum-angle).
PEND_MASS, PEND_ROPE, PEND_RACK, PEND_BOB_R = 0.5, 0.45, 0.80, 0.03
PEND_CONTACT_S, PEND_RESTITUTION = 0.005, 0.5
PARK = (20.0, 20.0)       # where the rig stands when a scenario does not use it, m


def fmt(v):
    if abs(v) < 1e-12:
        return "0"
    s = "%.9g" % v
    return s


def vec(*vals):
    return " ".join(fmt(v) for v in vals)


def parse_urdf(path):
    root = ET.parse(path).getroot()
    links = {}
    for l in root.findall("link"):
        inert = l.find("inertial")
        if inert is None:
            links[l.get("name")] = None
            continue
        o = inert.find("origin")
        i = inert.find("inertia")
        links[l.get("name")] = {
            "mass": float(inert.find("mass").get("value")),
            "com": tuple(float(x) for x in o.get("xyz").split()) if o is not None else (0, 0, 0),
            "I": tuple(float(i.get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")),
        }
    joints = []
    for j in root.findall("joint"):
        o = j.find("origin")
        rpy = tuple(float(x) for x in o.get("rpy", "0 0 0").split()) if o is not None else (0, 0, 0)
        xyz = tuple(float(x) for x in o.get("xyz", "0 0 0").split()) if o is not None else (0, 0, 0)
        ax = j.find("axis")
        lim = j.find("limit")
        joints.append({
            "name": j.get("name"), "type": j.get("type"),
            "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
            "xyz": xyz, "rpy": rpy,
            "axis": tuple(float(x) for x in ax.get("xyz").split()) if ax is not None else None,
            "lower": float(lim.get("lower")) if lim is not None else None,
            "upper": float(lim.get("upper")) if lim is not None else None,
        })
    return links, joints


# Collision primitives per link (link frame, zero posture), m. Sizes are rough outlines of
# the Nao's shells; only the soles matter much for the kick and the stand.
def collision_geoms(link):
    side = 1.0 if link[0] in "Ll" else -1.0
    if link == "torso":
        return [("box", {"pos": (-0.01, 0, 0.04), "size": (0.045, 0.06, 0.07)}, "upper")]
    if link == "Head":
        return [("sphere", {"pos": (0, 0, 0.055), "size": (0.065,)}, "upper")]
    if link in ("LThigh", "RThigh"):
        return [("capsule", {"fromto": (0, 0, -0.015, 0, 0, -0.085), "size": (0.028,)}, "leg")]
    if link in ("LTibia", "RTibia"):
        return [("capsule", {"fromto": (0, 0, -0.015, 0, 0, -0.085), "size": (0.025,)}, "leg")]
    if link in ("l_ankle", "r_ankle"):
        # Sole box: x from -back to +front, y from -inner to +outer (left; mirrored right).
        cx = (SOLE_FRONT - SOLE_BACK) / 2
        hx = (SOLE_FRONT + SOLE_BACK) / 2
        cy = side * (SOLE_OUTER - SOLE_INNER) / 2
        hy = (SOLE_OUTER + SOLE_INNER) / 2
        return [("box", {"pos": (cx, cy, -FOOT_HEIGHT + SOLE_THICK / 2),
                         "size": (hx, hy, SOLE_THICK / 2)}, "sole")]
    if link in ("LBicep", "RBicep"):
        return [("capsule", {"fromto": (0.02, 0, 0, 0.085, 0, 0), "size": (0.025,)}, "upper")]
    if link in ("LForeArm", "RForeArm"):
        return [("capsule", {"fromto": (0.0, 0, 0, 0.045, 0, 0), "size": (0.022,)}, "upper")]
    if link in ("l_wrist", "r_wrist"):
        return [("capsule", {"fromto": (0.0, 0, 0, 0.055, 0, -0.01), "size": (0.02,)}, "upper")]
    return []


# Contact groups (contype / conaffinity bits), so that contacts are only computed where they can
# occur: the floor (1) touches legs (bit 16) and the upper body (4); legs and soles (2) touch
# each other; the upper body touches only the floor (arm-torso contacts are not modelled: the
# arms never cross the body in our motions and the shells touch at the joints). Sole-floor,
# every ball contact and every bob contact are explicit <pair>s with their own friction and
# restitution (scene.xml), so soles do not meet the floor by the bits and ball and bob have none.
GROUP = {"leg": (2 | 16, 2), "sole": (2, 2), "upper": (4, 0), "floor": (1, 4 | 16)}
ROBOT_GEOMS = []   # (name, group) of every robot collision geom, filled by build()


def build(links, joints):
    by_parent = {}
    for j in joints:
        by_parent.setdefault(j["parent"], []).append(j)
    out = []
    w = out.append
    tree = {}  # body -> parent body (for the neighbour exclusions)

    def body(link, joint, depth):
        ind = "  " * depth
        pos = joint["xyz"] if joint else (0, 0, 0.333)
        if joint and any(abs(a) > 1e-12 for a in joint["rpy"]):
            raise SystemExit("gen_mjcf: rotated joint origin not supported: " + joint["name"])
        w('%s<body name="%s" pos="%s">' % (ind, link, vec(*pos)))
        inert = links[link]
        if inert is None:
            raise SystemExit("gen_mjcf: moving link without inertia: " + link)
        I = inert["I"]
        w('%s  <inertial pos="%s" mass="%s" fullinertia="%s"/>'
          % (ind, vec(*inert["com"]), fmt(inert["mass"]), vec(*I)))
        if joint is None:
            w('%s  <freejoint name="root"/>' % ind)
        else:
            cls = motor_class(joint["name"])
            gear, _, damp, fric = MOTOR[cls]
            w('%s  <joint name="%s" type="hinge" axis="%s" range="%s %s" armature="%s" '
              'damping="%s" frictionloss="%s"/>'
              % (ind, joint["name"], vec(*joint["axis"]), fmt(joint["lower"]), fmt(joint["upper"]),
                 fmt(ROTOR_INERTIA * gear * gear), fmt(damp), fmt(fric)))
        for kind, attrs, group in collision_geoms(link):
            ct, ca = GROUP[group]
            a = " ".join('%s="%s"' % (k, vec(*v)) for k, v in attrs.items())
            ROBOT_GEOMS.append(("%s_%s" % (link, kind), group))
            w('%s  <geom name="%s_%s" type="%s" %s contype="%d" conaffinity="%d" mass="0"/>'
              % (ind, link, kind, kind, a, ct, ca))
        # Sites.
        if link == "torso":
            w('%s  <site name="imu_gyro" pos="%s" size="0.005"/>' % (ind, vec(*GYRO_POS)))
            w('%s  <site name="imu_accel" pos="%s" size="0.005"/>' % (ind, vec(*ACCEL_POS)))
            w('%s  <site name="hip_mid" pos="0 0 -0.085" size="0.004"/>' % ind)
        if link in ("l_ankle", "r_ankle"):
            s = link[0]
            w('%s  <site name="%s_sole" pos="0 0 %s" size="0.004"/>' % (ind, s, fmt(-FOOT_HEIGHT)))
            for name, (x, y) in FSR.items():
                if name[0] == s.upper():
                    w('%s  <site name="%s" pos="%s" size="0.004"/>'
                      % (ind, name, vec(x, y, -FOOT_HEIGHT)))
        if link in ("l_wrist", "r_wrist"):
            w('%s  <site name="%s_hand" pos="%s" size="0.004"/>' % (ind, link[0], vec(HAND_X, 0, HAND_Z)))
        for cj in by_parent.get(link, []):
            if cj["type"] == "revolute" and cj["name"] in MODEL_JOINTS:
                tree[cj["child"]] = link
                body(cj["child"], cj, depth + 1)
        w("%s</body>" % ind)

    w('<mujoco model="nao_v5">')
    w("  <!-- Generated by tools/gen_mjcf.py from sim_host/models/source/naoV50.urdf; do not edit.")
    w("       Nao H25 V5: free torso, 26 hinges (RHipYawPitch coupled to LHipYawPitch), masses,")
    w("       COMs and full inertias about the COM from the URDF. docs/sim.md explains every value. -->")
    w('  <compiler angle="radian" autolimits="true"/>')
    w("  <worldbody>")
    body("torso", None, 2)
    w("  </worldbody>")
    # Neighbour exclusions: leg bodies whose collision geoms are 2..3 joints apart along the
    # tree (parent-child pairs are excluded by MuJoCo itself).
    geom_bodies = [l for l in tree if any(g[2] in ("leg", "sole") for g in collision_geoms(l))]

    def chain(b):
        c = [b]
        while c[-1] in tree:
            c.append(tree[c[-1]])
        return c

    def dist(a, b):
        ca, cb = chain(a), chain(b)
        for i, x in enumerate(ca):
            if x in cb:
                return i + cb.index(x)
        return 99

    w("  <contact>")
    for i, a in enumerate(geom_bodies):
        for b in geom_bodies[i + 1:]:
            if 2 <= dist(a, b) <= 3:
                w('    <exclude body1="%s" body2="%s"/>' % (a, b))
    w("  </contact>")
    # One motor for both HipYawPitch joints: the equality constraint keeps RHipYawPitch equal to
    # LHipYawPitch (URDF mimic, multiplier 1); the actuator drives LHipYawPitch only.
    w("  <equality>")
    w('    <joint name="hip_yaw_pitch_coupling" joint1="RHipYawPitch" joint2="LHipYawPitch" '
      'polycoef="0 1 0 0 0" solref="0.002 1"/>')
    w("  </equality>")
    # Torque actuators: nao_sim computes the servo torque (docs/sim.md); ctrlrange = stall torque.
    w("  <actuator>")
    for name in LOLA:
        stall = MOTOR[motor_class(name)][1]
        w('    <motor name="%s" joint="%s" ctrlrange="%s %s"/>' % (name, name, fmt(-stall), fmt(stall)))
    w("  </actuator>")
    w("  <sensor>")
    w('    <gyro name="gyro" site="imu_gyro"/>')
    w('    <accelerometer name="accel" site="imu_accel"/>')
    w("  </sensor>")
    w("</mujoco>")
    return "\n".join(out) + "\n"


def solref_direct(contact_s, restitution):
    """MuJoCo's direct solref (-stiffness, -damping), in acceleration units of the contact's own
    effective mass (MuJoCo 2.2: K = -solref[0] / dmax^2, B = -solref[1] / dmax, and the
    constraint follows a = -dmax (K r + B v) at full impedance; SOLIMP makes dmax ~ 1): a
    damped spring whose half period is the contact time and whose velocity ratio over one
    bounce is the restitution: zeta = -ln e / sqrt(pi^2 + ln^2 e), w = pi / (T sqrt(1 - zeta^2))."""
    ln_e = math.log(restitution)
    zeta = -ln_e / math.sqrt(math.pi ** 2 + ln_e ** 2)
    wn = math.pi / (contact_s * math.sqrt(1 - zeta * zeta))
    return (-wn * wn, -2 * zeta * wn)


# Impedance of the ball and bob contacts: constant and close to 1, so the contact follows the
# spring above (MuJoCo's default 0.9..0.95 would scale it by the impedance).
SOLIMP_HARD = (0.99, 0.99, 0.001, 0.5, 2)
BALL_CONTACT_S = math.pi * math.sqrt(BALL_MASS / BALL_STIFFNESS)


# Ball and bob pairs report contacts up to 2 cm apart without acting on them (margin = gap):
# nao_sim sub-steps only while such a contact is near or on (docs/sim.md "Timestep").
NEAR_MARGIN = 0.02


def pair(w, g1, g2, condim, friction, solref=None, solimp=None, near=False):
    extra = ""
    if near:
        extra += ' margin="%s" gap="%s"' % (fmt(NEAR_MARGIN), fmt(NEAR_MARGIN))
    if solref is not None:
        extra += ' solref="%s"' % vec(*solref)
    if solimp is not None:
        extra += ' solimp="%s"' % vec(*solimp)
    w('    <pair geom1="%s" geom2="%s" condim="%d" friction="%s"%s/>'
      % (g1, g2, condim, vec(*friction), extra))


def scene():
    out = []
    w = out.append
    ct, ca = GROUP["floor"]
    w('<mujoco model="nao_v5_scene">')
    w("  <!-- Generated by tools/gen_mjcf.py; do not edit. Floor (carpet), the paper's tennis ball, the")
    w("       pendulum rig of the paper's section 5.2 (parked far away until a scenario places it),")
    w("       explicit contact pairs for sole-floor, ball and bob. docs/sim.md \"Parameters\". -->")
    # Sparse Jacobians and a 1e-6 solver tolerance: the same physics within the seed spread, faster.
    w('  <option timestep="%s" integrator="Euler" gravity="0 0 %s" cone="elliptic" jacobian="sparse" '
      'tolerance="1e-6"/>' % (fmt(TIMESTEP), fmt(-GRAVITY)))
    w('  <size njmax="1000" nconmax="200"/>')
    w('  <visual><global offwidth="1280" offheight="720"/></visual>')
    w('  <include file="nao_v5.xml"/>')
    w("  <asset>")
    w('    <texture name="carpet" type="2d" builtin="checker" rgb1="0.2 0.5 0.2" rgb2="0.25 0.55 0.25" width="64" height="64"/>')
    w('    <material name="carpet" texture="carpet" texrepeat="20 20"/>')
    w("  </asset>")
    w("  <worldbody>")
    w('    <light pos="0 0 3" dir="0 0 -1" directional="true"/>')
    w('    <geom name="floor" type="plane" size="10 10 0.1" material="carpet" contype="%d" '
      'conaffinity="%d" condim="3" friction="%s 0.005 0.0001"/>' % (ct, ca, fmt(FRICTION_FOOT_FLOOR)))
    # The ball: a shell (I = BALL_INERTIA_FACTOR m r^2); contacts only through the pairs below.
    I = BALL_INERTIA_FACTOR * BALL_MASS * BALL_RADIUS ** 2
    w('    <body name="ball" pos="0.2 0 %s">' % fmt(BALL_RADIUS))
    w('      <freejoint name="ball_free"/>')
    w('      <inertial pos="0 0 0" mass="%s" diaginertia="%s"/>' % (fmt(BALL_MASS), vec(I, I, I)))
    w('      <geom name="ball" type="sphere" size="%s" mass="0" rgba="1 0.4 0 1" contype="0" '
      'conaffinity="0"/>' % fmt(BALL_RADIUS))
    w("    </body>")
    # Pendulum rig: the frame 'pendulum_rig' stands where the bob, hanging, touches the robot;
    # its x axis is the swing direction. Rack post and beam are visual only (no contacts; their
    # nominal masses only let MuJoCo compute the static body's inertia).
    w('    <body name="pendulum_rig" pos="%s 0">' % vec(*PARK))
    w('      <geom name="rack_post" type="box" pos="0 0.35 %s" size="0.015 0.015 %s" rgba="0.5 0.5 0.5 1" '
      'contype="0" conaffinity="0" mass="2"/>' % (fmt(PEND_RACK / 2), fmt(PEND_RACK / 2)))
    w('      <geom name="rack_beam" type="box" pos="0 0.175 %s" size="0.015 0.175 0.015" rgba="0.5 0.5 0.5 1" '
      'contype="0" conaffinity="0" mass="0.5"/>' % fmt(PEND_RACK))
    w('      <body name="pendulum" pos="0 0 %s">' % fmt(PEND_RACK))
    w('        <joint name="pendulum_swing" type="hinge" axis="0 1 0" damping="0"/>')
    w('        <geom name="rope" type="capsule" fromto="0 0 0 0 0 %s" size="0.002" mass="0.001" '
      'rgba="0.8 0.8 0.6 1" contype="0" conaffinity="0"/>' % fmt(-PEND_ROPE + PEND_BOB_R))
    w('        <geom name="pendulum_bob" type="sphere" pos="0 0 %s" size="%s" mass="%s" rgba="0.3 0.3 0.8 1" '
      'contype="0" conaffinity="0"/>' % (fmt(-PEND_ROPE), fmt(PEND_BOB_R), fmt(PEND_MASS)))
    w("      </body>")
    w("    </body>")
    w("  </worldbody>")
    # Explicit contact pairs: each with its own friction (slide slide spin roll roll) and, for
    # ball and bob, its own stiffness and restitution; sole-floor keeps MuJoCo's default soft,
    # critically damped contact (solref 0.02 1: carpet, no bounce).
    ball_ref = solref_direct(BALL_CONTACT_S, BALL_RESTITUTION)
    bob_ref = solref_direct(PEND_CONTACT_S, PEND_RESTITUTION)
    w("  <contact>")
    for g, group in ROBOT_GEOMS:
        if group == "sole":
            pair(w, "floor", g, 3, (FRICTION_FOOT_FLOOR, FRICTION_FOOT_FLOOR, 0.005, 0.0001, 0.0001))
    pair(w, "ball", "floor", 6, (FRICTION_BALL_FLOOR, FRICTION_BALL_FLOOR, 0.005, BALL_MU_ROLL,
                                 BALL_MU_ROLL), ball_ref, SOLIMP_HARD, near=True)
    for g, group in ROBOT_GEOMS:
        if group in ("sole", "leg"):
            pair(w, "ball", g, 3, (FRICTION_BALL_FOOT, FRICTION_BALL_FOOT, 0.005, 0.0001, 0.0001),
                 ball_ref, SOLIMP_HARD, near=True)
    for g, _group in ROBOT_GEOMS:
        pair(w, "pendulum_bob", g, 3, (FRICTION_BOB_ROBOT, FRICTION_BOB_ROBOT, 0.005, 0.0001, 0.0001),
             bob_ref, SOLIMP_HARD, near=True)
    w("  </contact>")
    w("</mujoco>")
    return "\n".join(out) + "\n"


def main():
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n")[1],
                           exit_codes='0 written, 1 bad URDF, 2 usage')
    ap.add_argument("--out", default="sim_host/models")
    ap.add_argument("--urdf", default=URDF)
    a = ap.parse_args()
    if not os.path.isfile(a.urdf):
        sys.exit("gen_mjcf: no URDF at " + a.urdf)
    links, joints = parse_urdf(a.urdf)
    names = {j["name"] for j in joints}
    missing = MODEL_JOINTS - names
    if missing:
        sys.exit("gen_mjcf: URDF lacks joints: " + ", ".join(sorted(missing)))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "nao_v5.xml"), "w") as f:
        f.write(build(links, joints))
    with open(os.path.join(a.out, "scene.xml"), "w") as f:
        f.write(scene())


if __name__ == "__main__":
    main()
