#!/usr/bin/python3
"""run_examples.py - run the examples of README.md and docs/*.md exactly as printed.

A fenced code block whose previous line is an HTML comment
    <!-- example[: OPTION ...] -->
is an example: its text runs as is with bash from the repository root (the make check target
runs this script inside tools/netns-run.sh, so no packet leaves the machine; an example may call
tools/netns-run.sh itself, which then runs in place). Options:
    expect="TEXT"   the output (stdout + stderr) must contain TEXT (repeatable)
    exit=N          the exit code it must end with (default 0)
    timeout=S       longest run, s (default 120)
    python          the block is Python: it runs with PY (default build/venv/peer/bin/python,
                    which has the lcm module) and PYTHONPATH=build/gen/lcm-py
    sil             bezkickd and nao_sim --scenario stand --realtime run beside it (for the
                    client examples: a firmware to talk to and a robot it commands)
Examples run in file order, README.md first, then docs/*.md by name, so a later example may use
what an earlier one wrote (e.g. /tmp/kick.csv). Exit 0 when every example passed, 1 otherwise;
a file without any example is fine. The test breaks when a printed command stops working.

  run_examples.py [FILE.md ...]   (default: README.md docs/*.md)
"""
import glob
import os
import re
import shlex
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
MARK = re.compile(r"^<!--\s*example(?::\s*(.*?))?\s*-->\s*$")
FENCE = re.compile(r"^(```+|~~~+)\s*([A-Za-z0-9_+-]*)\s*$")


def examples(path):
    """[(line, options dict, code)] of the marked blocks of one markdown file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        m = MARK.match(lines[i].strip())
        if m and i + 1 < len(lines) and FENCE.match(lines[i + 1].strip()):
            fence = FENCE.match(lines[i + 1].strip()).group(1)
            opts = parse_options(m.group(1) or "", path, i + 1)
            j = i + 2
            while j < len(lines) and lines[j].strip() != fence:
                j += 1
            if j >= len(lines):
                raise SystemExit("%s:%d: example block never closed" % (path, i + 2))
            out.append((i + 2, opts, "\n".join(lines[i + 2:j]) + "\n"))
            i = j
        elif m:
            raise SystemExit("%s:%d: an example marker must stand right before a code block" % (path, i + 1))
        i += 1
    return out


def parse_options(text, path, line):
    opts = {"expect": [], "exit": 0, "timeout": 120.0, "python": False, "sil": False}
    for tok in shlex.split(text):
        k, _, v = tok.partition("=")
        if k == "expect" and v:
            opts["expect"].append(v)
        elif k == "exit" and v.lstrip("-").isdigit():
            opts["exit"] = int(v)
        elif k == "timeout" and v:
            opts["timeout"] = float(v)
        elif k in ("python", "sil") and not v:
            opts[k] = True
        else:
            raise SystemExit("%s:%d: unknown example option %r" % (path, line, tok))
    return opts


def start_sil(log):
    fw = subprocess.Popen([os.path.join(ROOT, "build/bin/bezkickd"), "--motions", "motions", "--log-level", "warn"],
                          cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    time.sleep(0.3)
    sim = subprocess.Popen([os.path.join(ROOT, "build/bin/nao_sim"), "--scenario", "stand", "--realtime",
                            "--duration", "60", "--no-noise"], cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    time.sleep(1.0)
    return [fw, sim]


def run_one(path, line, opts, code, work):
    env = dict(os.environ)
    log_path = os.path.join(work, "%s_%d.log" % (os.path.basename(path).replace(".", "_"), line))
    with open(log_path, "w") as log:
        bg = start_sil(log) if opts["sil"] else []
        try:
            if opts["python"]:
                py = os.environ.get("PY", os.path.join(ROOT, "build/venv/peer/bin/python"))
                skip = os.path.join(os.path.dirname(os.path.dirname(py)), "SKIP")
                if os.path.exists(skip):  # the venv could not be made (no PyPI): say so
                    print("SKIP %s:%d: %s" % (os.path.relpath(path, ROOT), line, open(skip).read().strip()))
                    return True
                env["PYTHONPATH"] = os.path.join(ROOT, "build/gen/lcm-py")
                argv = [py, "-c", code]
            else:
                argv = ["bash", "-c", code]
            t0 = time.monotonic()
            try:
                p = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=opts["timeout"])
                rc, out = p.returncode, p.stdout + p.stderr
            except subprocess.TimeoutExpired as e:
                rc = "timeout"
                out = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
            dt = time.monotonic() - t0
        finally:
            for b in bg:
                b.terminate()
            for b in bg:
                try:
                    b.wait(5)
                except subprocess.TimeoutExpired:
                    b.kill()
        log.write(out)
    why = []
    if rc != opts["exit"]:
        why.append("exit %s, expected %d" % (rc, opts["exit"]))
    for e in opts["expect"]:
        if e not in out:
            why.append("output lacks %r" % e)
    where = "%s:%d" % (os.path.relpath(path, ROOT), line)
    if why:
        tail = "\n    ".join(out.strip().split("\n")[-8:])
        print("FAIL %s (%.1f s): %s\n    %s" % (where, dt, "; ".join(why), tail))
        return False
    print("ok   %s (%.1f s): %s" % (where, dt, code.strip().split("\n")[0][:90]))
    return True


def main(argv=None):
    import bk_version
    ap = bk_version.parser(prog="run_examples.py", description=__doc__.split("\n\n")[0],
                           epilog="\n".join(__doc__.split("\n")[2:]),
                           exit_codes="0 every example passed, 1 one failed or a marker is broken, 2 usage")
    ap.add_argument("files", nargs="*")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "doc-examples"))
    a = ap.parse_args(argv)
    files = a.files or [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    os.makedirs(a.work, exist_ok=True)
    try:
        found = [(f, ln, o, c) for f in files for ln, o, c in examples(f)]
    except SystemExit as e:
        print("run_examples: %s" % e, file=sys.stderr)
        return 1
    if not found:
        print("run_examples: no example in %s" % ", ".join(files), file=sys.stderr)
        return 1
    ok = sum(run_one(f, ln, o, c, a.work) for f, ln, o, c in found)
    print("run_examples: %d of %d examples as printed in the docs passed" % (ok, len(found)))
    return 0 if ok == len(found) else 1


if __name__ == "__main__":
    sys.exit(main())
