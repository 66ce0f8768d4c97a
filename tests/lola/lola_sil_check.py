#!/usr/bin/python3
"""SIL checks of the robot path (make check-lola-sil): nao_sim as LoLA -> bezkick-lola -> LCM ->
bezkickd, the real programs in a private network namespace.

    tests/lola/lola_sil_check.py kick      one lockstep kick and one pendulum trial through the
                                           bridge: the robot stays up, the kick meets the short
                                           SIL test's bounds, every frame answered, no packet
                                           rejected, nothing silent
    tests/lola/lola_sil_check.py silence   real time, three cases: bezkickd killed while the
                                           robot is on one leg (1 s into the kick), killed while
                                           it stands (2 s after the start), and the bus lost (multicast route removed)
                                           1 s into the kick; the bridge holds the pose for the
                                           documented time, sits down at 0.5 rad/s, only then
                                           lowers the stiffness; the robot ends in a crouch, torso
                                           tilt under 30 deg, not fallen
    tests/lola/lola_sil_check.py busy      a second nao_sim on a --lola-socket path another one
                                           serves: a clear error, non-zero exit, the first
                                           undisturbed

Exit 0 when every assertion holds, 1 with one line per failure, 2 when it could not run.
Files: build/lola/check/.
"""

import csv
import json
import os
import shutil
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
CROUCH_STIFFNESS = 0.1  # --crouch-stiffness default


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

# The sit-down cases: what breaks, and when (docs/robot.md "Sit down, then go soft").
SILENCE_CASES = {
    # bezkickd killed 1 s into the kick: the robot is on its left leg (kick phases 0.6 s shift,
    # 0.4 s lift, 0.4 s strike out ...).
    "one_leg": {"scenario": "kick", "after": "-> running", "delay": 1.0, "how": "kill"},
    # bezkickd killed while the robot stands on both feet (no kick), 2 s after the start.
    "standing": {"scenario": "stand", "after": "connected to LoLA", "delay": 2.0, "how": "kill"},
    # The bus breaks 1 s into the kick: the multicast route is removed inside the namespace,
    # bezkickd keeps running but hears nothing.
    "bus_lost": {"scenario": "kick", "after": "-> running", "delay": 1.0, "how": "route"},
}
SIM_SECONDS = 12.0


def silence_inner(out, case):
    """Inside the namespace: the three programs in real time, the firmware lost as `case` says."""
    c = SILENCE_CASES[case]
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
            [os.path.join(BIN, "nao_sim"), "--scenario", c["scenario"]] +
            (["--motion", spec["motion"]] if c["scenario"] == "kick" else []) +
            ["--realtime", "--transport", "lola",
             "--lola-socket", sock, "--seed", str(SEED), "--ball", "%.6f,%.6f" % tuple(ball),
             "--duration", str(SIM_SECONDS), "--json", os.path.join(out, "nao_sim.json"),
             "--trace", os.path.join(out, "nao_sim.csv")],
            stdout=logs["nao_sim"], stderr=subprocess.STDOUT)
        # Wait for the moment: the bridge logs the firmware's answers and state changes.
        t0 = time.monotonic()
        seen = False
        while time.monotonic() - t0 < 20 and procs["nao_sim"].poll() is None:
            with open(os.path.join(out, "bridge.log")) as f:
                if c["after"] in f.read():
                    seen = True
                    break
            time.sleep(0.01)
        if not seen:
            return {"error": "%s: '%s' never logged (see %s)" % (case, c["after"], out)}
        time.sleep(c["delay"])
        if c["how"] == "kill":
            procs["bezkickd"].send_signal(signal.SIGKILL)
            procs["bezkickd"].wait()
        else:
            subprocess.run(["ip", "route", "del", "224.0.0.0/4", "dev", "lo"], check=True)
        procs["nao_sim"].wait(timeout=60)
        procs["bridge"].send_signal(signal.SIGTERM)
        rc = procs["bridge"].wait(timeout=10)
        return {"error": None, "bridge_rc": rc, "sim_rc": procs["nao_sim"].returncode}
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


