"""tools/exp_balance.py's com_in_sole (the stance probe's COM over the standing sole): at the
zero pose it is the oracle's COM minus the sole point (the sole frame is the robot frame there),
the mirrored pose gives the same forward / outwards COM over the other sole, and a bent standing
ankle moves it the way the body leans."""

import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "tests", "oracle"))

import exp_balance as E  # noqa: E402
import fk_oracle  # noqa: E402

# stand_left's one-leg pose before a hit (nao_sim, measured joints, LoLA order)
POSE = [0, 0, 1.44961, 0.199418, 0, -0.0997088, 0, -0.12, -0.30, -0.38, 0.96, -0.64, 0.30,
        -0.05, -0.69, 1.2, -0.5, 0.05, 1.44961, -0.199418, 0, 0.0997088, 0, 0, 0]
MIRROR_SIGN = {"HeadYaw": -1, "LShoulderRoll": -1, "LElbowYaw": -1, "LElbowRoll": -1,
               "LWristYaw": -1, "LHipRoll": -1, "LAnkleRoll": -1, "RHipRoll": -1,
               "RAnkleRoll": -1, "RShoulderRoll": -1, "RElbowYaw": -1, "RElbowRoll": -1,
               "RWristYaw": -1}


def mirrored(q):
    """Left and right swapped, the roll / yaw angles negated (the URDF's axes)."""
    names = E.JOINT_NAMES
    out = [0.0] * 25
    for i, n in enumerate(names):
        other = "R" + n[1:] if n.startswith("L") else ("L" + n[1:] if n.startswith("R") else n)
        if other == "RHipYawPitch":
            other = "LHipYawPitch"
        out[names.index(other)] = q[i] * MIRROR_SIGN.get(n, 1)
    return out


class TestComInSole(unittest.TestCase):
    def test_zero_pose_is_the_oracle_com_minus_the_sole_point(self):
        u = fk_oracle.Urdf(E.URDF)
        v, _ = fk_oracle.oracle(u, [0.0] * 25)
        sole_l, com = v[0:3], v[12:15]
        x, y = E.com_in_sole([0.0] * 25, "left")
        self.assertAlmostEqual(x, com[0] - sole_l[0], places=9)
        self.assertAlmostEqual(y, com[1] - sole_l[1], places=9)
        # the COM is between the feet: inwards of the left sole point (y < 0 outwards)
        self.assertLess(y, -0.03)

    def test_mirrored_pose_same_over_the_other_sole(self):
        xl, yl = E.com_in_sole(POSE, "left")
        xr, yr = E.com_in_sole(mirrored(POSE), "right")
        # the V5's masses are not exactly symmetric (the URDF): within 2 mm
        self.assertAlmostEqual(xl, xr, delta=0.002)
        self.assertAlmostEqual(yl, yr, delta=0.002)

    def test_ankle_bend_moves_the_com_with_the_lean(self):
        # AnklePitch more negative (toes up relative to the shin) tilts the leg forward over
        # a flat sole: the COM goes forward of where it was.
        x0, _ = E.com_in_sole(POSE, "left")
        q = list(POSE)
        q[E.JOINT_NAMES.index("LAnklePitch")] -= 0.1
        x1, _ = E.com_in_sole(q, "left")
        self.assertGreater(x1, x0 + 0.015)


if __name__ == "__main__":
    unittest.main()
