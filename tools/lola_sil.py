#!/usr/bin/python3
"""SIL through the robot path: nao_sim as a Nao V6's LoLA -> bezkick-lola -> LCM -> bezkickd,
beside the direct path (nao_sim <-> bezkickd over LCM).

    tools/lola_sil.py kick [--via lola|direct] [--seed N] [--between hold|interpolate]
                           [--firmware-rate HZ] [--realtime] [--out DIR]
    tools/lola_sil.py compare [--seeds 1-10] [--scenario kick|pendulum] [--balance on|off]
                              [--out DIR]

`kick` runs one kick and prints its outcome line; `compare` runs the same seeds over the direct
path and through the bridge (engine at 50 Hz with the commands held or interpolated between
LoLA cycles, and the engine at 83 Hz, a frame every LoLA cycle), prints a table of ball
distance, direction and torso tilt (mean, standard deviation over the seeds, and per seed) and
writes it to DIR/compare.md and DIR/compare.json. As a module: lola_spec() and run() for the
tests (tests/lola/).
"""

import argparse
import json
import math
import os
import shutil
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bk_version  # noqa: E402
import experiments  # noqa: E402
import sil_run  # noqa: E402
import sil_stats  # noqa: E402

ROOT = sil_run.ROOT
STACK = os.path.join(ROOT, "tools", "lola_stack.sh")
OUT_DIR = os.path.join(ROOT, "build", "lola")

# The variants `compare` runs: name -> (via, bezkick-lola options).
VARIANTS = [
    ("direct (LCM, 20 ms frames)", "direct", []),
    ("bridge, 50 Hz, hold, cycle stamps", "lola",
     ["--firmware-rate", "50", "--between", "hold", "--frame-stamps", "cycle"]),
    ("bridge, 50 Hz, interpolate, cycle stamps", "lola",
     ["--firmware-rate", "50", "--between", "interpolate", "--frame-stamps", "cycle"]),
    ("bridge, 50 Hz, interpolate, grid stamps (default)", "lola",
     ["--firmware-rate", "50", "--between", "interpolate", "--frame-stamps", "grid"]),
    ("bridge, 41.7 Hz (every 2nd cycle), interpolate", "lola",
     ["--firmware-rate", "41.6667", "--between", "interpolate"]),
    ("bridge, 83 Hz (every cycle)", "lola", ["--firmware-rate", "83.4"]),
]


def kick_spec(name, seed, realtime=False, balance=True):
    ball, _ = experiments.nominal_ball(experiments.CONFIG["motion"], "right")
    s = {"name": name, "scenario": "kick", "motion": experiments.CONFIG["motion"], "foot": "right",
         "ball": ball, "target_angle_deg": 0.0, "balance": balance, "seed": seed, "timeout": 120.0}
    if realtime:
        s["sim_args"] = ["--realtime"]
    return s


def socket_dir():
    # Short, private, unique: a Unix socket path has at most 107 bytes.
    return tempfile.mkdtemp(prefix="bk-lola-")


def run(specs, out_dir, via="lola", bridge_args=(), log_dir=None):
    """Run the specs over `via` (lola: through bezkick-lola; direct: over LCM); sil_run's
    results. log_dir gets the bridge's stats and trace per trial (bridge.N.json / .csv)."""
    if via == "direct":
        return sil_run.run_batch(specs, out_dir)
    d = socket_dir()
    sock = os.path.join(d, "robocup")
    try:
        lola = []
        for s in specs:
            s = dict(s)
            s["transport"] = "lola"
            s["sim_args"] = list(s.get("sim_args", [])) + ["--lola-socket", sock]
            lola.append(s)
        env_dir = log_dir or ""
        if env_dir:
            os.makedirs(env_dir, exist_ok=True)
            for f in os.listdir(env_dir):
                if f.startswith("bridge."):
                    os.remove(os.path.join(env_dir, f))
        cmd = ["/usr/bin/env", "LOLA_LOG_DIR=" + env_dir, STACK, sock] + list(bridge_args)
        return sil_run.run_batch(lola, out_dir, firmware_cmd=cmd)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def outcome_line(o):
    def num(k):
        v = o.get(k)
        return v if isinstance(v, (int, float)) else float("nan")
    ball = ("ball %.3f m at %.2f deg, " % (num("ball_distance_m"), num("ball_direction_deg"))
            if o.get("ball_distance_m") is not None else "")
    return ("%smax tilt %.2f deg, fell %s, %d frames"
            % (ball, num("max_torso_tilt_deg"), o.get("fell"), o.get("frames", 0)))


def _stats(v):
    v = [x for x in v if isinstance(x, (int, float)) and math.isfinite(x)]
    if not v:
        return float("nan"), float("nan")
    return statistics.mean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)


def pendulum_spec(name, seed, balance=True):
    return {"name": name, "scenario": "pendulum", "balance": balance, "seed": seed,
            "duration": experiments.CONFIG["pendulum_duration_s"], "timeout": 120.0}


