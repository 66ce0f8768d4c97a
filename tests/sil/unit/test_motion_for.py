"""tools/exp_direction.motion_for ("kick": the file the firmware runs) names the motion the
planner picks (bezkick-motion region --motion kick, i.e. bk_kick_choose_motion_foot) for
directions -90..+90 deg (3 deg steps and both sides of every band edge) and both feet; experiments count their
trials per motion by it."""

import os
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import exp_direction  # noqa: E402

TOOL = os.path.join(ROOT, "build", "bin", "bezkick-motion")


def planner_pick(foot, deg):
    out = subprocess.run([TOOL, "region", "--motion", "kick", "--foot", foot, "--direction", "%.3f" % deg,
                          "--motions", os.path.join(ROOT, "motions")], capture_output=True, text=True, cwd=ROOT)
    words = (out.stdout + out.stderr).split()
    return words[words.index("motion") + 1] if "motion" in words else None


@unittest.skipUnless(os.access(TOOL, os.X_OK), "build/bin/bezkick-motion not built")
class MotionForTest(unittest.TestCase):
    def test_every_direction_both_feet(self):
        edges = [16.5, 30.0, 42.5, 50.0, 64.0, 74.5]
        dirs = list(range(-90, 91, 3)) + [s * (e + d) for e in edges for s in (-1, 1) for d in (-0.1, 0.1)]
        for foot in ("right", "left"):
            for deg in dirs:
                want = planner_pick(foot, deg)
                if want is None:
                    continue  # a refused direction prints no motion
                self.assertEqual(exp_direction.motion_for("kick", deg, foot), want, "%s foot %s deg" % (foot, deg))

    def test_outward_bands(self):
        self.assertEqual(exp_direction.motion_for("kick", -70, "right"), "kick_wide")
        self.assertEqual(exp_direction.motion_for("kick", 70, "left"), "kick_wide")
        self.assertEqual(exp_direction.motion_for("kick", -50, "right"), "kick_diag")
        self.assertEqual(exp_direction.motion_for("kick", -85, "right"), "kick_side")
        self.assertEqual(exp_direction.motion_for("kick", -75, "right"), "kick_side")
        self.assertEqual(exp_direction.motion_for("kick", 75, "left"), "kick_side")
        self.assertEqual(exp_direction.motion_for("kick", -74, "right"), "kick_wide")


if __name__ == "__main__":
    unittest.main()
