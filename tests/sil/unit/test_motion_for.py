"""tools/exp_direction.motion_for ("kick": the file the firmware runs) asks the planner
(bezkick-motion region --motion kick, i.e. bk_kick_choose_motion_foot) instead of keeping a copy
of its band edges: the families it names exist, mirror between the feet, follow the bands the
docs name at directions far from any edge, and a missing tool is a clear error; experiments
count their trials per motion by it."""

import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import exp_direction  # noqa: E402

TOOL = os.path.join(ROOT, "build", "bin", "bezkick-motion")


@unittest.skipUnless(os.access(TOOL, os.X_OK), "build/bin/bezkick-motion not built")
class MotionForTest(unittest.TestCase):
    def test_every_direction_names_a_motion_file_and_mirrors(self):
        for deg in range(-90, 91, 3):
            right = exp_direction.motion_for("kick", deg, "right")
            # the left foot kicks the mirror image: same family at the mirrored direction
            self.assertEqual(exp_direction.motion_for("kick", -deg, "left"), right, "%s deg" % deg)
            if right is None:  # the other foot's direction: the left foot has a file for it
                self.assertTrue(-75 < deg < -30, deg)
                right = exp_direction.motion_for("kick", deg, "left")
            self.assertTrue(os.path.isfile(os.path.join(ROOT, "motions", right + ".json")), "%s deg: %s" % (deg, right))

    def test_bands_far_from_their_edges(self):
        self.assertEqual(exp_direction.motion_for("kick", 0, "right"), "kick_long")
        self.assertEqual(exp_direction.motion_for("kick", 0, None), "kick_long")
        self.assertEqual(exp_direction.motion_for("kick", 70, "right"), "kick_cross")  # inward
        self.assertEqual(exp_direction.motion_for("kick", -70, "left"), "kick_cross")
        self.assertEqual(exp_direction.motion_for("kick", -90, "right"), "kick_side")  # outward side
        self.assertEqual(exp_direction.motion_for("kick", 90, "left"), "kick_side")
        # outward 30-74.5 deg the other foot kicks (its inward kicks); the region says so
        self.assertIsNone(exp_direction.motion_for("kick", -45, "right"))
        self.assertEqual(exp_direction.motion_for("kick", -45, "left"), "kick_inside")
        self.assertEqual(exp_direction.motion_for("kick", -70, "left"), "kick_cross")
        r = exp_direction.region("kick", "right", -60)
        self.assertTrue(r["refused"])
        self.assertIn("the left foot kicks it (kick_cross)", r["reason"])
        # outward, inward kicks are never chosen (and the other way round)
        for deg in range(-90, -20, 5):
            self.assertNotIn(exp_direction.motion_for("kick", deg, "right"), ("kick_inside", "kick_cross"), deg)
        for deg in range(20, 91, 5):
            self.assertIn(exp_direction.motion_for("kick", deg, "right"), ("kick_inside", "kick_cross"), deg)

    def test_named_motion_passes_through(self):
        self.assertEqual(exp_direction.motion_for("kick_forward", -60, "right"), "kick_forward")

    def test_region_of_the_choice_names_it(self):
        r = exp_direction.region("kick", "right", 70)
        self.assertFalse(r["refused"])
        self.assertEqual(r["motion"], "kick_cross")

    def test_missing_tool_is_a_clear_error(self):
        with self.assertRaisesRegex(RuntimeError, "cannot run"):
            exp_direction.motion_for("kick", 0, "right", tool=os.path.join(ROOT, "build", "no-such-tool"))


if __name__ == "__main__":
    unittest.main()
