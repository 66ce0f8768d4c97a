#!/usr/bin/python3
"""Run SIL trials: bezkickd (the firmware) and nao_sim (the simulated Nao) inside a private
network namespace, so all LCM / DDS traffic stays on loopback (tools/netns-run.sh).

    tools/sil_run.py [--scenario kick|pendulum|stand] [--motion NAME] [--foot left|right|either]
                     [--ball X,Y[,Z]] [--direction DEG] [--balance on|off] [--seed N]
                     [--duration S] [--transport lcm|dds] [--out DIR]

prints the outcome JSON of one trial. As a module: run_batch(specs, out_dir) runs several
trials against one bezkickd in one namespace and returns their outcomes.

Process layout: this process starts `tools/netns-run.sh python3 sil_run.py --inner PLAN` in a
new session (its own process group). The inner launcher, already inside the namespace, starts
bezkickd once, then one nao_sim per trial, and reports each finished trial as one JSON line on
stdout. Every exit path kills the whole process group: normal end, an exception, Ctrl-C,
SIGTERM, a trial timeout and the batch timeout. Children also get PR_SET_PDEATHSIG, so even a
SIGKILL of the launcher leaves nothing behind.
"""

import argparse
import ctypes
import json
import os
import re
import selectors
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PYTHON = "/usr/bin/python3"
NETNS = os.path.join(ROOT, "tools", "netns-run.sh")
SIM_BIN = os.path.join(ROOT, "build", "bin", "nao_sim")
# nao_sim's exit code for a request the firmware refused (or never answered): the trial ran
# and its outcome (request_result, request_error) is a result, as experiments count refused
# balls; 4 (no firmware heard) and 1 stay errors (nao_sim --help, docs/sim.md).
SIM_EXIT_REFUSED = 3
SIM_EXIT_NO_FIRMWARE = 4
FIRMWARE_BIN = os.path.join(ROOT, "build", "bin", "bezkickd")
MOTIONS_DIR = os.path.join(ROOT, "motions")

PR_SET_PDEATHSIG = 1


class SilError(RuntimeError):
    """A trial could not be run (missing binary, crash, timeout): the message says which."""


class Terminated(Exception):
    """SIGTERM / SIGHUP turned into an exception so that finally blocks clean up."""



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def _raise_terminated(signum, _frame):
    raise Terminated("signal %d" % signum)


def install_signal_handlers():
    """SIGTERM and SIGHUP end the program through its finally blocks (Ctrl-C already does)."""
    signal.signal(signal.SIGTERM, _raise_terminated)
    signal.signal(signal.SIGHUP, _raise_terminated)


def _set_pdeathsig(sig):
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0)
    except (OSError, AttributeError):
        pass  # not Linux: the process-group kill still applies


def _child_preexec():
    # The child dies with its parent, whatever killed the parent.
    _set_pdeathsig(signal.SIGKILL)


def _kill_group(proc, grace_s=2.0):
    """SIGTERM the process group proc leads (started with start_new_session), then SIGKILL
    whatever is left after grace_s; reap proc."""
    if proc is None:
        return
    pgid = proc.pid
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(pgid, sig)
        except ProcessLookupError:
            break
        deadline = time.monotonic() + grace_s
        gone = False
        while time.monotonic() < deadline:
            proc.poll()  # reap the leader so a zombie does not keep the group alive
            if not _group_alive(pgid):
                gone = True
                break
            time.sleep(0.02)
        if gone:
            break
    try:
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        pass


def _group_alive(pgid):
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def _kill_one(proc, grace_s=2.0):
    if proc is None or proc.poll() is not None:
        return
    try:
        proc.terminate()
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    except ProcessLookupError:
        pass


# --------------------------------------------------------------------------- trial specs

