#!/usr/bin/python3
"""bench_plan_scan.py - make bench-plan's instruction scan: the instructions of every
bk_engine_start of `bench_plan --all` under callgrind, per family median and max, and the
slowest case (counted, so it does not depend on the machine's load as the host clock does).

  bench_plan_scan.py DIR   DIR holds cases.txt (bench_plan --all's lines "DEG BALL family index")
                           and cg.out.N, callgrind's dumps of that run with
                           --dump-before=bk_engine_start --dump-after=bk_engine_start (the
                           dumps made on leaving bk_engine_start are the starts, in order)
Prints one line per family and "worst: DEG BALL N" (N the instructions)."""
import glob
import os
import sys

import bk_version


def starts(d):
    """The instructions of each start, in the order of the run."""
    files = sorted(glob.glob(os.path.join(d, 'cg.out.*')), key=lambda f: int(f.rsplit('.', 1)[1]))
    out = []
    for f in files:
        trigger = summary = None
        with open(f) as fh:
            for line in fh:
                if line.startswith('desc: Trigger:'):
                    trigger = line
                elif line.startswith('summary:'):
                    summary = int(line.split()[1])
                    break
        if trigger is not None and 'dump-after=bk_engine_start' in trigger:
            out.append(summary)
    return out


def main():
    ap = bk_version.parser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 1)[1].strip(),
                           exit_codes="0 printed, 1 the dumps do not match the cases, 2 usage")
    ap.add_argument("dir", help="the scan's directory (cases.txt and cg.out.N)")
    d = ap.parse_args().dir
    try:
        with open(os.path.join(d, 'cases.txt')) as fh:
            cases = [line.split() for line in fh if line.strip()]
    except OSError as e:
        print('bench_plan_scan: %s' % e, file=sys.stderr)
        return 1
    counts = starts(d)
    if len(counts) != len(cases) or not cases or any(len(c) != 4 for c in cases):
        print('bench_plan_scan: %d starts counted for %d cases in %s' % (len(counts), len(cases), d),
              file=sys.stderr)
        return 1
    fam, order = {}, {}
    for (deg, ball, name, index), n in zip(cases, counts):
        fam.setdefault(name, []).append((n, int(deg), int(ball)))
        order[name] = int(index)
    for name in sorted(fam, key=lambda k: order[k]):  # as bench_plan --time prints them
        rows = fam[name]
        xs = sorted(r[0] for r in rows)
        top = max(rows)
        print('bench-plan: %-12s %4d plans: median %5.2f M, max %5.2f M instructions (host, callgrind; max at %d deg, ball %d)'
              % (name, len(xs), xs[len(xs) // 2] / 1e6, top[0] / 1e6, top[1], top[2]))
    n, deg, ball = max((n, int(c[0]), int(c[1])) for n, c in zip(counts, cases))
    print('worst: %d %d %d' % (deg, ball, n))
    return 0


if __name__ == '__main__':
    sys.exit(main())
