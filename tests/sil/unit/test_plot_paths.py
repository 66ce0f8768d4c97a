"""tools/plot_paths.py: which trials of a direction sweep become paths, and the figure."""
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools"))

import plot_paths  # noqa: E402


def trial(work, name, outcome, rows=None):
    with open(os.path.join(work, name + ".json"), "w") as f:
        json.dump(outcome, f)
    if rows is not None:
        with open(os.path.join(work, name + ".csv"), "w") as f:
            f.write("frame,ball_x,ball_y\n")
            for k, (x, y) in enumerate(rows):
                f.write("%d,%g,%g\n" % (k, x, y))


class PlotPaths(unittest.TestCase):
    def test_collect_and_plot(self):
        with tempfile.TemporaryDirectory() as work:
            done = {"request_state": "done", "ball_start_m": [0.17, -0.05], "fell": False}
            path = [(0.17 + 0.1 * k, -0.05 + 0.02 * k) for k in range(12)]
            trial(work, "dir_right_+00_0", done, path)
            trial(work, "dir_left_-45_1", dict(done, fell=True), path)
            trial(work, "dir_right_+90_0", {"request_state": "refused", "ball_start_m": [0.1, 0.0]}, path)
            trial(work, "dir_left_+30_0", done)               # no trace: not drawn
            trial(work, "fast_00", done, path)                # not a sweep trial: ignored
            trials, missing = plot_paths.collect(work)
            self.assertEqual([t["name"] for t in trials["right"]], ["dir_right_+00_0"])
            self.assertEqual([t["target_deg"] for t in trials["left"]], [-45.0])
            self.assertTrue(trials["left"][0]["fell"])
            self.assertEqual(missing, {"right": 1, "left": 1})
            xs = trials["right"][0]["xs"]
            self.assertAlmostEqual(xs[0], 0.17)
            self.assertAlmostEqual(xs[-1], path[-1][0])   # the landing point is the last row
            out = os.path.join(work, "p.png")
            self.assertEqual(plot_paths.plot_sweep_paths(work, out), 2)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_nothing_to_draw(self):
        with tempfile.TemporaryDirectory() as work:
            out = os.path.join(work, "p.png")
            self.assertEqual(plot_paths.plot_sweep_paths(work, out), 0)
            self.assertFalse(os.path.exists(out))
            self.assertEqual(plot_paths.main(["--work", work, "--out", out]), 1)


if __name__ == "__main__":
    unittest.main()
