"""tools/exp_region.py's table draws: the left foot's balls for a direction are the right
foot's for its mirror image with y negated (paired feet), every draw lies inside the planner's
box and clear of the stand-pose feet, and inward_deg maps both feet to the right foot's turn."""

import math
import os
import sys
import unittest

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import exp_direction  # noqa: E402
import exp_region as R  # noqa: E402

# kick_long's -15 deg region for the right foot (bezkick-motion region: centre, back, forward,
# left = inward, right = outward) and its mirror image, the left foot's +15 deg.
RIGHT = {"refused": False, "kick_position": [0.1573, -0.1001], "back": 0.009, "forward": 0.045,
         "left": 0.055, "right": 0.045, "side": 0.045}
LEFT = dict(RIGHT, kick_position=[0.1573, 0.1001], left=0.045, right=0.055)


class DrawTest(unittest.TestCase):
    def test_inward_deg(self):
        self.assertEqual(R.inward_deg("right", -15), -15)
        self.assertEqual(R.inward_deg("left", 15), -15)
        self.assertEqual(R.inward_deg("left", -30), 30)

    def test_left_is_right_mirrored(self):
        ra, la = np.random.RandomState(9075), np.random.RandomState(9075)
        for _ in range(200):
            xr, yr = R.draw_ball(RIGHT, -15, "right", ra)
            xl, yl = R.draw_ball(LEFT, 15, "left", la)
            self.assertAlmostEqual(xl, xr, places=6)
            self.assertAlmostEqual(yl, -yr, places=6)

    def test_draws_inside_the_box_and_clear_of_the_feet(self):
        rng = np.random.RandomState(1)
        for reg, tgt, foot in ((RIGHT, -15, "right"), (LEFT, 15, "left")):
            for _ in range(200):
                x, y = R.draw_ball(reg, tgt, foot, rng)
                self.assertTrue(R.box_contains(reg, tgt, x, y), (foot, x, y))
                self.assertTrue(exp_direction.clear_of_feet(x, y), (foot, x, y))

    def test_inward_side_follows_the_foot(self):
        # a box 0 outward: every right-foot ball lies left of the kick line (inward), every
        # left-foot ball right of it
        th = math.radians(0.0)
        for foot, sign in (("right", 1.0), ("left", -1.0)):
            reg = {"kick_position": [0.17, -0.05 * sign], "back": 0.01, "forward": 0.05,
                   "left": 0.04 if foot == "right" else 0.0, "right": 0.0 if foot == "right" else 0.04}
            rng = np.random.RandomState(3)
            for _ in range(50):
                x, y = R.draw_ball(reg, 0, foot, rng)
                v = -(x - reg["kick_position"][0]) * math.sin(th) + (y - reg["kick_position"][1]) * math.cos(th)
                self.assertGreaterEqual(sign * v, -1e-9)


class ProbeCellTest(unittest.TestCase):
    """The probe's cells (probe_cell): a fall, an abort without a fall (the capture step) and
    a refusal read differently, and --touch adds the legs' contact depth only when they met."""

    KICKED = {"request_state": "done", "fell": False, "ball_distance_m": 5.85, "ball_direction_deg": -29.8,
              "target_direction_deg": -30.0, "legs_contact_frames": 17, "legs_contact_depth_max_m": 0.0015}

    def test_outcomes(self):
        self.assertEqual(R.probe_cell(dict(self.KICKED, request_state="aborted", fell=True)), "F")
        self.assertEqual(R.probe_cell(dict(self.KICKED, request_state="aborted")), "a")
        self.assertEqual(R.probe_cell(dict(self.KICKED, request_state="refused")), "r")
        self.assertEqual(R.probe_cell(None), "r")
        self.assertEqual(R.probe_cell(self.KICKED), " 5.8/ +0.2")
        self.assertEqual(R.probe_cell(dict(self.KICKED, ball_direction_deg=None)), " 5.8/+999.0")

    def test_touch(self):
        self.assertEqual(R.probe_cell(self.KICKED, touch=True), " 5.8/ +0.2 t1.5")
        self.assertEqual(R.probe_cell(dict(self.KICKED, legs_contact_frames=0), touch=True), " 5.8/ +0.2")


if __name__ == "__main__":
    unittest.main()
