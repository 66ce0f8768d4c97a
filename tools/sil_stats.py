#!/usr/bin/python3
"""Pure analysis for the SIL experiments (paper section 5): no processes, no files.

Everything here works on plain Python data (outcome dicts as nao_sim writes them with --json,
trace rows as dicts of floats) so it can be unit-tested on constructed data
(tests/sil/unit/test_sil_stats.py).

Definitions (also in docs/experiments.md):
- signed deviation: ball_direction_deg - target_direction_deg, wrapped to [-180, 180);
  positive = the ball went to the left of the target (counter-clockwise seen from above).
- deviation: |signed deviation|; the figure the paper reports (3.32 deg mean, 2.11 deg std).
- std: sample standard deviation (ddof = 1), as a 25-trial experiment reports it.
- KS test: scipy.stats.kstest of the sample against a normal distribution whose mean and std are
  the sample's own (what the paper describes). Because the parameters are estimated from the same
  sample, the plain KS p-value is conservative; the Lilliefors-corrected p-value (Monte Carlo,
  seeded) is reported beside it.
- time to compensate (pendulum): frames from the impact until the gyro error stays inside
  +/- band for the rest of the trial (see compensation_frames).
"""

import math

import numpy as np
from scipy import stats

# The paper's figures (Mueller, Laue, Roefer 2010, section 5).
PAPER = {
    "straight_deviation_mean_deg": 3.32,
    "straight_deviation_std_deg": 2.11,
    "straight_distance_mean_m": 5.43565,
    "straight_distance_std_m": 0.25103,
    "pendulum_falls_with_balance": 0,
    "pendulum_falls_without_balance": 10,
    "pendulum_trials_per_arm": 10,
    "pendulum_compensation_frames": 125,
    "pendulum_fall_frame_without_balance": 75,
    "frame_s": 0.02,
}

KS_ALPHA = 0.05

# A ball that moved less than this has no meaningful direction (nao_sim reports 0 deg when its
# line fit has no points), so such a trial counts under no_direction, not as a perfect kick.
MIN_DIRECTION_DISTANCE_M = 0.10


def wrap_deg(a):
    """Angle in degrees wrapped to [-180, 180)."""
    if not math.isfinite(a):
        raise ValueError("angle is not finite: %r" % (a,))
    return (a + 180.0) % 360.0 - 180.0


def signed_deviation_deg(outcome):
    """Ball direction minus target direction from one nao_sim outcome, wrapped, in degrees.
    ValueError when the ball moved less than MIN_DIRECTION_DISTANCE_M (no direction)."""
    d = outcome.get("ball_distance_m")
    if isinstance(d, (int, float)) and d < MIN_DIRECTION_DISTANCE_M:
        raise ValueError("ball moved only %.3f m: no direction" % d)
    for key in ("ball_direction_deg", "target_direction_deg"):
        if key not in outcome:
            raise KeyError("outcome lacks %s" % key)
        v = outcome[key]
        if v is None or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError("outcome %s is not a finite number: %r" % (key, v))
    return wrap_deg(float(outcome["ball_direction_deg"]) - float(outcome["target_direction_deg"]))


def summary(values):
    """n, mean, sample std (ddof 1), min, max of a list of finite numbers; None fields if empty."""
    x = np.asarray([float(v) for v in values], dtype=float)
    if x.size and not np.all(np.isfinite(x)):
        raise ValueError("summary of non-finite values")
    out = {"n": int(x.size), "mean": None, "std": None, "min": None, "max": None}
    if x.size >= 1:
        out["mean"] = float(np.mean(x))
        out["min"] = float(np.min(x))
        out["max"] = float(np.max(x))
    if x.size >= 2:
        out["std"] = float(np.std(x, ddof=1))
    return out


def within_one_sigma(values):
    """How many values lie within mean +/- std (the paper: 16 of 25)."""
    s = summary(values)
    if s["std"] is None:
        return None
    return int(sum(1 for v in values if abs(v - s["mean"]) <= s["std"]))


def lilliefors_p(values, n_sim=2000, seed=12345):
    """Monte Carlo p-value of the KS statistic when mean and std are estimated from the sample
    (Lilliefors). Seeded, so the report is reproducible."""
    x = np.asarray(values, dtype=float)
    n = x.size
    if n < 3 or np.std(x, ddof=1) == 0.0:
        return None
    d_obs = stats.kstest(x, "norm", args=(np.mean(x), np.std(x, ddof=1))).statistic
    rng = np.random.RandomState(seed)
    sims = rng.standard_normal((n_sim, n))
    m = sims.mean(axis=1, keepdims=True)
    s = sims.std(axis=1, ddof=1, keepdims=True)
    z = np.sort((sims - m) / s, axis=1)
    cdf = stats.norm.cdf(z)
    i = np.arange(1, n + 1)
    d = np.maximum(np.max(i / n - cdf, axis=1), np.max(cdf - (i - 1) / n, axis=1))
    return float((np.sum(d >= d_obs) + 1) / (n_sim + 1))


def ks_normal(values, alpha=KS_ALPHA):
    """Kolmogorov-Smirnov test of the sample against N(sample mean, sample std).

    Returns statistic D, the plain KS p-value, the Lilliefors p-value, the critical D at alpha
    for n (the tolerance band of a Fig. 4-right style plot), and normal = (p >= alpha), i.e.
    normality is NOT rejected. None fields when the test cannot be made (n < 3 or zero spread)."""
    x = np.asarray(values, dtype=float)
    out = {"tested": "kstest(x, norm(mean(x), std(x, ddof=1)))", "alpha": alpha, "n": int(x.size),
           "statistic": None, "p_value": None, "p_value_lilliefors": None, "critical_d": None,
           "normal": None}
    if x.size < 3 or np.std(x, ddof=1) == 0.0:
        return out
    r = stats.kstest(x, "norm", args=(float(np.mean(x)), float(np.std(x, ddof=1))))
    out["statistic"] = float(r.statistic)
    out["p_value"] = float(r.pvalue)
    out["p_value_lilliefors"] = lilliefors_p(x)
    out["critical_d"] = float(stats.kstwo.ppf(1.0 - alpha, x.size))
    out["normal"] = bool(r.pvalue >= alpha)
    return out


