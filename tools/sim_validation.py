#!/usr/bin/python3
"""The simulator's validation table for make experiments (issue 10): nao_sim's physics against
its sources, and the paper's two real-robot experiments as the sim reproduces them.

Rows: drop test (rebound coefficient vs the ITF rule), roll test (stopping distance vs the
sourced deceleration), servo stall torque and free speed (vs the motor data), contact
convergence (straight kicks with the contact sub-step halved), the pendulum without and with
balancing (falls, frames from the hit to the fall beside the paper's 75) and the straight
kick's distance beside the paper's 5.44 +/- 0.25 m.

experiments.py calls run() for the "validation" experiment and rows() / markdown() when it
writes the results; the physics figures come from build/sim/sim_validate (JSON), the kicks
from sil_run like every other experiment.
"""

import json
import os
import subprocess

import sil_stats

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALIDATE_BIN = os.path.join(ROOT, "build", "sim", "sim_validate")

# Convergence: the first N straight-kick positions, run with the default physics and with the
# contact sub-step halved (twice the sub-steps) and with the base step halved.
CONVERGENCE_TRIALS = 5
# Sensitivity: the paper's pendulum trials again with a heavier bob (the paper's is 0.5 kg).
STRONG_BOB_KG = 1.0
CONVERGENCE_VARIANTS = (("default", []), ("half_substep", ["--substeps", "8", "--swing-substeps", "4"]),
                        ("half_step", ["--timestep", "0.001"]))


def physics(validate_bin=VALIDATE_BIN):
    """Drop, roll and servo figures from sim_validate (a dict; see tests/sim/sim_validate.cpp)."""
    out = subprocess.run([validate_bin], cwd=ROOT, check=True, stdout=subprocess.PIPE,
                         timeout=300).stdout
    return json.loads(out.decode())


def convergence_specs(kick_specs):
    """Trial specs for the convergence runs from the straight experiment's first kick specs."""
    specs = []
    for tag, args in CONVERGENCE_VARIANTS:
        for s in kick_specs[:CONVERGENCE_TRIALS]:
            t = dict(s)
            t["name"] = "conv_%s_%s" % (tag, s["name"])
            t["sim_args"] = list(s.get("sim_args", [])) + args
            specs.append(t)
    return specs


def analyze_convergence(results):
    """Per variant: the ball distances and speeds; relative change of the mean against the
    default physics."""
    by = {}
    for r in results:
        tag = r["name"].split("_straight")[0][len("conv_"):]
        o = r["outcome"] or {}
        by.setdefault(tag, []).append({"name": r["name"], "error": r["error"],
                                       "distance_m": o.get("ball_distance_m"),
                                       "speed_max_m_s": o.get("ball_speed_max_m_s")})
    out = {"trials": max([len(v) for v in by.values()] or [0]), "variants": {}}
    for tag, _args in CONVERGENCE_VARIANTS:
        rows = by.get(tag, [])
        d = [x["distance_m"] for x in rows if x["error"] is None and isinstance(x["distance_m"], (int, float))]
        v = [x["speed_max_m_s"] for x in rows if x["error"] is None and isinstance(x["speed_max_m_s"], (int, float))]
        out["variants"][tag] = {"distance_m": sil_stats.summary(d), "speed_max_m_s": sil_stats.summary(v),
                                "per_trial": rows}
    base = out["variants"].get("default", {}).get("distance_m", {}).get("mean")
    for tag, var in out["variants"].items():
        m = var["distance_m"]["mean"]
        var["distance_change_rel"] = None if (base in (None, 0) or m is None) else (m - base) / base
    return out


def _f(v, nd=2):
    return "-" if v is None else "%.*f" % (nd, v)