def check_silence_case(case):
    out = os.path.join(OUT, "silence", case)
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        os.remove(os.path.join(out, f))
    p = subprocess.run([os.path.join(ROOT, "tools", "netns-run.sh"), "/usr/bin/python3",
                        os.path.abspath(__file__), "--silence-inner", out, case],
                       capture_output=True, text=True, timeout=120)
    try:
        info = json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        print(p.stdout + p.stderr)
        return None, ["%s: run produced no result" % case]
    if info.get("error"):
        return None, [info["error"]]
    fails = []
    if info["bridge_rc"] != 0:
        fails.append("bridge exited %s" % info["bridge_rc"])
    _header, rows = read_bridge_trace(os.path.join(out, "bridge.csv"))
    lim = limits()
    P, S = 3, 28  # first position and stiffness columns
    # The last cycle whose command sequence is new: the firmware's last answer.
    last_cmd = max(i for i in range(1, len(rows)) if rows[i][2] != rows[i - 1][2])
    states = [int(r[1]) for r in rows]
    first = lambda st, frm: next((i for i in range(frm, len(rows)) if states[i] == st), None)  # noqa: E731
    hold = first(2, last_cmd)
    crouch = first(4, last_cmd)
    lower = first(3, last_cmd)
    if hold is None or crouch is None or lower is None:
        return None, ["%s: the bridge never went HOLD -> CROUCH -> LOWER after the loss" % case]
    limp = next((i for i in range(lower, len(rows)) if max(rows[i][S:S + 25]) <= CROUCH_STIFFNESS + 1e-6), None)
    _b, ratio_before = max_steps(rows[:last_cmd + 1], P, lim)
    _a, ratio_after = max_steps(rows[last_cmd:], P, lim)
    moved_in_hold = max(max(abs(rows[i][P + j] - rows[hold][P + j]) for j in range(25)) for i in range(hold, crouch))
    moved_in_lower = max(max(abs(rows[i][P + j] - rows[lower][P + j]) for j in range(25))
                         for i in range(lower, len(rows)))
    stiff_change_before_lower = max(abs(rows[i][S + j] - rows[hold][S + j]) for i in range(hold, lower)
                                    for j in range(25))
    st_steps = [max(abs(rows[i][S + j] - rows[i - 1][S + j]) for j in range(25)) for i in range(1, len(rows))]
    st_rise_after = max(rows[i][S + j] - rows[i - 1][S + j] for i in range(last_cmd + 1, len(rows))
                        for j in range(25))
    # The crouch's joint speed: largest step over the time it covers (12 ms a LoLA cycle; a
    # late answer covers several - the trace's cycle column, LoLA's clock, jumps - and the
    # crouch, timed by that clock, moves that many cycles' worth: on a loaded machine a
    # per-row speed read 1.0 rad/s for the documented 0.5).
    crouch_speed = max(max(abs(rows[i][P + j] - rows[i - 1][P + j]) for j in range(25))
                       / (max(1.0, rows[i][0] - rows[i - 1][0]) * 0.012)
                       for i in range(crouch + 1, lower + 1))
    with open(os.path.join(out, "nao_sim.json")) as f:
        sim = json.load(f)
    with open(os.path.join(out, "nao_sim.csv")) as f:
        sim_rows = list(csv.DictReader(f))
    t_loss = last_cmd * 0.012
    after = [r for r in sim_rows if float(r["time_s"]) >= t_loss]
    tilt_after = max(float(r["torso_tilt_deg"]) for r in after)
    z_before = float(sim_rows[0]["torso_z"])
    z_end = float(sim_rows[-1]["torso_z"])
    knee_end = 0.5 * (float(sim_rows[-1]["meas_LKneePitch"]) + float(sim_rows[-1]["meas_RKneePitch"]))
    fig = {"case": case, "loss_sim_time_s": t_loss,
           "silence_ms": (hold - last_cmd) * 12, "hold_ms": (crouch - hold) * 12,
           "crouch_ms": (lower - crouch) * 12, "time_to_crouch_ms": (lower - last_cmd) * 12,
           "lower_ms": None if limp is None else (limp - lower + 1) * 12,
           "stiffness_at_hold": max(rows[hold][S:S + 25]), "crouch_speed_rad_s": crouch_speed,
           "max_tilt_after_loss_deg": tilt_after, "final_tilt_deg": float(sim_rows[-1]["torso_tilt_deg"]),
           "torso_z_start_m": z_before, "torso_z_end_m": z_end, "knee_end_rad": knee_end,
           "robot_fell": sim.get("fell"), "fall_time_s": sim.get("fall_time_s"),
           "max_step_ratio_before": ratio_before, "max_step_ratio_after_loss": ratio_after,
           "max_stiffness_step": max(st_steps)}
    # The documented policy.
    if not (SILENCE_CYCLES <= hold - last_cmd <= SILENCE_CYCLES + 2):
        fails.append("HOLD %d cycles after the last command (documented: %d)" % (hold - last_cmd, SILENCE_CYCLES + 1))
    if crouch - hold != HOLD_CYCLES:
        fails.append("CROUCH %d cycles after HOLD (documented: %d)" % (crouch - hold, HOLD_CYCLES))
    if moved_in_hold > 1e-6:
        fails.append("a position moved by %.5f rad while holding" % moved_in_hold)
    if moved_in_lower > 1e-6:
        fails.append("a position moved by %.5f rad while lowering the stiffness" % moved_in_lower)
    if stiff_change_before_lower > 1e-6:
        fails.append("stiffness changed by %.4f before the crouch was reached" % stiff_change_before_lower)
    if crouch_speed > 0.5 + 1e-3:
        fails.append("the crouch moved a joint at %.3f rad/s (documented 0.5)" % crouch_speed)
    if max(st_steps) > STIFFNESS_STEP + 2e-5:  # the trace prints stiffness with 5 digits
        fails.append("a stiffness step of %.4f per cycle (limit %.4f)" % (max(st_steps), STIFFNESS_STEP))
    if st_rise_after > 1e-6:
        fails.append("stiffness rose by %.4f after the loss" % st_rise_after)
    if limp is None:
        fails.append("stiffness never came down to %.2f" % CROUCH_STIFFNESS)
    for name, r in (("before", ratio_before), ("after the loss", ratio_after)):
        if r > 1.0 + 1e-4:
            fails.append("largest per-cycle step %s: %.3f x the limit" % (name, r))
    # At the robot: down in a crouch, upright, not fallen.
    if sim.get("fell"):
        fails.append("the robot fell at %s s" % sim.get("fall_time_s"))
    if tilt_after >= 30.0:
        fails.append("torso tilt reached %.1f deg after the loss (limit 30)" % tilt_after)
    if knee_end < 1.6:
        fails.append("knees at %.2f rad at the end: not in a crouch" % knee_end)
    if z_end > z_before - 0.05:
        fails.append("torso at %.3f m at the end (%.3f m standing): not down" % (z_end, z_before))
    if case == "bus_lost":
        with open(os.path.join(out, "bridge.log")) as f:
            if "firmware bus is down" not in f.read():
                fails.append("the bridge did not say the bus is down")
    return fig, ["%s: %s" % (case, f) for f in fails]