def sim_argv(spec, json_path, trace_path, sim_bin=SIM_BIN):
    """nao_sim's command line for one trial spec (issue 6's CLI)."""
    a = [sim_bin, "--scenario", spec.get("scenario", "kick"), "--lockstep"]
    if spec.get("motion"):
        a += ["--motion", spec["motion"]]
    if spec.get("foot"):
        a += ["--foot", spec["foot"]]
    if spec.get("ball") is not None:
        x, y = spec["ball"]
        a += ["--ball", "%.6f,%.6f" % (x, y)]
    if spec.get("target_angle_deg") is not None:
        a += ["--direction", "%.6f" % spec["target_angle_deg"]]
    if spec.get("distance_m"):
        a += ["--distance", "%.4f" % spec["distance_m"]]
    if spec.get("balance") is not None:
        a += ["--balance", "on" if spec["balance"] else "off"]
    if spec.get("seed") is not None:
        a += ["--seed", str(int(spec["seed"]))]
    if spec.get("duration") is not None:
        a += ["--duration", "%g" % spec["duration"]]
    a += ["--transport", spec.get("transport", "lcm")]
    a += list(spec.get("sim_args", []))
    a += ["--json", json_path, "--trace", trace_path]
    return a


def firmware_argv(transport="lcm", firmware_bin=FIRMWARE_BIN, motions_dir=MOTIONS_DIR, extra=()):
    a = [firmware_bin, "--motions", motions_dir]
    if transport != "lcm":
        a += ["--transport", transport]
    return a + list(extra)


# --------------------------------------------------------------------------- inner launcher

def _inner_main(plan_path):
    """Runs inside the namespace: one firmware, trials one after the other."""
    _set_pdeathsig(signal.SIGTERM)  # the outer runner died: clean up and go
    install_signal_handlers()
    with open(plan_path) as f:
        plan = json.load(f)
    fw = None
    fw_log = open(plan["firmware_log"], "ab")
    restarts = 0

    def start_fw(settle=True):
        p = subprocess.Popen(plan["firmware"], stdout=fw_log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, preexec_fn=_child_preexec)
        # No fixed sleep is needed: in lockstep nao_sim repeats its first frame until the
        # firmware's first command and status arrive. settle_s only catches a firmware that
        # dies at once (bad motions directory, ...): at the first start; the same command
        # restarted between trials already started once (a later death still shows, as the
        # trial's "no firmware" exit and the firmware log), so it costs no 50 ms a trial.
        if settle:
            time.sleep(float(plan.get("settle_s", 0.0)))
        if p.poll() is not None:
            raise SilError("bezkickd exited at start with code %d (log: %s)"
                           % (p.returncode, plan["firmware_log"]))
        return p

    try:
        if plan.get("firmware"):
            fw = start_fw()
        for i, t in enumerate(plan["trials"]):
            if fw is not None and i > 0 and plan.get("fresh_firmware", True):
                _kill_one(fw)  # each trial starts from a fresh firmware: independent trials
                fw = start_fw(settle=False)
            elif fw is not None and fw.poll() is not None:
                restarts += 1
                fw = start_fw()
            t0 = time.monotonic()
            with open(t["log"], "wb") as log:
                sim = subprocess.Popen(t["argv"], stdout=log, stderr=subprocess.STDOUT,
                                       stdin=subprocess.DEVNULL, preexec_fn=_child_preexec)
                timed_out = False
                try:
                    rc = sim.wait(timeout=float(t["timeout"]))
                except subprocess.TimeoutExpired:
                    timed_out = True
                    _kill_one(sim)
                    rc = sim.returncode
                finally:
                    _kill_one(sim)
            if rc == SIM_EXIT_NO_FIRMWARE and fw is not None and fw.poll() is not None:
                # Not heard at all and gone: it died at start (settle_s is only a first look;
                # on a loaded machine the death can come after it).
                raise SilError("bezkickd exited at start with code %d (log: %s)"
                               % (fw.returncode, plan["firmware_log"]))
            line = {"index": t.get("index", i), "rc": rc, "timed_out": timed_out,
                    "wall_s": time.monotonic() - t0, "firmware_restarts": restarts}
            sys.stdout.write(json.dumps(line) + "\n")
            sys.stdout.flush()
    except (KeyboardInterrupt, Terminated) as e:
        sys.stderr.write("sil_run inner: stopped (%s)\n" % e)
        return 130
    except SilError as e:
        sys.stderr.write("sil_run inner: %s\n" % e)
        return 3
    finally:
        _kill_one(fw)
        fw_log.close()
    return 0


