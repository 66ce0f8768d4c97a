"""tools/balance_ceiling.py: the flywheel integral against Pratt et al.'s closed form, the
ray-to-sole distance, and the ceiling's shape (little hip reach where the stance leaves little room,
ratios >= 1 everywhere)."""

import math
import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import balance_ceiling as C  # noqa: E402


class TestCeiling(unittest.TestCase):
    def test_flywheel_matches_the_closed_form(self):
        # Constant torque (no speed limit: w0, vmax huge), bang-bang for t1 each way: the
        # capture point's reach is (tau / m g) (1 - e^(-w t1))^2 (Pratt 2006); the range
        # allowed is what t1 = 0.05 s takes, tau / J t1^2, and 1 % (the scan is in 1 ms steps).
        tau, j, m, h = 2.0, 0.1, 5.0, 0.25
        t1 = 0.05
        rng = tau / j * t1 * t1
        saved, C.HIP_TURN_CAP_RAD = C.HIP_TURN_CAP_RAD, 10.0
        try:
            got = C.flywheel_delta(j, m, (tau, 1e9, 1e9), rng * 1.01, h=h, dt=2e-5)
        finally:
            C.HIP_TURN_CAP_RAD = saved
        wn = math.sqrt(C.G / h)
        want = tau / (m * C.G) * (1.0 - math.exp(-wn * t1)) ** 2
        self.assertAlmostEqual(got, want, delta=0.03 * want)

    def test_no_range_no_reach(self):
        self.assertEqual(C.flywheel_delta(0.1, 5.0, C.SERVO["roll"], 0.0), 0.0)

    def test_ray_to_box(self):
        box = (-0.048, 0.114, -0.038, 0.048)
        self.assertAlmostEqual(C.ray_to_box((0.02, 0.004), (1.0, 0.0), box), 0.094, places=6)
        self.assertAlmostEqual(C.ray_to_box((0.02, 0.004), (0.0, -1.0), box), 0.042, places=6)
        d = (math.sqrt(0.5), math.sqrt(0.5))
        self.assertAlmostEqual(C.ray_to_box((0.0, 0.0), d, box), 0.048 / d[1], places=6)

    def test_ceiling_shape(self):
        r = C.ceiling()
        # The standing HipRoll 0.066 rad above its limit (stand_left's stance): little room
        # towards the lifted foot.
        self.assertGreater(r["model"]["hip_delta_m"]["-y"], 0.0)
        self.assertLess(r["model"]["hip_delta_m"]["-y"], 0.5 * r["model"]["hip_delta_m"]["+y"])
        self.assertGreater(r["model"]["hip_delta_m"]["+y"], 0.01)
        for a, v in r["directions"].items():
            self.assertGreaterEqual(v["ratio"], 1.0, a)
            self.assertGreater(v["margin_m"], 0.02, a)
        self.assertLess(r["directions"]["270"]["ratio"], r["directions"]["90"]["ratio"])
        self.assertGreater(r["directions"]["90"]["ratio"], 1.2)
        self.assertAlmostEqual(r["model"]["mass_kg"], 5.3, delta=0.2)  # the V5's mass

    def test_stance_moves_the_com(self):
        # The COM's ground point is the foot centre plus stand_left's stance (motions/), and the
        # margins follow it: from behind the toe's distance, towards the lifted foot the inner
        # edge's.
        sx, sy = C.stance_offset()
        self.assertAlmostEqual(C.COM_IN_SOLE[0], C.FOOT_CENTRE[0] + sx, places=9)
        self.assertAlmostEqual(C.COM_IN_SOLE[1], C.FOOT_CENTRE[1] + sy, places=9)
        r = C.ceiling()
        self.assertAlmostEqual(r["directions"]["0"]["margin_m"], C.SOLE["front"] - C.COM_IN_SOLE[0],
                               places=9)
        self.assertAlmostEqual(r["directions"]["270"]["margin_m"], C.SOLE["inner"] + C.COM_IN_SOLE[1],
                               places=9)
        saved = C.COM_IN_SOLE
        try:
            C.COM_IN_SOLE = (saved[0] + 0.01, saved[1])
            self.assertAlmostEqual(C.ceiling()["directions"]["180"]["margin_m"],
                                   r["directions"]["180"]["margin_m"] + 0.01, places=9)
        finally:
            C.COM_IN_SOLE = saved

if __name__ == "__main__":
    unittest.main()