def compare(seeds, out_dir, balance=True, scenario="kick"):
    rows = []
    for label, via, args in VARIANTS:
        tag = label.split(" (")[0].replace(", ", "_").replace(" ", "_")
        make = kick_spec if scenario == "kick" else pendulum_spec
        specs = [make("%s_s%d" % (scenario, s), s, balance=balance) for s in seeds]
        res = run(specs, os.path.join(out_dir, tag), via, args,
                  log_dir=os.path.join(out_dir, tag, "bridge") if via == "lola" else None)
        per = []
        for s, r in zip(seeds, res):
            o = r["outcome"] or {}
            per.append({"seed": s, "error": r["error"], "distance_m": o.get("ball_distance_m"),
                        "direction_deg": o.get("ball_direction_deg"),
                        "max_tilt_deg": o.get("max_torso_tilt_deg"), "fell": o.get("fell")})
        bridge = []
        if via == "lola":
            for i in range(len(seeds)):
                p = os.path.join(out_dir, tag, "bridge", "bridge.%d.json" % i)
                try:
                    with open(p) as f:
                        bridge.append(json.load(f))
                except (OSError, ValueError):
                    bridge.append(None)
        rows.append({"variant": label, "via": via, "bridge_args": args, "trials": per,
                     "bridge": bridge})
        print("%-30s done" % label, file=sys.stderr)
    lines = ["| variant | distance (m) | direction (deg) | max tilt (deg) | t vs direct: distance, "
             "direction, tilt | falls | limited steps |",
             "|---|---|---|---|---|---|---|"]

    def welch(key, r):
        a = [t[key] for t in rows[0]["trials"] if isinstance(t[key], (int, float))]
        b = [t[key] for t in r["trials"] if isinstance(t[key], (int, float))]
        if r is rows[0] or len(a) < 2 or len(b) < 2:
            return "-"
        se = math.sqrt(statistics.variance(a) / len(a) + statistics.variance(b) / len(b))
        return "%+.1f" % ((statistics.mean(b) - statistics.mean(a)) / se) if se > 0 else "-"
    for r in rows:
        d = _stats([t["distance_m"] for t in r["trials"]])
        a = _stats([t["direction_deg"] for t in r["trials"]])
        t = _stats([t["max_tilt_deg"] for t in r["trials"]])
        falls = sum(1 for x in r["trials"] if x["fell"] is not False)
        lim = "-" if r["via"] == "direct" else "%.1f" % statistics.mean(
            [b["limited_steps"] for b in r["bridge"] if b] or [float("nan")])
        tv = ", ".join(welch(k, r) for k in ("distance_m", "direction_deg", "max_tilt_deg"))
        lines.append("| %s | %.3f +/- %.3f | %.2f +/- %.2f | %.2f +/- %.2f | %s | %d/%d | %s |"
                     % (r["variant"], d[0], d[1], a[0], a[1], t[0], t[1], tv, falls, len(r["trials"]), lim))
    lines.append("")
    lines.append("mean +/- standard deviation over seeds %s; t: Welch's t of the difference to the "
                 "direct path (|t| > 2.1: a difference beyond the seed spread at about 5 %%)."
                 % ("%d-%d" % (seeds[0], seeds[-1]) if seeds == list(range(seeds[0], seeds[-1] + 1))
                    else ",".join(map(str, seeds))))
    lines.append("")
    lines.append("Per seed (distance m / direction deg / max tilt deg):")
    lines.append("")
    lines.append("| seed | " + " | ".join(r["variant"] for r in rows) + " |")
    lines.append("|---|" + "---|" * len(rows))
    for i, s in enumerate(seeds):
        cells = []
        for r in rows:
            t = r["trials"][i]
            if t["error"] or t["max_tilt_deg"] is None:
                cells.append("error")
            else:
                def f(v):
                    return "%.2f" % v if isinstance(v, (int, float)) else "-"
                cells.append("%s / %s / %s%s" % (f(t["distance_m"]), f(t["direction_deg"]), f(t["max_tilt_deg"]),
                                                 " (fell)" if t["fell"] else ""))
        lines.append("| %d | %s |" % (s, " | ".join(cells)))
    md = "\n".join(lines) + "\n"
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "compare.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out_dir, "compare.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(md)
    return rows


def parse_seeds(s):
    if "-" in s:
        a, b = s.split("-", 1)
        return list(range(int(a), int(b) + 1))
    return [int(x) for x in s.split(",")]


def main(argv=None):
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 done (kick: stayed up and on target), 1 kick missed, 2 usage or could not run')
    sub = ap.add_subparsers(dest="cmd", required=True)
    k = sub.add_parser("kick")
    k.add_argument("--via", default="lola", choices=["lola", "direct"])
    k.add_argument("--seed", type=int, default=1)
    k.add_argument("--between", default="hold", choices=["hold", "interpolate"])
    k.add_argument("--firmware-rate", type=float, default=50.0)
    k.add_argument("--realtime", action="store_true")
    k.add_argument("--out", default=os.path.join(OUT_DIR, "kick"))
    c = sub.add_parser("compare")
    c.add_argument("--seeds", default="1-10")
    c.add_argument("--out", default=os.path.join(OUT_DIR, "compare"))
    c.add_argument("--scenario", default="kick", choices=["kick", "pendulum"])
    c.add_argument("--balance", default="on", choices=["on", "off"],
                   help="COM and gyro balancing in the kick requests (default on)")
    a = ap.parse_args(argv)
    sil_run.install_signal_handlers()
    try:
        if a.cmd == "kick":
            args = ["--firmware-rate", "%g" % a.firmware_rate, "--between", a.between]
            r = run([kick_spec("kick", a.seed, a.realtime)], a.out, a.via, args,
                    log_dir=os.path.join(a.out, "bridge"))[0]
            if r["error"] or not r["outcome"]:
                print("lola_sil: %s" % r["error"], file=sys.stderr)
                return 2
            print(outcome_line(r["outcome"]))
            return 0 if not sil_stats.check_kick(r["outcome"]) else 1
        compare(parse_seeds(a.seeds), a.out, a.balance == "on", a.scenario)
    except sil_run.SilError as e:
        print("lola_sil: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
