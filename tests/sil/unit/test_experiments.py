"""tools/experiments.py: trial specs, the comparison table, the report, and the whole pipeline
against a fake nao_sim (outcomes and traces computed from the seed): all keys present, the
figures match what the fake produced, and a second run writes byte-identical files."""

import json
import math
import os
import sys
import tempfile
import textwrap
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import experiments as E  # noqa: E402
import sil_stats  # noqa: E402

# Fake sim: kick direction = target + (seed % 7) - 2 deg, distance 5 + (seed % 5) / 10 m; the
# seed 2003 (the side kick's 4th trial) falls. Pendulum: hit at frame 20, gyro error decays as
# 0.8 exp(-k/tau) cos(k/4) with tau 15 frames (balance on) and the robot falls at frame 95
# without balance.
FAKE_SIM = textwrap.dedent("""\
    #!/usr/bin/python3
    import json, math, sys
    a = sys.argv[1:]
    def opt(k, d=None):
        return a[a.index(k) + 1] if k in a else d
    seed = int(opt("--seed"))
    sc = opt("--scenario")
    trace = open(opt("--trace"), "w")
    trace.write("t,gyro_meas_x,gyro_meas_y,gyro_true_y,gyro_offset_pitch\\n")
    if sc == "kick":
        tgt = float(opt("--direction"))
        out = {"scenario": sc, "seed": seed, "fell": seed == 2003,
               "ball_direction_deg": tgt + (seed % 7) - 2.0, "target_direction_deg": tgt,
               "ball_distance_m": 5.0 + (seed % 5) / 10.0, "max_torso_tilt_deg": 3.0,
               "realtime_factor": 30.0}
        for i in range(10):
            trace.write("%g,0,0,0,0\\n" % (0.02 * i))
    else:
        bal = opt("--balance") == "on"
        n = int(float(opt("--duration")) / 0.02)
        fell = not bal
        for i in range(n if bal else 96):
            k = i - 20
            e = 0.0 if k < 0 else 0.8 * math.exp(-k / 15.0) * math.cos(k / 4.0)
            if not bal and k >= 0:
                e = 0.05 * k
            trace.write("%g,0,%r,%r,%r\\n" % (0.02 * i, e, e, -0.1 * e if bal else 0.0))
        out = {"scenario": sc, "seed": seed, "fell": fell, "impact_time_s": 0.4,
               "max_torso_tilt_deg": 80.0 if fell else 4.0 + seed % 3,
               "fall_time_s": 0.02 * 95 if fell else None}
    json.dump(out, open(opt("--json"), "w"))
    """)
FAKE_FW = "#!/usr/bin/python3\nimport time\nwhile True:\n    time.sleep(1)\n"


class SpecsTest(unittest.TestCase):
    def test_kick_specs_box_and_seeds(self):
        box = {"dx": 0.02, "dy": 0.01}
        a = E.kick_specs("straight", 25, 1000, "right", 0.0, (0.15, -0.05), box, "kick_forward", 60)
        b = E.kick_specs("straight", 25, 1000, "right", 0.0, (0.15, -0.05), box, "kick_forward", 60)
        self.assertEqual(a, b)
        self.assertEqual([s["seed"] for s in a], list(range(1000, 1025)))
        xs = [s["ball"][0] for s in a]
        ys = [s["ball"][1] for s in a]
        self.assertTrue(all(0.13 <= x <= 0.17 for x in xs))
        self.assertTrue(all(-0.06 <= y <= -0.04 for y in ys))
        self.assertGreater(max(xs) - min(xs), 0.02)  # really spread over the box
        self.assertEqual(len({s["name"] for s in a}), 25)

    def test_nominal_ball_mirrors(self):
        r, _ = E.nominal_ball("no_such_motion", "right")
        l, src = E.nominal_ball("no_such_motion", "left")
        self.assertEqual(src, "default")
        self.assertEqual(l, (r[0], -r[1]))

    def test_pendulum_specs(self):
        s = E.pendulum_specs(10, 4000, False, 6.0, 60)
        self.assertEqual(len(s), 10)
        self.assertFalse(any(x["balance"] for x in s))
        self.assertNotIn("ball", s[0])


def _kick_summary(devs, falls=0):
    outs = [{"ball_direction_deg": d, "target_direction_deg": 0.0, "ball_distance_m": 5.0,
             "fell": i < falls} for i, d in enumerate(devs)]
    return sil_stats.kick_summary(outs)


