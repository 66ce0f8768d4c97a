"""tools/sil_stats.py on constructed data: deviations, summaries, the KS test, the pendulum's
time to compensate, and the SIL test's pass/fail checks."""

import math
import os
import sys
import unittest

import numpy as np
from scipy import stats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import sil_stats as S  # noqa: E402


def kick(direction, target=0.0, dist=5.0, fell=False, **kw):
    o = {"ball_direction_deg": direction, "target_direction_deg": target, "ball_distance_m": dist,
         "fell": fell}
    o.update(kw)
    return o


class DeviationTest(unittest.TestCase):
    def test_wrap(self):
        self.assertEqual(S.wrap_deg(190.0), -170.0)
        self.assertEqual(S.wrap_deg(-190.0), 170.0)
        self.assertEqual(S.wrap_deg(180.0), -180.0)
        self.assertEqual(S.wrap_deg(0.0), 0.0)
        with self.assertRaises(ValueError):
            S.wrap_deg(float("nan"))

    def test_signed_deviation_across_the_seam(self):
        self.assertAlmostEqual(S.signed_deviation_deg(kick(3.5)), 3.5)
        self.assertAlmostEqual(S.signed_deviation_deg(kick(-2.0)), -2.0)
        self.assertAlmostEqual(S.signed_deviation_deg(kick(85.0, 90.0)), -5.0)
        self.assertAlmostEqual(S.signed_deviation_deg(kick(-178.0, 178.0)), 4.0)

    def test_ball_that_did_not_move_has_no_direction(self):
        # nao_sim writes 0 deg when the ball never moved: that must not pass as a perfect kick.
        with self.assertRaises(ValueError):
            S.signed_deviation_deg(kick(0.0, dist=0.05))
        self.assertEqual(S.signed_deviation_deg(kick(1.0, dist=0.1)), 1.0)
        s = S.kick_summary([kick(0.0, dist=0.0), kick(2.0)])
        self.assertEqual(s["no_direction"], 1)
        self.assertEqual(s["deviations_deg"], [2.0])

    def test_bad_outcomes(self):
        with self.assertRaises(KeyError):
            S.signed_deviation_deg({"target_direction_deg": 0.0})
        with self.assertRaises(ValueError):
            S.signed_deviation_deg(kick(None))
        with self.assertRaises(ValueError):
            S.signed_deviation_deg(kick(float("inf")))
        with self.assertRaises(ValueError):
            S.signed_deviation_deg(kick("3"))


class SummaryTest(unittest.TestCase):
    def test_values(self):
        s = S.summary([1.0, 2.0, 3.0, 4.0])
        self.assertEqual(s["n"], 4)
        self.assertAlmostEqual(s["mean"], 2.5)
        self.assertAlmostEqual(s["std"], math.sqrt(5.0 / 3.0))  # ddof = 1
        self.assertEqual((s["min"], s["max"]), (1.0, 4.0))

    def test_small(self):
        self.assertIsNone(S.summary([])["mean"])
        s = S.summary([2.0])
        self.assertEqual(s["mean"], 2.0)
        self.assertIsNone(s["std"])
        with self.assertRaises(ValueError):
            S.summary([1.0, float("nan")])

    def test_within_one_sigma(self):
        # mean 0, std 1.2247: the two outer values are outside.
        self.assertEqual(S.within_one_sigma([-1.5, -0.5, 0.0, 0.5, 1.5]), 3)
        self.assertIsNone(S.within_one_sigma([1.0]))


class KsTest(unittest.TestCase):
    def test_normal_sample_passes(self):
        x = np.random.RandomState(1).normal(3.3, 2.1, 25)
        r = S.ks_normal(x)
        ref = stats.kstest(x, "norm", args=(np.mean(x), np.std(x, ddof=1)))
        self.assertAlmostEqual(r["statistic"], ref.statistic)
        self.assertAlmostEqual(r["p_value"], ref.pvalue)
        self.assertTrue(r["normal"])
        self.assertGreater(r["p_value_lilliefors"], 0.05)
        # The tolerance band of Fig. 4 right: critical D for n = 25 at 0.05 is 0.2640.
        self.assertAlmostEqual(r["critical_d"], 0.2640, places=3)

    def test_bimodal_sample_fails(self):
        x = np.concatenate([np.zeros(20), np.full(20, 10.0)]) + \
            np.random.RandomState(2).normal(0, 0.05, 40)
        r = S.ks_normal(x)
        self.assertLess(r["p_value_lilliefors"], 0.05)

    def test_strongly_skewed_sample_fails_plain_ks(self):
        x = np.concatenate([np.zeros(40), [100.0]])
        self.assertFalse(S.ks_normal(x)["normal"])

    def test_lilliefors_is_reproducible(self):
        x = np.random.RandomState(3).normal(0, 1, 25)
        self.assertEqual(S.lilliefors_p(x), S.lilliefors_p(x))

    def test_degenerate(self):
        self.assertIsNone(S.ks_normal([1.0, 1.0, 1.0])["normal"])
        self.assertIsNone(S.ks_normal([1.0, 2.0])["statistic"])