# --------------------------------------------------------------------------- outer runner

def _check_binaries(sim_bin, fw_cmd):
    for b in [sim_bin] + ([fw_cmd[0]] if fw_cmd else []):
        if not (os.path.isfile(b) and os.access(b, os.X_OK)):
            raise SilError("%s is missing or not executable (run make first)" % b)


def default_jobs():
    """JOBS from the environment, else the number of cores."""
    try:
        return max(1, int(os.environ.get("JOBS", "")))
    except ValueError:
        return max(1, os.cpu_count() or 1)


def run_batch(specs, out_dir, transport="lcm", sim_bin=SIM_BIN, firmware_cmd=None,
              trial_timeout_s=120.0, progress=None, netns=NETNS, settle_s=0.05,
              fresh_firmware=True, jobs=1, runner="local", address=None):
    """Run trials against bezkickd inside private network namespaces.

    specs: list of dicts (see sim_argv) each with a unique "name". Returns a list (same order)
    of dicts: name, spec, outcome (parsed --json, or None), json, trace, log, rc, timed_out,
    wall_s, error (None or text). progress(k, n, result) is called after each trial.
    fresh_firmware: restart bezkickd before every trial, so no engine state (balancer
    integrals, sequence numbers, counters) carries from one trial into the next.
    jobs: independent launchers side by side, each with its own bezkickd in its own network
    namespace, taking every jobs-th trial; lockstep trials are deterministic, so the results
    are the same for any jobs (with fresh_firmware).
    runner: "local" (this machine) or "ray" (each trial a task on a Ray cluster at address, or
    on a local one started for the batch: tools/campaign.py); the results are the same.
    Raises SilError when nothing could run at all; a failing single trial is reported in its
    result instead."""
    if runner != "local":
        if not fresh_firmware:
            raise SilError("runner %s runs every trial on a fresh firmware" % runner)
        import campaign
        return campaign.run_batch_on(runner, specs, out_dir, transport=transport, sim_bin=sim_bin,
                                     firmware_cmd=firmware_cmd, trial_timeout_s=trial_timeout_s,
                                     progress=progress, jobs=jobs, address=address)
    if firmware_cmd is None:
        firmware_cmd = firmware_argv(transport)
    _check_binaries(sim_bin, firmware_cmd)
    if not os.access(netns, os.X_OK):
        raise SilError("%s is missing or not executable" % netns)
    names = [s["name"] for s in specs]
    if len(set(names)) != len(names):
        raise SilError("trial names are not unique")
    os.makedirs(out_dir, exist_ok=True)
    trials, results = [], []
    for i, s in enumerate(specs):
        s = dict(s)
        s.setdefault("transport", transport)
        base = os.path.join(out_dir, s["name"])
        jp, tp, lp = base + ".json", base + ".csv", base + ".log"
        for p in (jp, tp):
            if os.path.exists(p):
                os.remove(p)  # a stale file must not pass for this trial's result
        trials.append({"index": i, "argv": sim_argv(s, jp, tp, sim_bin), "json": jp, "trace": tp,
                       "log": lp, "timeout": float(s.get("timeout", trial_timeout_s))})
        results.append({"name": s["name"], "spec": s, "outcome": None, "json": jp, "trace": tp,
                        "log": lp, "rc": None, "timed_out": False, "wall_s": None,
                        "error": "not run"})
    jobs = max(1, min(int(jobs), len(trials) or 1))
    groups = [trials[g::jobs] for g in range(jobs)]
    deadline = time.monotonic() + max(sum(t["timeout"] for t in g) for g in groups) + \
        10.0 * (1 + len(trials) / 10)
    procs, logs = [], []
    sel = selectors.DefaultSelector()
    try:
        for g, group in enumerate(groups):
            tag = "" if g == 0 else ".%d" % g
            plan = {"firmware": firmware_cmd, "trials": group, "settle_s": settle_s,
                    "fresh_firmware": bool(fresh_firmware),
                    "firmware_log": os.path.join(out_dir, "bezkickd%s.log" % tag)}
            plan_path = os.path.join(out_dir, "plan%s.json" % tag)
            with open(plan_path, "w") as f:
                json.dump(plan, f, indent=1)
            err = open(os.path.join(out_dir, "runner%s.log" % tag), "wb")
            logs.append(err)
            proc = subprocess.Popen([netns, PYTHON, os.path.abspath(__file__), "--inner", plan_path],
                                    stdout=subprocess.PIPE, stderr=err,
                                    stdin=subprocess.DEVNULL, start_new_session=True,
                                    preexec_fn=_child_preexec, cwd=ROOT)
            procs.append(proc)
            sel.register(proc.stdout, selectors.EVENT_READ, data={"buf": b"", "proc": proc})
        done = 0
        open_pipes = len(procs)
        while open_pipes and done < len(trials):
            left = deadline - time.monotonic()
            if left <= 0:
                raise SilError("batch timed out after %d of %d trials" % (done, len(trials)))
            for key, _ev in sel.select(timeout=min(left, 1.0)):
                chunk = os.read(key.fileobj.fileno(), 65536)
                if not chunk:
                    sel.unregister(key.fileobj)
                    open_pipes -= 1
                    continue
                key.data["buf"] += chunk
                while b"\n" in key.data["buf"]:
                    line, key.data["buf"] = key.data["buf"].split(b"\n", 1)
                    msg = json.loads(line.decode())
                    r = results[msg["index"]]
                    _collect(r, msg)
                    done += 1
                    if progress:
                        progress(done, len(trials), r)
        rcs = [p.wait(timeout=15) for p in procs]
        if done < len(trials):
            raise SilError("runner ended (codes %s) after %d of %d trials; see %s"
                           % (rcs, done, len(trials), os.path.join(out_dir, "runner.log")))
    finally:
        sel.close()
        for proc in procs:
            _kill_group(proc)
            if proc.stdout:
                proc.stdout.close()
        for err in logs:
            err.close()
    return results


