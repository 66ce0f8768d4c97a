#!/usr/bin/python3
"""SIL checks of the robot path (make check-lola-sil): nao_sim as LoLA -> bezkick-lola -> LCM ->
bezkickd, the real programs in a private network namespace.

    tests/lola/lola_sil_check.py kick      one lockstep kick and one pendulum trial through the
                                           bridge: the robot stays up, the kick meets the short
                                           SIL test's bounds, every frame answered, no packet
                                           rejected, nothing silent
    tests/lola/lola_sil_check.py silence   real time: bezkickd is killed mid-kick; the bridge
                                           holds the pose for the documented time, then lowers
                                           the stiffness at the documented rate; no per-cycle
                                           position step above the limit, before or after

Exit 0 when every assertion holds, 1 with one line per failure, 2 when it could not run.
Files: build/lola/check/.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))

import lola_sil  # noqa: E402
import sil_run  # noqa: E402
import sil_stats  # noqa: E402

OUT = os.path.join(ROOT, "build", "lola", "check")
BIN = os.path.join(ROOT, "build", "bin")
SEED = 7
# The bridge's documented defaults (docs/robot.md "Safety"): 12 ms cycles.
SILENCE_CYCLES = 8
HOLD_CYCLES = 42
STIFFNESS_STEP = 0.5 * 0.012


def limits():
    p = subprocess.run([os.path.join(BIN, "bezkick-lola"), "--print-limits"], capture_output=True,
                       text=True, check=True)
    rows = list(csv.DictReader(p.stdout.splitlines()))
    return [float(r["max_step_rad_per_cycle"]) for r in rows]


def read_bridge_trace(path):
    with open(path) as f:
        rd = csv.reader(f)
        header = next(rd)
        rows = [[float(x) for x in r] for r in rd]
    return header, rows


def max_steps(rows, first_pos_col, lim):
    """Largest per-cycle step of each joint and the largest step / limit over all rows."""
    worst, ratio = [0.0] * 25, 0.0
    for a, b in zip(rows, rows[1:]):
        for j in range(25):
            d = abs(b[first_pos_col + j] - a[first_pos_col + j])
            worst[j] = max(worst[j], d)
            ratio = max(ratio, d / lim[j])
    return worst, ratio


def check_kick():
    fails = []
    spec = lola_sil.kick_spec("kick", SEED)
    pend = {"name": "pendulum", "scenario": "pendulum", "balance": True, "seed": SEED,
            "duration": 8.0, "timeout": 120.0}
    logs = os.path.join(OUT, "kick", "bridge")
    res = lola_sil.run([spec, pend], os.path.join(OUT, "kick"), "lola", [], log_dir=logs)
    lim = limits()
    for i, r in enumerate(res):
        if r["error"] or not r["outcome"]:
            fails.append("%s: %s" % (r["name"], r["error"]))
            continue
        o = r["outcome"]
        if o.get("transport") != "lola":
            fails.append("%s: outcome transport %r, not lola" % (r["name"], o.get("transport")))
        check = sil_stats.check_kick if r["name"] == "kick" else sil_stats.check_pendulum
        fails += ["%s: %s" % (r["name"], f) for f in check(o)]
        with open(os.path.join(logs, "bridge.%d.json" % i)) as f:
            b = json.load(f)
        if b["cycles"] != o["frames"]:
            fails.append("%s: bridge answered %d LoLA cycles, nao_sim ran %d" % (r["name"], b["cycles"], o["frames"]))
        if b["commands_received"] < b["frames_published"] - 1:
            fails.append("%s: %d frames published, only %d commands back" % (r["name"], b["frames_published"],
                                                                           b["commands_received"]))
        expect = o["frames"] * 12.0 / 20.0
        if abs(b["frames_published"] - expect) > 2:
            fails.append("%s: %d frames to the firmware, 50 Hz of %d cycles is %.0f" % (
                r["name"], b["frames_published"], o["frames"], expect))
        for k in ("malformed_packets", "parse_errors", "silences", "stalls"):
            if b[k] != 0:
                fails.append("%s: bridge %s = %d" % (r["name"], k, b[k]))
        _h, rows = read_bridge_trace(os.path.join(logs, "bridge.%d.csv" % i))
        _w, ratio = max_steps(rows, 3, lim)
        if ratio > 1.0 + 1e-4:
            fails.append("%s: a per-cycle step of %.3f x the limit" % (r["name"], ratio))
        # End to end: what nao_sim received over LoLA (the trace prints 6 digits).
        robot = robot_step_ratio(r["trace"], lim)
        if robot > 1.0 + 1e-3:
            fails.append("%s: nao_sim received a per-cycle step of %.4f x the limit" % (r["name"], robot))
        print("lola-sil: %s through the bridge: %s; %d cycles, %d frames, largest step %.2f of the limit, "
              "%d joint-cycles limited" % (r["name"], lola_sil.outcome_line(o), b["cycles"],
                                           b["frames_published"], ratio, b["limited_steps"]))
    return fails


# --------------------------------------------------------------------------- silence

def silence_inner(out):
    """Inside the namespace: the three programs in real time, bezkickd killed mid-kick."""
    d = tempfile.mkdtemp(prefix="bk-lola-")
    sock = os.path.join(d, "robocup")
    logs = {n: open(os.path.join(out, n + ".log"), "wb") for n in ("bezkickd", "bridge", "nao_sim")}
    procs = {}
    try:
        procs["bezkickd"] = subprocess.Popen([os.path.join(BIN, "bezkickd"), "--motions",
                                              os.path.join(ROOT, "motions")],
                                             stdout=logs["bezkickd"], stderr=subprocess.STDOUT)
        time.sleep(0.3)
        procs["bridge"] = subprocess.Popen([os.path.join(BIN, "bezkick-lola"), "--lola-socket", sock,
                                            "--wait-firmware", "10",
                                            "--trace", os.path.join(out, "bridge.csv"),
                                            "--stats-json", os.path.join(out, "bridge.json")],
                                           stdout=logs["bridge"], stderr=subprocess.STDOUT)
        spec = lola_sil.kick_spec("k", SEED)
        ball = spec["ball"]
        procs["nao_sim"] = subprocess.Popen(
            [os.path.join(BIN, "nao_sim"), "--scenario", "kick", "--motion", spec["motion"],
             "--realtime", "--transport", "lola",
             "--lola-socket", sock, "--seed", str(SEED), "--ball", "%.6f,%.6f" % tuple(ball),
             "--duration", "7", "--json", os.path.join(out, "nao_sim.json"),
             "--trace", os.path.join(out, "nao_sim.csv")],
            stdout=logs["nao_sim"], stderr=subprocess.STDOUT)
        # Wait for the kick: the bridge logs the firmware's state changes.
        t0 = time.monotonic()
        kicked = False
        while time.monotonic() - t0 < 20 and procs["nao_sim"].poll() is None:
            with open(os.path.join(out, "bridge.log")) as f:
                if "-> running" in f.read():
                    kicked = True
                    break
            time.sleep(0.01)
        if not kicked:
            return {"error": "the kick never started (see %s)" % out}
        time.sleep(1.0)  # 1 s into the 3 s kick
        procs["bezkickd"].send_signal(signal.SIGKILL)
        procs["bezkickd"].wait()
        killed_at = time.monotonic() - t0
        procs["nao_sim"].wait(timeout=60)
        procs["bridge"].send_signal(signal.SIGTERM)
        rc = procs["bridge"].wait(timeout=10)
        return {"error": None, "killed_after_kick_start_s": 1.0, "killed_at_s": killed_at,
                "bridge_rc": rc, "sim_rc": procs["nao_sim"].returncode}
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
        for f in logs.values():
            f.close()
        try:
            os.remove(sock)
        except OSError:
            pass
        os.rmdir(d)


def check_silence():
    out = os.path.join(OUT, "silence")
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        os.remove(os.path.join(out, f))
    p = subprocess.run([os.path.join(ROOT, "tools", "netns-run.sh"), "/usr/bin/python3",
                        os.path.abspath(__file__), "--silence-inner", out],
                       capture_output=True, text=True, timeout=120)
    try:
        info = json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        print(p.stdout + p.stderr)
        return None, ["silence run produced no result"]
    if info.get("error"):
        return None, [info["error"]]
    fails = []
    if info["bridge_rc"] != 0:
        fails.append("bridge exited %s" % info["bridge_rc"])
    header, rows = read_bridge_trace(os.path.join(out, "bridge.csv"))
    lim = limits()
    P, S = 3, 28  # first position and stiffness columns
    # The last cycle whose command sequence is new: the firmware's last answer.
    last_cmd = max(i for i in range(1, len(rows)) if rows[i][2] != rows[i - 1][2])
    states = [int(r[1]) for r in rows]
    hold = next((i for i in range(last_cmd, len(rows)) if states[i] == 2), None)
    lower = next((i for i in range(last_cmd, len(rows)) if states[i] == 3), None)
    if hold is None or lower is None:
        return info, fails + ["the bridge never went to HOLD and LOWER after the kill"]
    limp = next((i for i in range(lower, len(rows)) if max(rows[i][S:S + 25]) <= 0.0), None)
    # Figures.
    before, ratio_before = max_steps(rows[:last_cmd + 1], P, lim)
    after, ratio_after = max_steps(rows[last_cmd:], P, lim)
    settle = max(max(abs(rows[i][P + j] - rows[i - 1][P + j]) for j in range(25))
                 for i in range(hold + 1, len(rows)))
    st_steps = [max(abs(rows[i][S + j] - rows[i - 1][S + j]) for j in range(25)) for i in range(1, len(rows))]
    st_rise_after = max(rows[i][S + j] - rows[i - 1][S + j] for i in range(last_cmd + 1, len(rows))
                        for j in range(25))
    hold_stiff_change = max(abs(rows[i][S + j] - rows[hold][S + j]) for i in range(hold, lower)
                            for j in range(25))
    fig = {"last_command_cycle": last_cmd, "hold_cycle": hold, "lower_cycle": lower, "limp_cycle": limp,
           "silence_ms": (hold - last_cmd) * 12, "hold_ms": (lower - hold) * 12,
           "lower_ms": None if limp is None else (limp - lower + 1) * 12,
           "stiffness_at_hold": max(rows[hold][S:S + 25]),
           "max_step_ratio_kick": ratio_before, "max_step_ratio_after_kill": ratio_after,
           "max_step_rad_after_hold": settle, "max_stiffness_step": max(st_steps),
           "stiffness_rise_after_kill": st_rise_after, "cycles": len(rows)}
    with open(os.path.join(out, "nao_sim.json")) as f:
        sim = json.load(f)
    fig["robot_fell"] = sim.get("fell")
    fig["fall_time_s"] = sim.get("fall_time_s")
    # Assertions: the documented policy.
    if not (SILENCE_CYCLES <= hold - last_cmd <= SILENCE_CYCLES + 2):
        fails.append("HOLD %d cycles after the last command (documented: %d)" % (hold - last_cmd, SILENCE_CYCLES + 1))
    if lower - hold != HOLD_CYCLES:
        fails.append("LOWER %d cycles after HOLD (documented: %d)" % (lower - hold, HOLD_CYCLES))
    if hold_stiff_change > 1e-6:
        fails.append("stiffness changed by %.4f while holding" % hold_stiff_change)
    if settle > 1e-6:
        fails.append("a position moved by %.5f rad after HOLD" % settle)
    if max(st_steps) > STIFFNESS_STEP + 1e-6:
        fails.append("a stiffness step of %.4f per cycle (limit %.4f)" % (max(st_steps), STIFFNESS_STEP))
    if st_rise_after > 1e-6:
        fails.append("stiffness rose by %.4f after the kill" % st_rise_after)
    if limp is None:
        fails.append("stiffness never reached 0")
    elif abs((limp - lower + 1) - fig["stiffness_at_hold"] / STIFFNESS_STEP) > 2:
        fails.append("lowering took %d cycles, %.2f / %.4f per cycle is %.0f" % (
            limp - lower + 1, fig["stiffness_at_hold"], STIFFNESS_STEP, fig["stiffness_at_hold"] / STIFFNESS_STEP))
    for name, r in (("kick", ratio_before), ("after the kill", ratio_after)):
        if r > 1.0 + 1e-4:
            fails.append("largest per-cycle step %s: %.3f x the limit" % (name, r))
    # At the robot (real time: a late answer lets two commands' change land in one cycle, as on
    # LoLA; reported, asserted in the lockstep kick instead).
    fig["max_step_ratio_at_robot"] = robot_step_ratio(os.path.join(out, "nao_sim.csv"), lim)
    fig["kill_sim_time_s"] = last_cmd * 0.012
    return fig, fails


def robot_step_ratio(trace, lim):
    """Largest per-frame change of the commands nao_sim acted on / the bridge's step limit."""
    with open(trace) as f:
        rd = csv.DictReader(f)
        names = [c for c in rd.fieldnames if c.startswith("cmd_")]
        sim_rows = [[float(r[c]) for c in names] for r in rd]
    return max_steps(sim_rows, 0, lim)[1]


