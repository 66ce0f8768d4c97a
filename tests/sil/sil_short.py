#!/usr/bin/python3
"""The short SIL test in make check (target check-sil): the real bezkickd against the real
nao_sim in a private network namespace, one straight kick, one turned kick (left foot, -45 deg:
the direction the planner gives to the left foot's kick_inside since the right foot's outward toe
kicks touched the standing foot, issue 27; ball at the planner's kick position for that direction), one inward kick (right foot, +45 deg,
across the body: the firmware chooses kick_inside; ball perceived without noise) and one pendulum trial with balancing.

Asserts (tools/sil_stats.check_kick / check_pendulum, unit-tested to fail on each violation):
- kick: the robot stays up, the ball moves at least 1 m (the inward pass: 1.5 m; since issue 19
  it goes about 2.5 m, before 0.5 m), within 15 deg of the target;
- pendulum: the robot stays up.
Exit 0 when all hold, 1 with one line per failure otherwise, 2 when the trials could not run.
Files: build/sil/short/ (outcome JSON, trace CSV and logs of both trials).
"""

import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import exp_direction  # noqa: E402
import experiments  # noqa: E402
import sil_run  # noqa: E402
import sil_stats  # noqa: E402

SEED = 7
TURNED_DEG = -45.0
INWARD_DEG = 45.0
INWARD_MIN_DISTANCE_M = 1.5
TIME_BUDGET_S = 180.0


def main():
    sil_run.install_signal_handlers()
    ball = experiments.aim_ball(experiments.CONFIG["motion"], "right")
    specs = [{"name": "kick", "scenario": "kick", "motion": experiments.CONFIG["motion"],
              "foot": "right", "ball": ball, "target_angle_deg": 0.0, "balance": True,
              "seed": SEED, "timeout": 120.0},
             # Without perception noise too: at -45 deg the planner gives the kick to the left
             # foot (kick_inside; the right foot's request is refused naming it); this trial
             # checks the motion choice, the left foot and the kick itself, not the noise.
             {"name": "kick_turned", "scenario": "kick", "motion": experiments.CONFIG["motion"],
              "foot": "left", "target_angle_deg": TURNED_DEG, "balance": True, "seed": SEED,
              "timeout": 120.0, "sim_args": ["--no-noise"],
              "ball": tuple(exp_direction.region(experiments.CONFIG["motion"], "left",
                                                 TURNED_DEG)["kick_position"])},
             # Without perception noise: with noise about 1 in 4 balls leaves the inward
             # kick's region (25 mm back, 15 mm forward) and is refused with its reason
             # (docs/tuning.md "Inward kicks after issue 19"); this trial checks the motion
             # choice and the kick itself.
             {"name": "kick_inward", "scenario": "kick", "motion": experiments.CONFIG["motion"],
              "foot": "right", "target_angle_deg": INWARD_DEG, "balance": True, "seed": SEED,
              "timeout": 120.0, "sim_args": ["--no-noise"],
              "ball": tuple(exp_direction.region(experiments.CONFIG["motion"], "right",
                                                 INWARD_DEG)["kick_position"])},
             {"name": "pendulum", "scenario": "pendulum", "balance": True, "seed": SEED,
              "duration": experiments.CONFIG["pendulum_duration_s"], "timeout": 120.0}]
    t0 = time.monotonic()
    try:
        res = sil_run.run_batch(specs, os.path.join(ROOT, "build", "sil", "short"))
    except sil_run.SilError as e:
        print("sil_short: could not run: %s" % e)
        return 2
    wall = time.monotonic() - t0
    fails = []
    for r in res:
        if r["error"] or r["outcome"] is None:
            fails.append("%s: %s" % (r["name"], r["error"]))
            continue
        o = r["outcome"]
        if r["name"] == "kick_inward":
            checked = sil_stats.check_kick(o, min_distance_m=INWARD_MIN_DISTANCE_M)
        elif r["name"].startswith("kick"):
            checked = sil_stats.check_kick(o)
        else:
            checked = sil_stats.check_pendulum(o)
        for f in checked:
            fails.append("%s: %s" % (r["name"], f))
        if r["name"].startswith("kick"):
            dev = o.get("ball_direction_deg", float("nan"))
            print("sil_short: " + r["name"] + ": ball %.2f m, direction %.2f deg (target %.1f), fell %s, "
                  "max tilt %.1f deg" % (o.get("ball_distance_m", float("nan")), dev,
                                         o.get("target_direction_deg", float("nan")), o.get("fell"),
                                         o.get("max_torso_tilt_deg", float("nan"))))
        else:
            print("sil_short: pendulum (balancing on): fell %s, max tilt %.1f deg"
                  % (o.get("fell"), o.get("max_torso_tilt_deg", float("nan"))))
    if wall > TIME_BUDGET_S:
        fails.append("took %.0f s, budget %.0f s" % (wall, TIME_BUDGET_S))
    for f in fails:
        print("sil_short: FAIL %s" % f)
    print("sil_short: %s in %.1f s" % ("FAILED" if fails else "passed", wall))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