def check_silence():
    figs, fails = [], []
    for case in SILENCE_CASES:
        fig, f = check_silence_case(case)
        fails += f
        if fig:
            figs.append(fig)
            print("lola-sil: silence %-8s: firmware lost at sim %.2f s; HOLD %d ms after the last command, "
                  "held %d ms, crouch %d ms (down %d ms after the loss, %.2f rad/s), stiffness %.2f -> 0.1 in %s ms; "
                  "max tilt %.1f deg, final %.1f deg, torso %.3f -> %.3f m, knees %.2f rad, fell: %s"
                  % (case, fig["loss_sim_time_s"], fig["silence_ms"], fig["hold_ms"], fig["crouch_ms"],
                     fig["time_to_crouch_ms"], fig["crouch_speed_rad_s"], fig["stiffness_at_hold"], fig["lower_ms"],
                     fig["max_tilt_after_loss_deg"], fig["final_tilt_deg"], fig["torso_z_start_m"],
                     fig["torso_z_end_m"], fig["knee_end_rad"], fig["robot_fell"]))
    with open(os.path.join(OUT, "silence.json"), "w") as f:
        json.dump(figs, f, indent=1)
    return fails


def busy_inner():
    """Inside the namespace: a second nao_sim on a served --lola-socket path must refuse it."""
    d = tempfile.mkdtemp(prefix="bk-lola-")
    sock = os.path.join(d, "robocup")
    first = subprocess.Popen([os.path.join(BIN, "nao_sim"), "--scenario", "stand", "--realtime", "--transport",
                              "lola", "--lola-socket", sock, "--duration", "4", "--json", os.devnull],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            if os.path.exists(sock):
                break
            time.sleep(0.01)
        p = subprocess.run([os.path.join(BIN, "nao_sim"), "--scenario", "stand", "--realtime", "--transport", "lola",
                            "--lola-socket", sock, "--duration", "1", "--json", os.devnull],
                           capture_output=True, text=True, timeout=30)
        alive = first.poll() is None
        return {"rc": p.returncode, "stderr": p.stderr.strip(), "first_alive": alive,
                "socket_kept": os.path.exists(sock)}
    finally:
        first.kill()
        first.wait()
        shutil.rmtree(d, ignore_errors=True)


def check_busy():
    p = subprocess.run([os.path.join(ROOT, "tools", "netns-run.sh"), "/usr/bin/python3",
                        os.path.abspath(__file__), "--busy-inner"], capture_output=True, text=True, timeout=60)
    try:
        r = json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return ["busy: no result: " + p.stdout + p.stderr]
    fails = []
    if r["rc"] == 0:
        fails.append("busy: a second nao_sim on a served socket exited 0")
    if "busy" not in r["stderr"]:
        fails.append("busy: no clear message (%r)" % r["stderr"])
    if not r["first_alive"] or not r["socket_kept"]:
        fails.append("busy: the second nao_sim disturbed the first (alive %s, socket %s)" % (r["first_alive"],
                                                                                        r["socket_kept"]))
    print("lola-sil: busy --lola-socket: second nao_sim exit %d: %s" % (r["rc"], r["stderr"]))
    return fails


def robot_step_ratio(trace, lim):
    """Largest per-frame change of the commands nao_sim acted on / the bridge's step limit."""
    with open(trace) as f:
        rd = csv.DictReader(f)
        names = [c for c in rd.fieldnames if c.startswith("cmd_")]
        sim_rows = [[float(r[c]) for c in names] for r in rd]
    return max_steps(sim_rows, 0, lim)[1]


def main(argv):
    if len(argv) == 2 and argv[1] == "--busy-inner":
        print(json.dumps(busy_inner()))
        return 0
    if len(argv) >= 4 and argv[1] == "--silence-inner":
        print(json.dumps(silence_inner(argv[2], argv[3])))
        return 0
    if len(argv) != 2 or argv[1] not in ("kick", "silence", "busy"):
        print(__doc__)
        return 2
    sil_run.install_signal_handlers()
    os.makedirs(OUT, exist_ok=True)
    t0 = time.monotonic()
    try:
        if argv[1] == "kick":
            fails = check_kick()
        elif argv[1] == "busy":
            fails = check_busy()
        else:
            fails = check_silence()
    except sil_run.SilError as e:
        print("lola-sil: could not run: %s" % e)
        return 2
    for f in fails:
        print("lola-sil: FAIL %s" % f)
    print("lola-sil %s: %s in %.1f s" % (argv[1], "FAILED" if fails else "passed", time.monotonic() - t0))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