def rows(res):
    """Validation rows: label, source / paper, sim, criterion, met (True/False/None)."""
    out = []
    val = res.get("validation") or {}
    ph = val.get("physics")

    def row(key, label, source, sim, criterion, met):
        out.append({"key": key, "label": label, "source": source, "sim": sim,
                    "criterion": criterion, "met": met})

    if ph:
        d = ph["drop"]
        row("validation.physics.drop.e", "drop test: rebound coefficient at %.1f m/s" % d["impact_m_s"],
            "0.745 (ITF rebound rule 0.73-0.76)",
            "%.3f (half sub-step %.3f, contact %.1f ms)" % (d["e"], d["e_half_substep"], d["contact_ms"]),
            "+/- 0.05", abs(d["e"] - d["e_source"]) <= d["e_tolerance"])
        r = ph["roll"]
        row("validation.physics.roll.distance_m", "roll test: ball at 2 m/s stops after (m)",
            "10.0 (0.2 m/s^2, B-Human 2009)",
            "%.2f (%.3f m/s^2)" % (r["distance_m"], r["decel_m_s2"]), "+/- 5 %",
            abs(r["distance_m"] - r["distance_model_m"]) <= r["tolerance_rel"] * r["distance_model_m"])
        for s in ph["servo"]:
            held = s["moved_at_0_9_rad"] < 0.1 and s["moved_at_1_1_rad"] > 0.3 and \
                s["actuator_max_nm"] <= s["available_nm"] * (1 + 1e-9)
            row("validation.physics.servo.%s.stall" % s["joint"],
                "servo %s: torque it holds (Nm)" % s["joint"],
                "%.2f (%.2f stall x %.2f efficiency)" % (s["available_nm"], s["stall_nm"], s["efficiency"]),
                "holds 0.9x, gives way at 1.1x; max %.2f" % s["actuator_max_nm"], "<= modelled", held)
            row("validation.physics.servo.%s.speed" % s["joint"],
                "servo %s: free speed / at half load (rad/s)" % s["joint"],
                "%.2f / %.2f (no-load line)" % (s["no_load_rad_s"], s["no_load_rad_s"] / 2),
                "%.2f / %.2f" % (s["free_peak_rad_s"], s["half_load_peak_rad_s"]), "<= modelled",
                s["free_peak_rad_s"] <= s["no_load_rad_s"] * 1.001 and
                s["half_load_peak_rad_s"] <= 0.5 * s["no_load_rad_s"] * 1.02)
    cv = val.get("convergence")
    if cv:
        for tag, label in (("half_substep", "contact sub-step halved"), ("half_step", "physics step halved")):
            var = cv["variants"].get(tag)
            if not var:
                continue
            ch = var["distance_change_rel"]
            base = cv["variants"]["default"]["distance_m"]["mean"]
            row("validation.convergence.%s.distance_change_rel" % tag,
                "convergence: straight kick distance, %s (%d kicks)" % (label, cv["trials"]), "-",
                "%s m -> %s m (%s)" % (_f(base), _f(var["distance_m"]["mean"]),
                                       "-" if ch is None else "%+.1f %%" % (100 * ch)),
                "< 5 %", None if ch is None else abs(ch) < 0.05)
    pe = res.get("pendulum")
    if pe:
        off, on = pe["without_balance"], pe["with_balance"]
        row("validation.pendulum.without_balance.falls", "pendulum from behind, without balancing: falls",
            "10/10 (paper)", "%d/%d" % (off["falls"], off["trials"]), ">= 8/10", off["falls"] >= 8)
        ff = off["fall_frame"]
        row("validation.pendulum.without_balance.fall_frame", "  frames from the hit to the fall",
            "about 75 (paper)",
            "-" if not ff["n"] else "%.1f +/- %s (%d falls)" % (ff["mean"], _f(ff["std"], 1), ff["n"]),
            "report", None)
        row("validation.pendulum.with_balance.falls", "pendulum from behind, with balancing: falls",
            "0/10 (paper)", "%d/%d" % (on["falls"], on["trials"]), "report (issue 12: 0/10)", None)
    sp = val.get("strong_pendulum")
    if sp:
        for arm, label in (("without_balance", "without"), ("with_balance", "with")):
            x = sp[arm]
            ff = x["fall_frame"]
            row("validation.strong_pendulum.%s.falls" % arm,
                "sensitivity: %.1f kg bob (paper 0.5), %s balancing: falls" % (sp["bob_kg"], label),
                "-", "%d/%d%s" % (x["falls"], x["trials"], "" if not ff["n"] else
                                  ", %.1f +/- %s frames hit to fall" % (ff["mean"], _f(ff["std"], 1))),
                "report", None)
    st = res.get("straight")
    if st:
        d = st["distance_m"]
        row("validation.straight.distance_m", "straight kick, %d trials: distance (m)" % d["n"],
            "5.44 +/- 0.25 (paper)", "%s +/- %s" % (_f(d["mean"]), _f(d["std"])), "report", None)
    return out


def markdown(res):
    """The validation section of docs/results.md (list of lines; empty without figures)."""
    rs = res.get("validation_table") or rows(res)
    if not rs:
        return []
    L = ["## Simulator validation (issue 10)", "",
         "nao_sim's physics against its sources (docs/sim.md \"Parameters\") and the paper's "
         "real-robot experiments as the simulator reproduces them. The sim is not tuned to these "
         "outcomes: every parameter comes from a source or is a named assumption.", "",
         "| figure | source / paper | nao_sim | criterion | met | key |", "|---|---|---|---|---|---|"]
    for r in rs:
        met = {True: "yes", False: "**no**", None: ""}[r["met"]]
        L.append("| %s | %s | %s | %s | %s | `%s` |" % (r["label"], r["source"], r["sim"],
                                                        r["criterion"], met, r["key"]))
    L.append("")
    return L


if __name__ == "__main__":
    import sys as _sys
    _sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bk_version
    bk_version.library_main(__doc__, os.path.basename(__file__))
