#!/usr/bin/python3
"""tools/campaign.py against the real bezkickd and nao_sim (make check-campaign).

- local vs Ray: the same small SPEC (a straight kick, a ball the planner refuses, a short
  pendulum trial) run with --runner local --jobs 2 and with --runner ray on a local cluster
  gives the same OUT apart from the wall-clock keys;
- a trial that cannot run (a motion folder that does not exist) is retried once and reported
  with its error, in its place, while the others keep their outcomes; exit code 1;
- bad SPEC lines (an unknown option, not JSON, a runner-owned key) exit 2 naming the line,
  nothing run;
- Ctrl-C (SIGINT) during a wall-clock trial ends the campaign with 130 and leaves no process
  behind, on either runner.
Run with build/venv-campaign/bin/python3 (it has ray); exits 0 when all pass.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import campaign  # noqa: E402

TOOL = os.path.join(ROOT, "tools", "campaign.py")
SPEC = [
    {"scenario": "kick", "motion": "kick", "foot": "right", "ball": [0.17, -0.05], "seed": 3},
    {"scenario": "kick", "motion": "kick", "foot": "right", "ball": [0.40, -0.05], "seed": 4},
    {"scenario": "pendulum", "pendulum_direction": 90, "balance": "on", "seed": 5,
     "duration": 6},
]


def write_spec(d, objs, name="spec.jsonl", extra_lines=()):
    p = os.path.join(d, name)
    with open(p, "w") as f:
        f.write("# a comment line and a blank line are skipped\n\n")
        for o in objs:
            f.write(json.dumps(o) + "\n")
        for line in extra_lines:
            f.write(line + "\n")
    return p


def run(args, timeout=600):
    return subprocess.run([sys.executable, TOOL] + args, capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def read_out(p):
    with open(p) as f:
        return [json.loads(line) for line in f]


def leftovers(tag):
    """Processes whose command line names tag (the campaign's work dir)."""
    out = subprocess.run(["pgrep", "-af", tag], capture_output=True, text=True).stdout
    return [line for line in out.splitlines() if "pgrep" not in line]


class CampaignTest(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp(prefix="bk-campaign-test-")

    def test_local_and_ray_agree(self):
        spec = write_spec(self.d, SPEC)
        lo, ra = os.path.join(self.d, "local.jsonl"), os.path.join(self.d, "ray.jsonl")
        r1 = run(["run", spec, "--runner", "local", "--jobs", "2", "--out", lo,
                  "--work", os.path.join(self.d, "wl")])
        self.assertEqual(r1.returncode, 0, r1.stderr)
        self.assertIn("3/3 done", r1.stderr)  # progress on stderr
        r2 = run(["run", spec, "--runner", "ray", "--jobs", "2", "--out", ra,
                  "--work", os.path.join(self.d, "wr")])
        self.assertEqual(r2.returncode, 0, r2.stderr)
        a, b = read_out(lo), read_out(ra)
        self.assertEqual(len(a), 3)
        self.assertEqual([x["index"] for x in a], [0, 1, 2])
        self.assertEqual([x["spec"] for x in a], SPEC)
        for x in a:
            self.assertIsNone(x["error"])
            self.assertIsInstance(x["outcome"], dict)
        self.assertGreater(a[0]["outcome"]["ball_distance_m"], 1.0)  # it really kicked
        self.assertTrue(a[1]["outcome"].get("request_error"))         # and really refused
        self.assertEqual([campaign.strip_wall_clock(x) for x in a],
                         [campaign.strip_wall_clock(x) for x in b])
        # and the wall-clock keys were really there (so the comparison left out something)
        self.assertIn("realtime_factor", a[0]["outcome"])

    def test_failed_trial_retried_and_reported(self):
        objs = [SPEC[0], dict(SPEC[0], motions_dir=os.path.join(self.d, "no-such-dir"))]
        spec = write_spec(self.d, objs)
        out = os.path.join(self.d, "out.jsonl")
        r = run(["run", spec, "--jobs", "2", "--out", out, "--work", os.path.join(self.d, "w")])
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("retrying 1 failed trial", r.stderr)
        a = read_out(out)
        self.assertEqual(len(a), 2)
        self.assertIsNone(a[0]["error"])
        self.assertEqual(a[0]["attempts"], 1)
        self.assertIsNone(a[1]["outcome"])
        self.assertEqual(a[1]["attempts"], 2)
        self.assertIn("bezkickd exited at start", a[1]["error"])

    def test_bad_spec_lines(self):
        out = os.path.join(self.d, "out.jsonl")
        for line, why in (('{"scenario": "kick", "bal": [0.1, 0.0]}', "not a nao_sim option"),
                          ('{"scenario": "kick", ', "not JSON"),
                          ('{"scenario": "kick", "json": "x.json"}', "set by the runner"),
                          ('{"scenario": "fly"}', "scenario must be"),
                          ('{"scenario": "kick", "ball": ["a", 1]}', "list must hold numbers")):
            spec = write_spec(self.d, [SPEC[0]], extra_lines=[line])
            r = run(["run", spec, "--out", out])
            self.assertEqual(r.returncode, 2, (line, r.stderr))
            self.assertIn("spec.jsonl:4", r.stderr)
            self.assertIn(why, r.stderr)
            self.assertFalse(os.path.exists(out))
        r = run(["run", os.path.join(self.d, "missing.jsonl"), "--out", out])
        self.assertEqual(r.returncode, 2)
        self.assertIn("No such file", r.stderr)
        r = run(["run", write_spec(self.d, [SPEC[0]]), "--out", "/nonexistent-dir/out.jsonl"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot write", r.stderr)

    def _interrupt(self, runner):
        tag = os.path.join(self.d, "w-int-" + runner)
        # Local trials run under tag/, Ray trials in a scratch dir named after it.
        key = "w-int-" + runner
        # Wall-clock trials (--realtime): each lasts its whole duration, so they are running
        # when the signal comes.
        objs = [dict(SPEC[2], realtime=True, duration=30, seed=s) for s in (1, 2)]
        spec = write_spec(self.d, objs, name="int-%s.jsonl" % runner)
        out = os.path.join(self.d, "int-%s.jsonl.out" % runner)
        p = subprocess.Popen([sys.executable, TOOL, "run", spec, "--runner", runner,
                              "--jobs", "2", "--out", out, "--work", tag],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             cwd=ROOT,
                             # SIGINT as at a terminal (a shell without job control starts
                             # background jobs with it ignored: no KeyboardInterrupt then)
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        t0 = time.monotonic()
        while time.monotonic() - t0 < 60 and not any("nao_sim" in x for x in leftovers(key)):
            time.sleep(0.2)
        self.assertTrue(any("nao_sim" in x for x in leftovers(key)), "no trial started")
        p.send_signal(signal.SIGINT)
        try:
            _, err = p.communicate(timeout=40)
        except subprocess.TimeoutExpired:
            p.kill()
            self.fail("campaign did not stop on SIGINT")
        self.assertEqual(p.returncode, 130, err)
        time.sleep(1.0)
        self.assertEqual(leftovers(key), [])
        self.assertFalse(os.path.exists(out))

    def test_interrupt_local(self):
        self._interrupt("local")

    def test_interrupt_ray(self):
        self._interrupt("ray")


if __name__ == "__main__":
    unittest.main(verbosity=2)
