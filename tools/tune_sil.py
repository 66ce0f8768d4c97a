#!/usr/bin/python3
"""Quick SIL sweeps for tuning (docs/tuning.md): the same trials as tools/experiments.py
(same ball box, seeds, perception noise, real bezkickd over LCM in a private namespace), but
against any motion directory and with fewer trials, printing one summary line per arm.

  /usr/bin/python3 tools/tune_sil.py --motions motions --only straight,pendulum --trials 8
  /usr/bin/python3 tools/tune_sil.py --only pendulum --no-off --set gyro.kp=0.03
  /usr/bin/python3 tools/tune_sil.py --motions /tmp/m --sim-args "--no-noise"

--set KEY=VALUE overrides a balance key in every motion (copied into --work/motions first):
com.X / gyro.X set both axes (com_x and com_y, gyro_roll and gyro_pitch). The binaries are
copied to --work/bin, because a parallel `make` may be relinking build/bin. Nothing is written
outside --work (default build/tune/). docs/tuning.md records what was run with it."""
import argparse
import json
import os
import shlex
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import experiments as ex  # noqa: E402
import sil_run  # noqa: E402

ARMS = ("straight", "side", "mirrored", "pendulum")



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def specs_for(arm, n, sim_args, pendulum_off=True):
    c = ex.CONFIG
    motion, to = c["motion"], 120.0
    if arm in ("straight", "side", "mirrored"):
        # Balls over the planner's region for the arm's direction, as in make experiments.
        foot = "left" if arm == "mirrored" else "right"
        tgt = ex.SIDE_TARGET_DEG if arm == "side" else 0.0
        s, _ = ex.exp_direction.region_kick_specs(arm, n, c["seeds"][arm], foot, tgt, motion, to)
    else:
        s = ex.pendulum_specs(n, c["seeds"]["pendulum_balance_on"], True,
                              c["pendulum_duration_s"], to)
        if pendulum_off:
            s += ex.pendulum_specs(n, c["seeds"]["pendulum_balance_off"], False,
                                   c["pendulum_duration_s"], to)
    for x in s:
        x["sim_args"] = list(sim_args)
    return s


def override_motions(src, dst, sets):
    """Copy the motion files of src into dst with balance keys overridden."""
    os.makedirs(dst, exist_ok=True)
    for f in os.listdir(dst):
        if f.endswith(".json"):
            os.remove(os.path.join(dst, f))
    for f in sorted(os.listdir(src)):
        if not f.endswith(".json") or f.endswith(".schema.json"):
            continue
        with open(os.path.join(src, f)) as fh:
            m = json.load(fh)
        m.pop("$schema", None)
        bal = m.setdefault("balance", {})
        for kv in sets:
            key, val = kv.split("=", 1)
            parts = key.split(".")
            if parts[0] in ("com", "gyro") and len(parts) == 2:  # both axes at once
                names = ["com_x", "com_y"] if parts[0] == "com" else ["gyro_roll", "gyro_pitch"]
            else:
                names = [parts[0]]
            for n in names:
                if len(parts) == 2:
                    bal.setdefault(n, {})[parts[1]] = float(val)
                else:
                    bal[n] = int(val) if n == "com_preview_frames" else float(val)
        with open(os.path.join(dst, f), "w") as fh:
            json.dump(m, fh, indent=1)
    return dst


def fmt_stat(d, nd=2):
    if not d or d.get("n", 0) == 0 or d.get("mean") is None:
        return "-"
    return "%.*f+/-%.*f" % (nd, d["mean"], nd, d["std"] if d.get("std") is not None else 0.0)


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 done, 2 usage')
    ap.add_argument("--motions", default=os.path.join(sil_run.ROOT, "motions"))
    ap.add_argument("--only", default="straight,side,mirrored,pendulum")
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--work", default=os.path.join(sil_run.ROOT, "build", "tune"))
    ap.add_argument("--sim-args", default="", help="extra nao_sim options for every trial")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a balance key in every motion, e.g. gyro_pitch.kp=0.02 "
                         "or com_preview_frames=10 (the motions are copied into --work)")
    ap.add_argument("--no-off", action="store_true", help="pendulum: skip the arm without balancing")
    ap.add_argument("--verbose", action="store_true", help="one line per trial as well")
    a = ap.parse_args(argv)
    if a.set:
        a.motions = override_motions(a.motions, os.path.join(a.work, "motions"), a.set)
    # Private copies of the binaries: a parallel `make` elsewhere may be relinking build/bin.
    bindir = os.path.join(a.work, "bin")
    os.makedirs(bindir, exist_ok=True)
    for b in ("nao_sim", "bezkickd"):
        shutil.copy2(os.path.join(sil_run.ROOT, "build", "bin", b), os.path.join(bindir, b))
    sim_bin = os.path.join(bindir, "nao_sim")
    fw = sil_run.firmware_argv("lcm", firmware_bin=os.path.join(bindir, "bezkickd"),
                               motions_dir=os.path.abspath(a.motions))
    for arm in a.only.split(","):
        if arm not in ARMS:
            ap.error("unknown arm %s" % arm)
        specs = specs_for(arm, a.trials, shlex.split(a.sim_args), not a.no_off)
        rs = sil_run.run_batch(specs, os.path.join(a.work, arm), firmware_cmd=fw, sim_bin=sim_bin)
        bad = [r for r in rs if r["error"]]
        for r in bad:
            print("  %s: %s" % (r["name"], r["error"]))
        if arm == "pendulum":
            band, axis = ex.CONFIG["gyro_band_rad_s"], ex.CONFIG["gyro_axis"]
            for on in (True, False):
                sub = [r for r in rs if r["spec"]["balance"] == on]
                if not sub:
                    continue
                s, _ = ex.analyze_pendulum(sub, band, axis)
                print("pendulum %-3s falls %d/%d  max tilt %s deg  compensate %s frames "
                      "(not %d)" % ("on" if on else "off", s["falls"], len(sub),
                                   fmt_stat(s["max_torso_tilt_deg"]),
                                   fmt_stat(s["compensation_frames"], 1), s["not_compensated"]))
                if a.verbose:
                    for t in s["per_trial"]:
                        print("   %s tilt %.2f comp %s" % (t["name"], t["max_torso_tilt_deg"] or -1,
                                                         t["compensation_frames"]))
        else:
            s = ex.analyze_kick(rs)
            print("%-8s falls %d/%d  dev %s deg  signed %s  dist %s m  tilt %s  nodir %d" % (
                arm, s["falls"], len(rs), fmt_stat(s["deviation_deg"]),
                fmt_stat(s["signed_deviation_deg"]), fmt_stat(s["distance_m"]),
                fmt_stat(s["max_torso_tilt_deg"]), s["no_direction"]))
            if a.verbose:
                for t in s["per_trial"]:
                    print("   %s ball %.3f,%.3f dir %s dist %s fell %s" % (
                        t["name"], t["ball_true_m"][0], t["ball_true_m"][1],
                        None if t["ball_direction_deg"] is None else round(t["ball_direction_deg"], 2),
                        None if t["ball_distance_m"] is None else round(t["ball_distance_m"], 3),
                        t["fell"]))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