def main(argv):
    if len(argv) >= 3 and argv[1] == "--silence-inner":
        print(json.dumps(silence_inner(argv[2])))
        return 0
    if len(argv) != 2 or argv[1] not in ("kick", "silence"):
        print(__doc__)
        return 2
    sil_run.install_signal_handlers()
    os.makedirs(OUT, exist_ok=True)
    t0 = time.monotonic()
    try:
        if argv[1] == "kick":
            fails = check_kick()
        else:
            fig, fails = check_silence()
            if fig:
                print("lola-sil: silence: bezkickd killed 1 s into the kick; HOLD %d ms after the last "
                      "command, LOWER %d ms later, stiffness %.2f -> 0 in %s ms; largest step / limit: "
                      "kick %.3f, after the kill %.3f, at the robot %.3f; largest stiffness step %.4f/cycle; "
                      "killed at sim time %.2f s, robot fell: %s (at %s s)"
                      % (fig["silence_ms"], fig["hold_ms"], fig["stiffness_at_hold"], fig["lower_ms"],
                         fig["max_step_ratio_kick"], fig["max_step_ratio_after_kill"],
                         fig["max_step_ratio_at_robot"], fig["max_stiffness_step"], fig["kill_sim_time_s"], fig["robot_fell"],
                         fig["fall_time_s"]))
                with open(os.path.join(OUT, "silence.json"), "w") as f:
                    json.dump(fig, f, indent=1)
    except sil_run.SilError as e:
        print("lola-sil: could not run: %s" % e)
        return 2
    for f in fails:
        print("lola-sil: FAIL %s" % f)
    print("lola-sil %s: %s in %.1f s" % (argv[1], "FAILED" if fails else "passed", time.monotonic() - t0))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
