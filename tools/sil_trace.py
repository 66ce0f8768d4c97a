#!/usr/bin/python3
"""Reading nao_sim's --trace CSV: find the columns the experiments need by name.

The trace has one row per 20 ms frame (issue 6): time, true and measured gyro, the balancing
offsets from the firmware's status, commanded and measured joint angles. Column names are looked
up through the candidate lists below, so one place adapts to the sim's naming."""

import math
import re

# Candidate names, first match wins (case-insensitive, exact).
COLUMNS = {
    "t": ["time_s", "t", "time", "sim_time", "sim_time_s"],
    "gyro_meas_x": ["gyro_meas_x", "gyro_measured_x", "gyro_x", "meas_gyro_x"],
    "gyro_meas_y": ["gyro_meas_y", "gyro_measured_y", "gyro_y", "meas_gyro_y"],
    "gyro_true_x": ["gyro_true_x", "true_gyro_x"],
    "gyro_true_y": ["gyro_true_y", "true_gyro_y"],
    "gyro_offset_roll": ["gyro_offset_roll", "gyro_offset_0", "gyro_offset_x", "status_gyro_offset_0"],
    "gyro_offset_pitch": ["gyro_offset_pitch", "gyro_offset_1", "gyro_offset_y", "status_gyro_offset_1"],
    "com_tilt_x": ["com_tilt_x", "com_tilt_0", "status_com_tilt_0"],
    "com_tilt_y": ["com_tilt_y", "com_tilt_1", "status_com_tilt_1"],
    "torso_tilt_deg": ["torso_tilt_deg", "tilt_deg"],
    "torso_pitch": ["torso_pitch", "torso_angle_y", "torso_angle_1", "true_torso_pitch"],
    "torso_roll": ["torso_roll", "torso_angle_x", "torso_angle_0", "true_torso_roll"],
    "phase": ["phase", "status_phase"],
    "state": ["state", "status_state"],
    "ball_x": ["ball_x", "ball_pos_x"],
    "ball_y": ["ball_y", "ball_pos_y"],
    "pendulum_contact": ["pendulum_contact", "pendulum_hit", "impact"],
}


def find(trace, name):
    """The column for a logical name, or None."""
    lower = {k.lower(): k for k in trace}
    for c in COLUMNS.get(name, [name]):
        if c.lower() in lower:
            return trace[lower[c.lower()]]
    return None


def joint(trace, kind, joint_name):
    """Commanded (kind 'cmd') or measured ('meas') angle column of a joint, e.g. LHipPitch."""
    pats = {"cmd": [r"(cmd|command|commanded|q_cmd)[_.]?%s$", r"%s[_.](cmd|command|commanded)$"],
            "meas": [r"(meas|measured|q_meas|q)[_.]?%s$", r"%s[_.](meas|measured)$"]}[kind]
    for p in pats:
        rx = re.compile(p % re.escape(joint_name), re.IGNORECASE)
        for k in trace:
            if rx.match(k):
                return trace[k]
    return None


def frames(trace):
    t = find(trace, "t")
    n = len(next(iter(trace.values()))) if trace else 0
    return n if t is None else len(t)


def first_index(values, pred):
    for i, v in enumerate(values):
        if not math.isnan(v) and pred(v):
            return i
    return None


if __name__ == "__main__":
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    bk_version.library_main(__doc__, _os.path.basename(__file__))
