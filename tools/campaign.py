#!/usr/bin/python3
"""SIL campaigns: many independent trials, on this machine or on a Ray cluster.

    tools/campaign.py run SPEC.jsonl --out OUT.jsonl [--runner local|ray] [--jobs N]
                      [--address ADDR] [--work DIR] [--timeout S] [--retries N]
    tools/campaign.py --help | --version

SPEC holds one trial per line, a JSON object of nao_sim options: the keys are nao_sim's long
option names with "_" for "-" ({"scenario": "kick", "motion": "kick", "foot": "right",
"ball": [0.17, -0.05], "direction": 0, "seed": 3}); a list is passed comma-joined, true as a
bare flag, false leaves the flag out. Three keys are not nao_sim's: "motions_dir" (the motion
folder bezkickd loads, default motions/), "firmware_args" (more bezkickd arguments, a list)
and "timeout" (this trial's limit in s). Blank lines and lines starting with # are skipped.

OUT gets one JSON object per SPEC line, in input order:
    {"index": I, "spec": {...}, "outcome": {nao_sim's --json object} | null,
     "error": null | "why the trial could not be run", "attempts": 1 | 2}
Every trial runs a fresh bezkickd with its nao_sim in a private network namespace
(tools/netns-run.sh), so no two trials hear each other. A trial that could not be run (no
outcome: a crash, a timeout) is tried once more, then reported with its error; it is never
dropped. Progress (done/total, rate, ETA) goes to stderr.

--runner local (default) runs --jobs N trials side by side on this machine (default: the
number of cores). --runner ray sends each trial to a Ray cluster (PyPI ray, installed in
build/venv-campaign by `make campaign-venv`): --address ADDR joins a running cluster, without it
a local cluster is started for this run and stopped after. Lockstep trials are deterministic,
so the same SPEC gives the same OUT on either runner apart from the wall-clock keys
(WALL_CLOCK_KEYS). Ctrl-C stops every trial and leaves no process behind.

Exit codes: 0 every trial gave an outcome, 1 some trials failed (listed in OUT), 2 usage or
SPEC error (nothing run), 3 the runner could not start (missing build, no Ray), 130 stopped.
Multi-machine clusters: docs/experiments.md "Campaigns on Ray".
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)

import sil_run  # noqa: E402

ROOT = sil_run.ROOT
VENV_PY = os.path.join(ROOT, "build", "venv-campaign", "bin", "python3")
# Outcome keys that depend on the wall clock, not on the trial: left out when two runs compare.
WALL_CLOCK_KEYS = ("realtime_factor", "firmware_wait_share", "outside_physics_share",
                   "wall_seconds", "wall_s")
NOT_SIM_KEYS = ("motions_dir", "firmware_args", "timeout")
VERSION = "campaign.py 1.0"


class SpecError(ValueError):
    """A SPEC line that cannot become a trial; the message names the line."""


def _bk_version():
    import bk_version
    return bk_version.version()


# --------------------------------------------------------------------------- specs

def sim_options(sim_bin=sil_run.SIM_BIN):
    """nao_sim's long option names, read off its --help (so SPEC keys are checked before any
    trial runs, and a new nao_sim option works without a change here)."""
    try:
        out = subprocess.run([sim_bin, "--help"], capture_output=True, text=True,
                             timeout=30).stdout
    except OSError as e:
        raise sil_run.SilError("cannot run %s --help: %s" % (sim_bin, e))
    return set(re.findall(r"--([a-z][a-z0-9-]*)", out))


def _arg_value(key, v, where):
    if isinstance(v, bool):
        raise SpecError("%s: %s: a flag takes true or false" % (where, key))
    if isinstance(v, (list, tuple)):
        if not v or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise SpecError("%s: %s: a list must hold numbers" % (where, key))
        return ",".join(repr(float(x)) if isinstance(x, float) else str(x) for x in v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (int, str)):
        return str(v)
    raise SpecError("%s: %s: unsupported value %r" % (where, key, v))


# sil_run adds these itself: a SPEC must not set them.
_RUNNER_OWNED = {"json", "trace", "lockstep", "trials"}


def trial_of(obj, index, options, where):
    """One SPEC object -> sil_run trial spec (name, scenario, sim_args, ...)."""
    if not isinstance(obj, dict):
        raise SpecError("%s: a trial is a JSON object" % where)
    sim_args = []
    for key in obj:
        if key in NOT_SIM_KEYS or key in ("scenario", "transport"):
            continue
        opt = key.replace("_", "-")
        if opt in _RUNNER_OWNED:
            raise SpecError("%s: %s is set by the runner" % (where, key))
        if opt not in options:
            raise SpecError("%s: %s is not a nao_sim option (nao_sim --help)" % (where, key))
        v = obj[key]
        if v is True:
            sim_args.append("--" + opt)
        elif v is False or v is None:
            continue
        else:
            sim_args += ["--" + opt, _arg_value(key, v, where)]
    scenario = obj.get("scenario", "kick")
    if scenario not in ("kick", "pendulum", "stand"):
        raise SpecError("%s: scenario must be kick, pendulum or stand" % where)
    transport = obj.get("transport", "lcm")
    if transport not in ("lcm", "dds"):
        raise SpecError("%s: transport must be lcm or dds" % where)
    motions = obj.get("motions_dir", sil_run.MOTIONS_DIR)
    if not isinstance(motions, str):
        raise SpecError("%s: motions_dir must be a path" % where)
    motions = os.path.join(ROOT, motions) if not os.path.isabs(motions) else motions
    fw_extra = obj.get("firmware_args", [])
    if not (isinstance(fw_extra, list) and all(isinstance(a, str) for a in fw_extra)):
        raise SpecError("%s: firmware_args must be a list of strings" % where)
    t = {"name": "trial-%05d" % index, "scenario": scenario, "transport": transport,
         "sim_args": sim_args,
         "firmware_cmd": sil_run.firmware_argv(transport, motions_dir=motions, extra=fw_extra)}
    if "timeout" in obj:
        if not isinstance(obj["timeout"], (int, float)) or obj["timeout"] <= 0:
            raise SpecError("%s: timeout must be a positive number of seconds" % where)
        t["timeout"] = float(obj["timeout"])
    return t


def read_spec(path, options):
    """(objects, trials) of a SPEC file; SpecError for the first bad line."""
    objs, trials = [], []
    try:
        f = sys.stdin if path == "-" else open(path)
    except OSError as e:
        raise SpecError("%s: %s" % (path, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            where = "%s:%d" % (path, n)
            try:
                obj = json.loads(s)
            except ValueError as e:
                raise SpecError("%s: not JSON (%s)" % (where, e))
            trials.append(trial_of(obj, len(objs), options, where))
            objs.append(obj)
    if not objs:
        raise SpecError("%s: no trials" % path)
    return objs, trials


# --------------------------------------------------------------------------- one trial

def run_trial(trial, work_dir, timeout_s):
    """Run one trial here (its own namespace, its own bezkickd); returns the files it wrote as
    text, so a trial run on another machine comes back whole."""
    t = dict(trial)
    fw = t.pop("firmware_cmd")
    sim_bin = t.pop("sim_bin", None) or sil_run.SIM_BIN
    os.makedirs(work_dir, exist_ok=True)
    try:
        r = sil_run.run_batch([t], work_dir, transport=t["transport"], firmware_cmd=fw,
                              sim_bin=sim_bin, trial_timeout_s=timeout_s, jobs=1)[0]
    except sil_run.SilError as e:
        # The launcher's own last words (e.g. "bezkickd exited at start") say more than "runner
        # ended": carry them in the error.
        why = ""
        try:
            with open(os.path.join(work_dir, "runner.log"), errors="replace") as f:
                lines = [x.strip() for x in f if x.strip()]
            why = lines[-1] if lines else ""
        except OSError:
            pass
        raise sil_run.SilError("%s%s" % (e, (": " + why) if why else ""))
    files = {}
    for k in ("json", "trace", "log"):
        try:
            with open(r[k], errors="replace") as f:
                files[k] = f.read()
        except OSError:
            files[k] = None
    keep = {k: r[k] for k in ("rc", "timed_out", "wall_s", "error")}
    return {"result": keep, "outcome": r["outcome"], "files": files}


def failed(rec):
    """Could not be run: no outcome at all, or a timeout. A refused or aborted kick is an
    outcome of the trial, not a failure to run it."""
    return rec["outcome"] is None or rec["result"]["timed_out"]


# --------------------------------------------------------------------------- runners

class LocalRunner:
    """Trials as `campaign.py _trial` processes on this machine, N side by side. Each is a
    child in our process group, so Ctrl-C reaches it and its sil_run cleans up its namespace."""

    def __init__(self, jobs):
        self.jobs = max(1, int(jobs))

    def map(self, trials, work_dir, timeout_s, on_done):
        pending = list(range(len(trials)))
        out = [None] * len(trials)
        running = {}
        try:
            while pending or running:
                while pending and len(running) < self.jobs:
                    i = pending.pop(0)
                    d = os.path.join(work_dir, trials[i]["name"])
                    os.makedirs(d, exist_ok=True)
                    with open(os.path.join(d, "trial.json"), "w") as f:
                        json.dump({"trial": trials[i], "timeout": timeout_s}, f)
                    res = os.path.join(d, "result.json")
                    if os.path.exists(res):
                        os.remove(res)
                    p = subprocess.Popen([sys.executable, os.path.abspath(__file__), "_trial", d],
                                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                         stderr=open(os.path.join(d, "campaign.log"), "wb"))
                    running[i] = (p, res)
                for i, (p, res) in list(running.items()):
                    if p.poll() is None:
                        continue
                    del running[i]
                    try:
                        with open(res) as f:
                            out[i] = json.load(f)
                    except (OSError, ValueError):
                        out[i] = {"result": {"rc": p.returncode, "timed_out": False,
                                             "wall_s": None,
                                             "error": "trial process exited %d without a result"
                                             % p.returncode},
                                  "outcome": None, "files": {}}
                    on_done(i, out[i])
                time.sleep(0.02)
        finally:
            for p, _ in running.values():
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
            for p, _ in running.values():
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        return out

    def close(self):
        pass


def _ray_trial(trial, timeout_s, tools_dir, tag):
    """A Ray task: run one trial on whichever node took it, in a scratch dir there (named after
    the campaign's work dir, so its processes can be told apart)."""
    import sys as _sys
    if tools_dir not in _sys.path:
        _sys.path.insert(0, tools_dir)
    import campaign as _c
    d = _c.tempfile.mkdtemp(prefix="bezkick-campaign-%s-%s-" % (tag, trial["name"]))
    try:
        try:
            return _c.run_trial(trial, d, timeout_s)
        except _c.sil_run.SilError as e:
            return {"result": {"rc": None, "timed_out": False, "wall_s": None, "error": str(e)},
                    "outcome": None, "files": {}}
    finally:
        _c.shutil.rmtree(d, ignore_errors=True)


class RayRunner:
    """Trials as Ray tasks (one CPU each). Without an address a local cluster is started on
    127.0.0.1 with --jobs CPUs, no dashboard and no usage reporting, and stopped by close()."""

    def __init__(self, jobs, address=None):
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        try:
            import ray
        except ImportError:
            raise sil_run.SilError("the ray module is missing: run `make campaign-venv` and use "
                                   "build/venv-campaign/bin/python3 (or make campaign)")
        self.ray = ray
        kw = {"include_dashboard": False, "log_to_driver": False, "logging_level": "ERROR",
              "configure_logging": False}
        if address:
            ray.init(address=address, **kw)
        else:
            ray.init(num_cpus=max(1, int(jobs)), _node_ip_address="127.0.0.1", **kw)
        self.task = ray.remote(num_cpus=1, max_retries=0)(_ray_trial)

    def map(self, trials, work_dir, timeout_s, on_done):
        ray = self.ray
        tag = os.path.basename(os.path.normpath(work_dir))
        parent = os.path.basename(os.path.dirname(os.path.normpath(work_dir)))
        refs = [self.task.remote(t, timeout_s, TOOLS, "%s-%s" % (parent, tag)) for t in trials]
        index = {r: i for i, r in enumerate(refs)}
        out = [None] * len(trials)
        left = list(refs)
        try:
            while left:
                ready, left = ray.wait(left, num_returns=1, timeout=1.0)
                for r in ready:
                    i = index[r]
                    try:
                        out[i] = ray.get(r)
                    except Exception as e:  # a task that died: reported, never lost
                        out[i] = {"result": {"rc": None, "timed_out": False, "wall_s": None,
                                             "error": "ray task failed: %s" % str(e)[:500]},
                                  "outcome": None, "files": {}}
                    _write_files(out[i], os.path.join(work_dir, trials[i]["name"]))
                    on_done(i, out[i])
        finally:
            for r in left:
                try:
                    ray.cancel(r, force=True)
                except Exception:
                    pass
        return out

    def close(self):
        try:
            self.ray.shutdown()
        except Exception:
            pass


def _write_files(rec, d):
    """A Ray trial's files, written where a local trial would have left them."""
    os.makedirs(d, exist_ok=True)
    paths = {}
    for k, ext in (("json", ".json"), ("trace", ".csv"), ("log", ".log")):
        text = (rec.get("files") or {}).get(k)
        p = os.path.join(d, "trial" + ext)
        if text is not None:
            with open(p, "w") as f:
                f.write(text)
            paths[k] = p
    rec["paths"] = paths


def make_runner(runner, jobs, address=None):
    if runner == "local":
        return LocalRunner(jobs)
    if runner == "ray":
        return RayRunner(jobs, address)
    raise sil_run.SilError("unknown runner %r (local or ray)" % runner)


# --------------------------------------------------------------------------- sil_run backend

def run_batch_on(runner_name, specs, out_dir, transport="lcm", sim_bin=None, firmware_cmd=None,
                 trial_timeout_s=120.0, progress=None, jobs=1, address=None):
    """sil_run.run_batch's contract on a campaign runner (make experiments RUNNER=ray): every
    spec becomes a fresh-firmware trial, the files land at out_dir/NAME.{json,csv,log}."""
    if firmware_cmd is None:
        firmware_cmd = sil_run.firmware_argv(transport)
    trials = []
    for s in specs:
        t = dict(s)
        t.setdefault("transport", transport)
        t["firmware_cmd"] = list(firmware_cmd)
        if sim_bin:
            t["sim_bin"] = sim_bin
        trials.append(t)
    os.makedirs(out_dir, exist_ok=True)
    results = [None] * len(trials)
    n_done = [0]

    def done(i, rec):
        s = dict(specs[i])
        s.setdefault("transport", transport)
        base = os.path.join(out_dir, s["name"])
        r = {"name": s["name"], "spec": s, "outcome": None, "json": base + ".json",
             "trace": base + ".csv", "log": base + ".log"}
        for k, ext in (("json", ".json"), ("trace", ".csv"), ("log", ".log")):
            text = (rec.get("files") or {}).get(k)
            if os.path.exists(base + ext):
                os.remove(base + ext)
            if text is not None:
                with open(base + ext, "w") as f:
                    f.write(text)
        msg = {"rc": rec["result"]["rc"], "timed_out": rec["result"]["timed_out"],
               "wall_s": rec["result"]["wall_s"]}
        sil_run._collect(r, msg)
        if rec["result"].get("error") and r["error"] is None and r["outcome"] is None:
            r["error"] = rec["result"]["error"]
        results[i] = r
        n_done[0] += 1
        if progress:
            progress(n_done[0], len(trials), r)

    runner = _shared_runner(runner_name, jobs, address)
    try:
        runner.map(trials, os.path.join(out_dir, "campaign"), trial_timeout_s, done)
    except BaseException:
        _close_shared()  # stopped or broken: no cluster left behind
        raise
    return results


_SHARED = {}


def _shared_runner(runner_name, jobs, address):
    """One runner for all the batches of a process (make experiments runs dozens: a Ray cluster
    started per batch would cost seconds each); stopped when the process exits."""
    key = (runner_name, address)
    r = _SHARED.get(key)
    if r is None or getattr(r, "jobs_", None) != jobs:
        if r is not None:
            r.close()
        r = make_runner(runner_name, jobs, address)
        r.jobs_ = jobs
        _SHARED[key] = r
        if len(_SHARED) == 1:
            import atexit
            atexit.register(_close_shared)
    return r


def _close_shared():
    for r in list(_SHARED.values()):
        r.close()
    _SHARED.clear()


# --------------------------------------------------------------------------- CLI

class Progress:
    def __init__(self, total, stream=sys.stderr):
        self.total, self.t0, self.stream, self.done = total, time.monotonic(), stream, 0

    def __call__(self, failed_now):
        self.done += 1
        el = time.monotonic() - self.t0
        rate = self.done / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("inf")
        self.stream.write("campaign: %d/%d done, %.2f trials/s, ETA %s%s\n"
                          % (self.done, self.total, rate,
                             "%.0f s" % eta if eta != float("inf") else "?",
                             ", last trial failed" if failed_now else ""))
        self.stream.flush()


def run_campaign(objs, trials, runner, work_dir, timeout_s, retries, out_path):
    prog = Progress(len(trials))
    recs = [None] * len(trials)
    attempts = [0] * len(trials)

    def on_done(i, rec):
        recs[i] = rec
        prog(failed(rec))

    to_run = list(range(len(trials)))
    for attempt in range(1 + max(0, retries)):
        if not to_run:
            break
        if attempt:
            sys.stderr.write("campaign: retrying %d failed trial(s)\n" % len(to_run))
        sub = [trials[i] for i in to_run]
        prog.total += 0 if attempt == 0 else len(to_run)

        def cb(k, rec, to_run=to_run):
            on_done(to_run[k], rec)
        runner.map(sub, os.path.join(work_dir, "attempt%d" % (attempt + 1)), timeout_s, cb)
        for i in to_run:
            attempts[i] += 1
        to_run = [i for i in to_run if failed(recs[i])]
    tmp = out_path + ".tmp"
    n_failed = 0
    with open(tmp, "w") as f:
        for i, obj in enumerate(objs):
            rec = recs[i]
            err = None
            if failed(rec):
                n_failed += 1
                err = rec["result"].get("error") or "no outcome"
            f.write(json.dumps({"index": i, "spec": obj, "outcome": rec["outcome"],
                                "error": err, "attempts": attempts[i]}, sort_keys=True) + "\n")
    os.replace(tmp, out_path)
    return n_failed


def strip_wall_clock(o):
    """An OUT record without the keys that depend on the wall clock (for comparisons)."""
    if isinstance(o, dict):
        return {k: strip_wall_clock(v) for k, v in o.items() if k not in WALL_CLOCK_KEYS}
    if isinstance(o, list):
        return [strip_wall_clock(v) for v in o]
    return o


def _trial_main(d):
    """`campaign.py _trial DIR`: the local runner's child (DIR/trial.json -> DIR/result.json)."""
    signal.signal(signal.SIGTERM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt()))
    with open(os.path.join(d, "trial.json")) as f:
        job = json.load(f)
    try:
        rec = run_trial(job["trial"], d, job["timeout"])
    except KeyboardInterrupt:
        return 130
    except sil_run.SilError as e:
        rec = {"result": {"rc": None, "timed_out": False, "wall_s": None, "error": str(e)},
               "outcome": None, "files": {}}
    tmp = os.path.join(d, "result.json.tmp")
    with open(tmp, "w") as f:
        json.dump(rec, f)
    os.replace(tmp, os.path.join(d, "result.json"))
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["_trial"] and len(argv) == 2:
        return _trial_main(argv[1])
    if argv[:1] in (["--version"],):
        print("%s (bezkick %s)" % (VERSION, _bk_version()))
        return 0
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bk_version  # one-line usage errors, as every tool (docs/cli.md)
    ap = bk_version.Parser(prog="campaign.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--version", action="store_true", help="print the version and exit")
    sub = ap.add_subparsers(dest="cmd")
    r = sub.add_parser("run", help="run every trial of SPEC, write OUT")
    r.add_argument("spec", help="JSON lines, one trial each ('-' for stdin)")
    r.add_argument("--out", required=True, help="JSON lines, one outcome per trial")
    r.add_argument("--runner", choices=("local", "ray"), default="local")
    r.add_argument("--jobs", type=int, default=sil_run.default_jobs(),
                   help="trials side by side (local), CPUs of a local Ray cluster")
    r.add_argument("--address", help="a running Ray cluster (ray start --head prints it)")
    r.add_argument("--work", default=os.path.join(ROOT, "build", "campaign"),
                   help="per-trial files (default build/campaign)")
    r.add_argument("--timeout", type=float, default=180.0, help="longest trial, s (default 180)")
    r.add_argument("--retries", type=int, default=1, help="retries of a failed trial (default 1)")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if a.cmd != "run":
        ap.print_usage(sys.stderr)
        return 2
    if a.jobs < 1 or a.timeout <= 0 or a.retries < 0:
        sys.stderr.write("campaign.py: --jobs >= 1, --timeout > 0, --retries >= 0\n")
        return 2
    if a.address and a.runner != "ray":
        sys.stderr.write("campaign.py: --address needs --runner ray\n")
        return 2
    out_dir = os.path.dirname(os.path.abspath(a.out))
    if not os.path.isdir(out_dir) or not os.access(out_dir, os.W_OK):
        sys.stderr.write("campaign.py: cannot write %s (no such directory or not writable)\n"
                         % a.out)
        return 2
    try:
        options = sim_options()
        objs, trials = read_spec(a.spec, options)
    except SpecError as e:
        sys.stderr.write("campaign.py: %s\n" % e)
        return 2
    except sil_run.SilError as e:
        sys.stderr.write("campaign.py: %s\n" % e)
        return 3
    sil_run.install_signal_handlers()
    try:
        sil_run._check_binaries(sil_run.SIM_BIN, [sil_run.FIRMWARE_BIN])
        runner = make_runner(a.runner, a.jobs, a.address)
    except sil_run.SilError as e:
        sys.stderr.write("campaign.py: %s\n" % e)
        return 3
    try:
        n_failed = run_campaign(objs, trials, runner, a.work, a.timeout, a.retries, a.out)
    except (KeyboardInterrupt, sil_run.Terminated):
        sys.stderr.write("campaign.py: stopped; no trial left running\n")
        return 130
    finally:
        runner.close()
    sys.stderr.write("campaign: %d trial(s), %d failed; %s\n" % (len(trials), n_failed, a.out))
    return 1 if n_failed else 0


if __name__ == "__main__":
    sys.exit(main())