class ComparisonTest(unittest.TestCase):
    def test_targets(self):
        res = {"straight": _kick_summary([1.0, 2.0, 3.0, 2.0, 1.5]),
               "mirrored": _kick_summary([4.0, 5.0, 4.5, 3.9]),
               "side": _kick_summary([12.0, 11.0, 9.0], falls=1)}
        rows = {r["key"]: r for r in E.comparison(res)}
        self.assertTrue(rows["straight.deviation_deg.mean"]["met"])
        self.assertTrue(rows["straight.deviation_deg.std"]["met"])
        self.assertTrue(rows["straight.falls"]["met"])
        self.assertFalse(rows["mirrored.deviation_deg.mean"]["met"])  # 4.35 vs 1.9: > 1 deg worse
        self.assertFalse(rows["side.deviation_deg.mean"]["met"])
        self.assertFalse(rows["side.falls"]["met"])
        self.assertEqual(rows["straight.deviation_deg.mean"]["paper"], "3.32")
        # Every key names a real number in the results.
        for key in rows:
            if key.endswith("ks.normal"):
                continue
            E._lookup(res, key)

    def test_missed_straight(self):
        rows = {r["key"]: r for r in E.comparison({"straight": _kick_summary([3.0, 9.0, 6.0])})}
        self.assertFalse(rows["straight.deviation_deg.mean"]["met"])
        self.assertFalse(rows["straight.deviation_deg.std"]["met"])


class PipelineTest(unittest.TestCase):
    def test_fake_pipeline_is_complete_and_reproducible(self):
        with tempfile.TemporaryDirectory(prefix="bk_exp_") as d:
            sim = os.path.join(d, "fake_sim")
            fw = os.path.join(d, "fake_fw")
            for p, t in ((sim, FAKE_SIM), (fw, FAKE_FW)):
                with open(p, "w") as f:
                    f.write(t)
                os.chmod(p, 0o755)
            kw = {"sim_bin": sim, "firmware_cmd": [fw], "settle_s": 0.02}
            outs = []
            for run in ("a", "b"):
                out = os.path.join(d, "docs_" + run)
                res, errors = E.run(None, 4, out, "lcm", os.path.join(d, "work_" + run), kw)
                self.assertEqual(errors, 0)
                outs.append(out)
            files = sorted(os.listdir(outs[0]))
            self.assertEqual(files, ["results.json", "results.md", "results_direction.png", "results_mirrored.png",
                                     "results_pendulum.png", "results_side.png",
                                     "results_straight.png"])
            for f in files:
                with open(os.path.join(outs[0], f), "rb") as x, open(os.path.join(outs[1], f), "rb") as y:
                    self.assertEqual(x.read(), y.read(), f + " differs between two runs")
            with open(os.path.join(outs[0], "results.json")) as f:
                res = json.load(f)
            st = res["straight"]
            exp_signed = [(s % 7) - 2.0 for s in range(1000, 1004)]
            self.assertEqual(st["signed_deviations_deg"], exp_signed)
            self.assertAlmostEqual(st["deviation_deg"]["mean"],
                                   sum(abs(v) for v in exp_signed) / 4)
            self.assertEqual(res["side"]["falls"], 1)
            self.assertEqual(res["mirrored"]["per_trial"][0]["ball_true_m"][1] > 0,
                             res["straight"]["per_trial"][0]["ball_true_m"][1] < 0)
            on, off = res["pendulum"]["with_balance"], res["pendulum"]["without_balance"]
            self.assertEqual((on["falls"], off["falls"]), (0, 4))
            # Compensation: last frame with |0.8 exp(-k/15) cos(k/4)| > 0.1, counted from the hit.
            last = max(k for k in range(280) if abs(0.8 * math.exp(-k / 15.0) * math.cos(k / 4.0)) > 0.1)
            self.assertEqual(on["compensation_frames"]["mean"], last + 1)
            self.assertEqual(on["per_trial"][0]["impact_frame"], 20)
            self.assertEqual(off["fall_frame"]["mean"], 75)
            with open(os.path.join(outs[0], "results.md")) as f:
                md = f.read()
            self.assertIn("| straight kick: mean deviation (deg) | 3.32 |", md)
            self.assertIn("pendulum with balancing: falls | 0/10 | 0/4", md)

            # --only keeps the other sections and rewrites its own.
            res2, _ = E.run("side", 2, outs[0], "lcm", os.path.join(d, "work_c"), kw)
            self.assertEqual(res2["side"]["trials"], 2)
            self.assertEqual(res2["straight"]["trials"], 4)


if __name__ == "__main__":
    unittest.main()
