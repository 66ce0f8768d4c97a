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


if __name__ == "__main__":
    unittest.main()