class KickSummaryTest(unittest.TestCase):
    def test_figures(self):
        outs = [kick(2.0, dist=5.0), kick(-4.0, dist=5.5), kick(3.0, fell=True, dist=4.5),
                kick(None, dist=0.0)]
        s = S.kick_summary(outs)
        self.assertEqual(s["trials"], 4)
        self.assertEqual(s["falls"], 1)
        self.assertEqual(s["no_direction"], 1)
        self.assertEqual(s["deviations_deg"], [2.0, 4.0, 3.0])
        self.assertEqual(s["signed_deviations_deg"], [2.0, -4.0, 3.0])
        self.assertAlmostEqual(s["deviation_deg"]["mean"], 3.0)
        self.assertAlmostEqual(s["deviation_deg"]["std"], 1.0)
        self.assertAlmostEqual(s["signed_deviation_deg"]["mean"], 1.0 / 3.0)
        self.assertAlmostEqual(s["distance_m"]["mean"], 3.75)
        self.assertEqual(s["distance_m"]["n"], 4)

    def test_side_kick_target(self):
        s = S.kick_summary([kick(80.0, 90.0), kick(95.0, 90.0)])
        self.assertEqual(s["deviations_deg"], [10.0, 5.0])


class CompensationTest(unittest.TestCase):
    def test_decaying_oscillation(self):
        # quiet, impact at frame 10, a decaying oscillation, quiet to the end.
        e = [0.0] * 10 + [0.8 * math.exp(-k / 20.0) * math.cos(k / 3.0) for k in range(200)]
        frames, imp = S.compensation_frames(e, 0.05)
        self.assertEqual(imp, 10)
        last_out = max(i for i, v in enumerate(e) if abs(v) > 0.05)
        self.assertEqual(frames, last_out - 10 + 1)
        self.assertGreater(frames, 40)

    def test_given_impact_index(self):
        e = [0.0, 0.0, 0.0, 0.3, 0.2, 0.01, 0.0]
        self.assertEqual(S.compensation_frames(e, 0.05, impact_index=2), (3, 2))

    def test_never_leaves_band(self):
        self.assertEqual(S.compensation_frames([0.01, -0.02, 0.0], 0.05), (0, None))

    def test_not_compensated(self):
        self.assertEqual(S.compensation_frames([0.0, 0.5, 0.4, 0.3], 0.05), (None, 1))

    def test_bad_input(self):
        with self.assertRaises(ValueError):
            S.compensation_frames([0.0, 1.0], 0.0)
        with self.assertRaises(ValueError):
            S.compensation_frames([0.0, float("nan")], 0.1)
        with self.assertRaises(ValueError):
            S.compensation_frames([0.0, 1.0], 0.1, impact_index=5)

    def test_pendulum_summary(self):
        trials = [{"fell": False, "max_torso_tilt_deg": 4.0, "compensation_frames": 100},
                  {"fell": False, "max_torso_tilt_deg": 6.0, "compensation_frames": 150},
                  {"fell": False, "max_torso_tilt_deg": 6.0, "compensation_frames": None},
                  {"fell": True, "max_torso_tilt_deg": 80.0, "compensation_frames": None,
                   "fall_frame": 70}]
        s = S.pendulum_summary(trials)
        self.assertEqual(s["falls"], 1)
        self.assertEqual(s["not_compensated"], 1)
        self.assertAlmostEqual(s["compensation_frames"]["mean"], 125.0)
        self.assertEqual(s["fall_frame"]["mean"], 70.0)
        self.assertAlmostEqual(s["max_torso_tilt_deg"]["max"], 80.0)


class ChecksTest(unittest.TestCase):
    def test_kick_passes(self):
        self.assertEqual(S.check_kick(kick(5.0, dist=3.0)), [])
        self.assertEqual(S.check_kick(kick(-14.9, dist=1.0)), [])

    def test_kick_fails_for_each_reason(self):
        self.assertEqual(len(S.check_kick(kick(1.0, fell=True))), 1)
        self.assertEqual(len(S.check_kick(kick(1.0, dist=0.99))), 1)
        self.assertEqual(len(S.check_kick(kick(15.1))), 1)
        self.assertEqual(len(S.check_kick(kick(74.9, 90.0))), 1)
        self.assertEqual(len(S.check_kick(kick(None, dist=None))), 2)
        self.assertEqual(len(S.check_kick({})), 3)  # fell missing counts as a failure too

    def test_pendulum(self):
        self.assertEqual(S.check_pendulum({"fell": False}), [])
        self.assertEqual(len(S.check_pendulum({"fell": True})), 1)
        self.assertEqual(len(S.check_pendulum({})), 1)


if __name__ == "__main__":
    unittest.main()