def kick_summary(outcomes):
    """Figures for one kick experiment from a list of nao_sim outcome dicts.

    Trials where the ball did not get a direction (it never moved) count as misses and are
    excluded from the deviation statistics but counted under no_direction."""
    signed, dist, falls, no_dir, rtf, tilt = [], [], 0, 0, [], []
    for o in outcomes:
        if o.get("fell"):
            falls += 1
        if isinstance(o.get("max_torso_tilt_deg"), (int, float)):
            tilt.append(float(o["max_torso_tilt_deg"]))
        if isinstance(o.get("realtime_factor"), (int, float)) and math.isfinite(o["realtime_factor"]):
            rtf.append(float(o["realtime_factor"]))
        d = o.get("ball_distance_m")
        if isinstance(d, (int, float)) and math.isfinite(d):
            dist.append(float(d))
        try:
            signed.append(signed_deviation_deg(o))
        except (KeyError, ValueError):
            no_dir += 1
    absdev = [abs(v) for v in signed]
    return {
        "trials": len(outcomes),
        "falls": falls,
        "no_direction": no_dir,
        "deviation_deg": summary(absdev),
        "signed_deviation_deg": summary(signed),
        "within_one_sigma": within_one_sigma(absdev),
        "ks": ks_normal(absdev),
        "ks_signed": ks_normal(signed),
        "distance_m": summary(dist),
        "max_torso_tilt_deg": summary(tilt),
        "realtime_factor": summary(rtf),
        "deviations_deg": absdev,
        "signed_deviations_deg": signed,
        "distances_m": dist,
    }


def compensation_frames(errors, band, impact_index=None):
    """Frames from the impact until |error| stays inside band to the end of the series.

    errors: gyro error per frame (rad/s); band: half-width (rad/s, > 0). impact_index: the frame
    of the hit if the sim reports it, else the first frame outside the band. Returns
    (frames, impact_index): frames = 0 when the error never leaves the band after the impact;
    None when it is still outside the band in the last frame (not compensated)."""
    if not (isinstance(band, (int, float)) and math.isfinite(band) and band > 0):
        raise ValueError("band must be a positive finite number: %r" % (band,))
    e = [float(v) for v in errors]
    if any(not math.isfinite(v) for v in e):
        raise ValueError("gyro error series contains non-finite values")
    if impact_index is None:
        outside = [i for i, v in enumerate(e) if abs(v) > band]
        if not outside:
            return 0, None
        impact_index = outside[0]
    if not (0 <= impact_index < len(e)):
        raise ValueError("impact index %r outside the series of %d frames" % (impact_index, len(e)))
    if abs(e[-1]) > band:
        return None, impact_index
    last_out = None
    for i in range(len(e) - 1, impact_index - 1, -1):
        if abs(e[i]) > band:
            last_out = i
            break
    if last_out is None:
        return 0, impact_index
    return last_out - impact_index + 1, impact_index


def pendulum_summary(trials):
    """trials: list of dicts with fell (bool), max_torso_tilt_deg, compensation_frames (int or
    None), fall_frame (frames from impact to the fall, or None)."""
    falls = sum(1 for t in trials if t.get("fell"))
    comp = [t["compensation_frames"] for t in trials
            if not t.get("fell") and isinstance(t.get("compensation_frames"), int)]
    not_comp = sum(1 for t in trials if not t.get("fell") and t.get("compensation_frames") is None)
    tilt = [float(t["max_torso_tilt_deg"]) for t in trials
            if isinstance(t.get("max_torso_tilt_deg"), (int, float))]
    ff = [t["fall_frame"] for t in trials if t.get("fell") and isinstance(t.get("fall_frame"), int)]
    return {
        "trials": len(trials),
        "falls": falls,
        "not_compensated": not_comp,
        "compensation_frames": summary(comp),
        "max_torso_tilt_deg": summary(tilt),
        "fall_frame": summary(ff),
    }


def check_kick(outcome, min_distance_m=1.0, max_deviation_deg=15.0):
    """The SIL test's kick assertion. Returns a list of failure messages (empty = pass)."""
    fails = []
    if outcome.get("fell") is not False:
        fails.append("robot fell (fell=%r, max tilt %r deg)" % (outcome.get("fell"),
                                                                 outcome.get("max_torso_tilt_deg")))
    d = outcome.get("ball_distance_m")
    if not (isinstance(d, (int, float)) and math.isfinite(d) and d >= min_distance_m):
        fails.append("ball moved %r m, need at least %.2f m" % (d, min_distance_m))
    try:
        dev = signed_deviation_deg(outcome)
        if abs(dev) > max_deviation_deg:
            fails.append("ball went %.2f deg off target, limit %.1f deg" % (dev, max_deviation_deg))
    except (KeyError, ValueError) as e:
        fails.append("no ball direction: %s" % e)
    return fails


def check_pendulum(outcome):
    """The SIL test's pendulum assertion (with balancing): the robot stays up."""
    if outcome.get("fell") is not False:
        return ["robot fell under the pendulum (fell=%r, max tilt %r deg)"
                % (outcome.get("fell"), outcome.get("max_torso_tilt_deg"))]
    return []


if __name__ == "__main__":
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    bk_version.library_main(__doc__, _os.path.basename(__file__))