def _collect(r, msg):
    r["rc"] = msg["rc"]
    r["timed_out"] = msg["timed_out"]
    r["wall_s"] = msg["wall_s"]
    r["error"] = None
    if msg["timed_out"]:
        r["error"] = "nao_sim timed out (log %s)" % r["log"]
    elif msg["rc"] not in (0, SIM_EXIT_REFUSED):
        r["error"] = "nao_sim exited with code %s (log %s)" % (msg["rc"], r["log"])
    try:
        with open(r["json"]) as f:
            r["outcome"] = json.load(f)
    except (OSError, ValueError) as e:
        if r["error"] is None:
            r["error"] = "no outcome file: %s" % e
        return
    o = r["outcome"]
    if isinstance(o, dict) and o.get("request_error"):
        # The request id is time-based (unique across firmware restarts); results tables must
        # not change from run to run, so the reason is kept without it.
        o["request_error"] = re.sub(r"^request [0-9]+: ", "", str(o["request_error"]))
        # ... also inside an abort's reason ("request N aborted: fell").
        o["request_error"] = re.sub(r"\brequest [0-9]+ aborted: ", "", o["request_error"])
    if not isinstance(o, dict):
        r["outcome"] = None
        r["error"] = r["error"] or "outcome file is not a JSON object"
    elif o.get("error"):
        r["error"] = "nao_sim: %s" % o["error"]
    elif o.get("request_error") and not _engine_gave_up(o):
        r["error"] = "the firmware did not start the motion: %s" % o["request_error"]


