#!/usr/bin/python3
"""Check that `bezkick-motion sample` output is continuous in position and velocity.

usage: check_continuity.py MOTION.json CSV...

For every CSV (with or without --velocity columns):
- t rises by a constant step, phases never go back, the last row is the motion's end, and the
  first row equals the last (a kick starts and ends in the reference pose);
- no position step is larger than 2.5 m/s * dt (no jumps).
With velocity columns (sampled finely, e.g. --dt 0.001) also:
- position steps agree with the trapezoid of the velocities (the velocity is the real
  derivative and the position has no jump anywhere, boundaries included);
- at every phase boundary t_b (from the motion's durations) the velocity extrapolated from
  the last two samples before t_b and from the first two after it agree within 1e-3 relative
  + 3e-4 m/s (a velocity jump, such as the inverted equation-6 ratio would give, fails).
Each CSV with velocity columns is also corrupted on purpose (a 1 mm position step, a 10 %
velocity change after a boundary): the check must reject both, or the script fails.
"""
import csv
import json
import sys

MAX_SPEED = 2.5  # m/s (rad/s): far above any Nao limb speed; a jump exceeds it at any dt


def load_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = [[float(x) for x in r] for r in rows[1:] if r]
    return header, data


def boundaries(motion_path):
    with open(motion_path, encoding="utf-8") as f:
        m = json.load(f)
    t, out = 0.0, []
    for ph in m["phases"][:-1]:
        t += ph["duration"]
        out.append(t)
    return out, t + m["phases"][-1]["duration"]


def check(header, data, bounds, total, name):
    errs = []
    n = len(header)
    if header[:2] != ["t", "phase"] or any(len(r) != n for r in data):
        return [f"{name}: bad header or ragged rows"]
    has_vel = any(h.endswith(("_vx", "_vroll")) for h in header)
    npos = 18
    pos = [r[2:2 + npos] for r in data]
    vel = [r[2 + npos:2 + 2 * npos] for r in data] if has_vel else None
    ts = [r[0] for r in data]
    if len(ts) < 3:
        return [f"{name}: too few rows"]
    dt = ts[1] - ts[0]
    for i in range(1, len(ts) - 1):
        if abs((ts[i] - ts[i - 1]) - dt) > 2e-6:
            errs.append(f"{name}: uneven time step at row {i}")
            break
    if abs(ts[-1] - total) > 1e-6:
        errs.append(f"{name}: last row at t={ts[-1]}, motion ends at {total}")
    if any(data[i][1] < data[i - 1][1] for i in range(1, len(data))):
        errs.append(f"{name}: phase index goes back")
    if max(abs(a - b) for a, b in zip(pos[0], pos[-1])) > 1e-6:
        errs.append(f"{name}: first row differs from the last (reference pose)")
    for i in range(1, len(pos)):
        h = ts[i] - ts[i - 1]
        step = max(abs(a - b) for a, b in zip(pos[i], pos[i - 1]))
        if step > MAX_SPEED * h + 1e-6:
            errs.append(f"{name}: position jump {step:.6f} between t={ts[i-1]:.4f} and {ts[i]:.4f}")
            break
    if not has_vel:
        return errs
    acc = max(max(abs(a - b) for a, b in zip(vel[i], vel[i - 1])) / (ts[i] - ts[i - 1])
              for i in range(1, len(vel)))
    for i in range(1, len(pos)):
        h = ts[i] - ts[i - 1]
        tol = 1e-6 + 0.25 * h * h * acc
        for k in range(npos):
            trap = 0.5 * (vel[i][k] + vel[i - 1][k]) * h
            if abs(pos[i][k] - pos[i - 1][k] - trap) > tol:
                errs.append(f"{name}: {header[2 + k]} step at t={ts[i]:.4f} disagrees with the "
                            f"velocity ({pos[i][k] - pos[i - 1][k]:.7f} vs {trap:.7f})")
                return errs
    for tb in bounds:
        i = next((j for j in range(len(ts)) if ts[j] >= tb - 1e-9), None)
        if i is None or i < 2 or i + 1 >= len(ts):
            errs.append(f"{name}: boundary t={tb} not inside the samples")
            continue
        # Samples i-2, i-1 lie before t_b; i, i+1 at or after it. A sample exactly at t_b
        # already belongs to the next phase.
        a, b, c, d = i - 2, i - 1, i, i + 1
        for k in range(npos):
            vl = vel[b][k] + (vel[b][k] - vel[a][k]) / (ts[b] - ts[a]) * (tb - ts[b])
            vr = vel[c][k] - (vel[d][k] - vel[c][k]) / (ts[d] - ts[c]) * (ts[c] - tb)
            # A linear extrapolation over one sample step is off by about the second difference
            # of the velocity (a short phase easing into rest, e.g. 0.15 s: 3.6e-4), and a float
            # phase duration may put the sample "at" t_b still in the phase before it.
            curv = (abs(vel[b][k] - 2.0 * vel[a][k] + vel[a - 1][k]) if a >= 1 else 0.0) + \
                (abs(vel[d + 1][k] - 2.0 * vel[d][k] + vel[c][k]) if d + 1 < len(vel) else 0.0)
            if abs(vl - vr) > 1e-3 * max(abs(vl), abs(vr)) + 3e-4 + 2.0 * curv:
                errs.append(f"{name}: velocity of {header[2 + k]} jumps at t={tb:.4f}: "
                            f"{vl:.6f} before, {vr:.6f} after")
    return errs


def selftest(header, data, bounds, total, name):
    """The check must reject a position step and a velocity jump planted in good data."""
    npos = 18
    bad = [list(r) for r in data]
    mid = len(bad) // 2
    for r in bad[mid:]:
        r[2 + 3] += 0.001  # 1 mm step in right_foot_pos_x from mid on
    if not check(header, bad, bounds, total, name):
        return [f"{name}: self-test: a planted 1 mm position step was not detected"]
    # Velocity jump: a 10 % larger velocity after the boundary where the motion is fastest,
    # positions re-integrated so only the velocity check can see it.
    best = None
    for tb in bounds:
        i0 = next(j for j in range(len(bad)) if bad[j][0] >= tb - 1e-9)
        for q in range(npos):
            v = abs(data[i0][2 + npos + q])
            if best is None or v > best[0]:
                best = (v, tb, i0, q)
    if best is None or best[0] < 0.01:
        return [f"{name}: self-test: no boundary with a moving limb to plant a jump at"]
    _, tb, i0, k = best
    bad = [list(r) for r in data]
    for j in range(i0, len(bad)):
        bad[j][2 + npos + k] *= 1.1
    for j in range(i0, len(bad)):
        h = bad[j][0] - bad[j - 1][0]
        bad[j][2 + k] = bad[j - 1][2 + k] + 0.5 * (bad[j][2 + npos + k] + bad[j - 1][2 + npos + k]) * h
    errs = [e for e in check(header, bad, bounds, total, name) if "jumps" in e]
    if not errs:
        return [f"{name}: self-test: a planted 10 % velocity jump at t={tb} was not detected"]
    return []


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    bounds, total = boundaries(argv[1])
    failed = False
    for path in argv[2:]:
        header, data = load_csv(path)
        errs = check(header, data, bounds, total, path)
        if not errs and any(h.endswith("_vx") for h in header):
            errs = selftest(header, data, bounds, total, path)
        for e in errs:
            print(e)
        failed = failed or bool(errs)
        if not errs:
            print(f"continuity: {path}: ok ({len(data)} rows, {len(bounds)} boundaries)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
