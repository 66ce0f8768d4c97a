"""tools/sil_run.py against fake firmware / sim programs: results are collected, failures are
reported per trial, and no process is left behind on any exit path (normal end, trial timeout,
a firmware that ignores SIGTERM, Ctrl-C of the runner)."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import sil_run  # noqa: E402

FAKE_SIM = textwrap.dedent("""\
    #!/usr/bin/python3
    # Fake nao_sim: writes an outcome and a trace from its arguments; --seed 99 hangs,
    # --seed 98 exits 4 without an outcome.
    import json, sys, time
    a = sys.argv[1:]
    def opt(k, d=None):
        return a[a.index(k) + 1] if k in a else d
    seed = int(opt("--seed", "0"))
    if seed == 99:
        time.sleep(600)
    if seed == 98:
        sys.exit(4)
    if seed == 97:
        json.dump({"error": None, "request_error": "unknown motion"}, open(opt("--json"), "w"))
        sys.exit(0)
    out = {"scenario": opt("--scenario"), "seed": seed, "fell": False,
           "ball_direction_deg": float(opt("--direction", "0")) + seed * 0.5,
           "target_direction_deg": float(opt("--direction", "0")),
           "ball_distance_m": 5.0, "argv": a}
    json.dump(out, open(opt("--json"), "w"))
    with open(opt("--trace"), "w") as f:
        f.write("t,gyro_y\\n0,0.1\\n0.02,0.0\\n")
    """)

FAKE_FW = textwrap.dedent("""\
    #!/usr/bin/python3
    # Fake bezkickd: runs until killed; with --stubborn it ignores SIGTERM.
    import os, signal, sys, time
    if "--log" in sys.argv:
        with open(sys.argv[sys.argv.index("--log") + 1], "a") as f:
            f.write("%d\\n" % os.getpid())
    if "--stubborn" in sys.argv:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    while True:
        time.sleep(1)
    """)


# How long the fake firmware and sim may take to start: a wait, not a bound (it ends as soon as
# they run). In one clean-clone CI run on a quiet machine the fakes came up only after the 20 s
# this was before: the runner's Ctrl-C test saw only the runner itself, and at its tearDown a
# second process had come up. Not traced; the likely wait is making the private network
# namespace (tools/netns-run.sh, unshare -n) while the kernel still tears down earlier ones.
START_WAIT_S = 90


def _procs_with(marker):
    """PIDs whose command line mentions marker (our temp dir), excluding zombies."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read().decode(errors="replace")
            with open("/proc/%s/stat" % pid) as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if marker in cmd and state != "Z":
            found.append(int(pid))
    return found


class SilRunTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="bk_silrun_")
        self.dir = self.tmp.name
        self.sim = os.path.join(self.dir, "fake_sim")
        self.fw = os.path.join(self.dir, "fake_fw")
        for p, text in ((self.sim, FAKE_SIM), (self.fw, FAKE_FW)):
            with open(p, "w") as f:
                f.write(text)
            os.chmod(p, 0o755)

    def tearDown(self):
        left = _procs_with(self.dir)
        for pid in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.tmp.cleanup()
        self.assertEqual(left, [], "processes left behind")

    def _specs(self, seeds):
        return [{"name": "t%d" % i, "scenario": "kick", "motion": "kick_forward", "foot": "right",
                 "ball": (0.15, -0.05), "target_angle_deg": 0.0, "balance": True, "seed": s}
                for i, s in enumerate(seeds)]

    def test_batch_collects_outcomes_and_cleans_up(self):
        seen = []
        res = sil_run.run_batch(self._specs([1, 2, 3]), os.path.join(self.dir, "out"),
                                sim_bin=self.sim, firmware_cmd=[self.fw], settle_s=0.05,
                                progress=lambda k, n, r: seen.append((k, n, r["name"])))
        self.assertEqual(seen, [(1, 3, "t0"), (2, 3, "t1"), (3, 3, "t2")])
        for r, s in zip(res, [1, 2, 3]):
            self.assertIsNone(r["error"])
            self.assertEqual(r["outcome"]["seed"], s)
            self.assertAlmostEqual(r["outcome"]["ball_direction_deg"], s * 0.5)
            self.assertTrue(os.path.exists(r["trace"]))
        argv = res[0]["outcome"]["argv"]
        self.assertIn("--lockstep", argv)
        self.assertEqual(argv[argv.index("--ball") + 1], "0.150000,-0.050000")
        self.assertEqual(argv[argv.index("--balance") + 1], "on")
        self.assertEqual(_procs_with(self.dir), [])

    def test_fresh_firmware_per_trial_or_one_for_all(self):
        for fresh, starts in ((True, 3), (False, 1)):
            log = os.path.join(self.dir, "fw_%s.log" % fresh)
            res = sil_run.run_batch(self._specs([1, 2, 3]), os.path.join(self.dir, "out"),
                                    sim_bin=self.sim, firmware_cmd=[self.fw, "--log", log],
                                    settle_s=0.05, fresh_firmware=fresh)
            self.assertTrue(all(r["error"] is None for r in res))
            with open(log) as f:
                self.assertEqual(len(f.read().split()), starts)

    def test_jobs_run_side_by_side_with_the_same_results(self):
        # JOBS=N: N launchers, each with its own firmware in its own network namespace, every
        # N-th trial; the results come back in spec order and equal those of JOBS=1.
        seeds = [1, 2, 3, 4, 5]
        one = sil_run.run_batch(self._specs(seeds), os.path.join(self.dir, "one"),
                                sim_bin=self.sim, firmware_cmd=[self.fw], jobs=1)
        two = sil_run.run_batch(self._specs(seeds), os.path.join(self.dir, "two"),
                                sim_bin=self.sim, firmware_cmd=[self.fw], jobs=2)
        strip = lambda r: {k: v for k, v in r["outcome"].items() if k != "argv"}
        self.assertEqual([r["name"] for r in two], [r["name"] for r in one])
        self.assertEqual([strip(r) for r in two], [strip(r) for r in one])
        self.assertTrue(all(r["error"] is None for r in two))
        for g in ("plan.json", "plan.1.json"):
            self.assertTrue(os.path.exists(os.path.join(self.dir, "two", g)), g)
        with open(os.path.join(self.dir, "two", "plan.1.json")) as f:
            self.assertEqual([t["index"] for t in json.load(f)["trials"]], [1, 3])
        self.assertEqual(_procs_with(self.dir), [])

    def test_traffic_stays_in_a_private_namespace(self):
        # The fake sim records the interfaces it sees: only loopback.
        spy = os.path.join(self.dir, "spy_sim")
        with open(spy, "w") as f:
            f.write(FAKE_SIM.replace("import json, sys, time",
                                     "import json, sys, time, os\n"
                                     "open(sys.argv[sys.argv.index('--json')+1]+'.if','w')"
                                     ".write(' '.join(sorted(l.split(':')[0].strip() for l in "
                                     "open('/proc/self/net/dev').readlines()[2:])))"))
        os.chmod(spy, 0o755)
        res = sil_run.run_batch(self._specs([1]), os.path.join(self.dir, "out"), sim_bin=spy,
                                firmware_cmd=[self.fw], settle_s=0.05)
        with open(res[0]["json"] + ".if") as f:
            self.assertEqual(f.read(), "lo")
        self.assertIsNone(res[0]["error"])

    def test_failing_and_hanging_trials_are_reported_and_killed(self):
        specs = self._specs([98, 99, 5])
        specs[1]["timeout"] = 1.0
        t0 = time.monotonic()
        res = sil_run.run_batch(specs, os.path.join(self.dir, "out"), sim_bin=self.sim,
                                firmware_cmd=[self.fw, "--stubborn"], settle_s=0.05)
        self.assertLess(time.monotonic() - t0, 30)
        self.assertIn("exited with code 4", res[0]["error"])
        self.assertIsNone(res[0]["outcome"])
        self.assertTrue(res[1]["timed_out"])
        self.assertIn("timed out", res[1]["error"])
        self.assertIsNone(res[2]["error"])
        self.assertEqual(res[2]["outcome"]["seed"], 5)

    def test_refused_request_is_an_error(self):
        res = sil_run.run_batch(self._specs([97]), os.path.join(self.dir, "out"), sim_bin=self.sim,
                                firmware_cmd=[self.fw], settle_s=0.05)
        self.assertIn("unknown motion", res[0]["error"])

    def test_stale_outcome_is_not_reused(self):
        out = os.path.join(self.dir, "out")
        os.makedirs(out)
        with open(os.path.join(out, "t0.json"), "w") as f:
            json.dump({"seed": 1234}, f)
        res = sil_run.run_batch(self._specs([98]), out, sim_bin=self.sim, firmware_cmd=[self.fw],
                                settle_s=0.05)
        self.assertIsNone(res[0]["outcome"])
        self.assertIsNotNone(res[0]["error"])

    def test_missing_binary_is_a_clear_error(self):
        with self.assertRaises(sil_run.SilError) as cm:
            sil_run.run_batch(self._specs([1]), os.path.join(self.dir, "out"),
                              sim_bin=os.path.join(self.dir, "nope"), firmware_cmd=[self.fw])
        self.assertIn("missing", str(cm.exception))

    def test_duplicate_names_refused(self):
        specs = self._specs([1, 2])
        specs[1]["name"] = specs[0]["name"]
        with self.assertRaises(sil_run.SilError):
            sil_run.run_batch(specs, os.path.join(self.dir, "out"), sim_bin=self.sim,
                              firmware_cmd=[self.fw])

    def test_ctrl_c_of_the_runner_leaves_nothing(self):
        script = textwrap.dedent("""\
            import sys
            sys.path.insert(0, %r)
            import sil_run
            sil_run.install_signal_handlers()
            specs = [{"name": "h", "scenario": "kick", "seed": 99, "timeout": 300}]
            try:
                sil_run.run_batch(specs, %r, sim_bin=%r, firmware_cmd=[%r, "--stubborn"],
                                  settle_s=0.05)
            except KeyboardInterrupt:
                sys.exit(130)
            """) % (os.path.join(ROOT, "tools"), os.path.join(self.dir, "out"), self.sim, self.fw)
        # SIGINT as at a terminal: a shell without job control starts background jobs with it
        # ignored, and Python then never raises KeyboardInterrupt
        p = subprocess.Popen([sys.executable, "-c", script],
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        deadline = time.monotonic() + START_WAIT_S
        while time.monotonic() < deadline and len(_procs_with(self.dir)) < 2:
            time.sleep(0.05)
        self.assertGreaterEqual(len(_procs_with(self.dir)), 2, "fake processes did not start")
        p.send_signal(signal.SIGINT)
        self.assertEqual(p.wait(timeout=30), 130)
        self.assertEqual(_procs_with(self.dir), [])

    def test_sigkill_of_the_runner_leaves_nothing(self):
        script = textwrap.dedent("""\
            import sys
            sys.path.insert(0, %r)
            import sil_run
            specs = [{"name": "h", "scenario": "kick", "seed": 99, "timeout": 300}]
            sil_run.run_batch(specs, %r, sim_bin=%r, firmware_cmd=[%r], settle_s=0.05)
            """) % (os.path.join(ROOT, "tools"), os.path.join(self.dir, "out"), self.sim, self.fw)
        p = subprocess.Popen([sys.executable, "-c", script])
        deadline = time.monotonic() + START_WAIT_S
        while time.monotonic() < deadline and len(_procs_with(self.dir)) < 2:
            time.sleep(0.05)
        p.kill()
        p.wait()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and _procs_with(self.dir):
            time.sleep(0.05)
        self.assertEqual(_procs_with(self.dir), [])

    def test_sim_argv_pendulum_without_balance(self):
        a = sil_run.sim_argv({"scenario": "pendulum", "balance": False, "seed": 3}, "o.json",
                             "o.csv", sim_bin="nao_sim")
        self.assertEqual(a[:4], ["nao_sim", "--scenario", "pendulum", "--lockstep"])
        self.assertEqual(a[a.index("--balance") + 1], "off")
        self.assertNotIn("--ball", a)
        self.assertEqual(a[-4:], ["--json", "o.json", "--trace", "o.csv"])


if __name__ == "__main__":
    unittest.main()