def _engine_gave_up(o):
    """The motion ran and the engine ended it early (ABORT_ENGINE = 2, e.g. a capture step,
    bk_capture_step.h; ABORT_FELL = 5, the robot fell, bk_fall_detect.h): a result of the
    trial, not a failure to run it."""
    err = str(o.get("request_error", ""))
    return (o.get("request_state") == "aborted" and
            (err.startswith("aborted by the firmware (reason 2") or
             err.startswith("aborted by the firmware (reason 5")))


def read_trace(path):
    """The --trace CSV as a dict of column name -> list of floats (non-numbers become nan)."""
    import csv
    with open(path, newline="") as f:
        rd = csv.reader(f)
        header = next(rd)
        cols = {h.strip(): [] for h in header}
        keys = [h.strip() for h in header]
        for row in rd:
            if not row:
                continue
            for k, v in zip(keys, row):
                try:
                    cols[k].append(float(v))
                except ValueError:
                    cols[k].append(float("nan"))
    return cols


# --------------------------------------------------------------------------- CLI

def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 the trial ran, 1 it failed, 2 usage or could not run, 130 interrupted')
    ap.add_argument("--inner", help=argparse.SUPPRESS)
    ap.add_argument("--scenario", default="kick", choices=["kick", "pendulum", "stand"])
    ap.add_argument("--motion", default="kick_forward")
    ap.add_argument("--foot", default="right", choices=["left", "right", "either"],
                    help="kicking foot (kick: either lets the firmware pick; default %(default)s)")
    ap.add_argument("--ball", metavar="X,Y[,Z]", help="ball centre in the robot frame, m (Z, if "
                    "given, must be the floor's -0.1925: nao_sim's ball lies on the floor)")
    ap.add_argument("--direction", type=float, default=0.0, metavar="DEG",
                    help="target direction, degrees, 0 straight, +90 left (default 0)")
    bk_version.renamed(ap, "--target-angle", "--direction DEG")
    ap.add_argument("--balance", default="on", choices=["on", "off"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float)
    ap.add_argument("--transport", default="lcm", choices=["lcm", "dds"])
    ap.add_argument("--timeout", type=float, default=120.0, help="per trial, wall seconds")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "sil", "run"))
    a = ap.parse_args(argv)
    if a.inner:
        return _inner_main(a.inner)
    install_signal_handlers()
    spec = {"name": "trial", "scenario": a.scenario, "motion": a.motion, "foot": a.foot,
            "target_angle_deg": a.direction, "balance": a.balance == "on", "seed": a.seed,
            "duration": a.duration}
    if a.scenario == "pendulum":
        spec.pop("target_angle_deg")
    if a.ball:
        try:
            xyz = [float(v) for v in a.ball.split(",")]
        except ValueError:
            xyz = []
        if len(xyz) not in (2, 3):
            ap.error("--ball wants X,Y[,Z] in metres, got %r" % a.ball)
        spec["ball"] = (xyz[0], xyz[1])
        if len(xyz) == 3:   # nao_sim checks that Z is the floor's
            spec["sim_args"] = ["--ball", a.ball]
    try:
        r = run_batch([spec], a.out, transport=a.transport, trial_timeout_s=a.timeout)[0]
    except SilError as e:
        print("sil_run: %s" % e, file=sys.stderr)
        return 2
    except (KeyboardInterrupt, Terminated):
        print("sil_run: interrupted", file=sys.stderr)
        return 130
    if r["error"]:
        print("sil_run: %s" % r["error"], file=sys.stderr)
    if r["outcome"] is not None:
        print(json.dumps(r["outcome"], indent=2))
    print("trace: %s" % r["trace"], file=sys.stderr)
    return 0 if r["error"] is None else 1


if __name__ == "__main__":
    sys.exit(main())
