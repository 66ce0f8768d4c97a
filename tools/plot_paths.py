#!/usr/bin/python3
"""plot_paths.py - a top view of where the balls of a direction sweep went.

Reads the trials of tools/exp_direction.py's work directory (each dir_<foot>_<target>_<k>.json
outcome with its .csv trace, as tools/sil_run.py writes them) and draws, one panel per kicking
foot, every ball's path over the field (world frame, the robot at the origin facing +x: nao_sim
places it so), its landing point (where it stopped or the trace ended) and, dashed, the target
direction from where the ball lay; colour = target direction. Refused and failed trials have no
path and are counted in the title.

  plot_paths.py --work build/experiments/direction --out build/direction/results_direction_paths.png
"""
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bk_version  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAME_RE = re.compile(r"^dir_(left|right)_([-+]\d+)_(\d+)$")


def read_path(csv_path, every=5):
    """(xs, ys) of the ball from a nao_sim trace, every N-th frame plus the last."""
    import csv
    xs, ys = [], []
    with open(csv_path, newline="") as f:
        rd = csv.reader(f)
        h = [c.strip() for c in next(rd)]
        ix, iy = h.index("ball_x"), h.index("ball_y")
        rows = [r for r in rd if r]
    for k, r in enumerate(rows):
        if k % every == 0 or k == len(rows) - 1:
            xs.append(float(r[ix]))
            ys.append(float(r[iy]))
    return xs, ys


def collect(work):
    """{foot: [trial dict]} with target, start, path, landing; and the count of trials without
    a path per foot."""
    trials, missing = {"right": [], "left": []}, {"right": 0, "left": 0}
    for jp in sorted(glob.glob(os.path.join(work, "dir_*.json"))):
        name = os.path.basename(jp)[:-5]
        m = NAME_RE.match(name)
        if not m:
            continue
        foot, tgt = m.group(1), float(m.group(2))
        try:
            with open(jp, encoding="utf-8") as f:
                o = json.load(f)
            if isinstance(o, list):
                o = o[0]
        except (OSError, ValueError):
            missing[foot] += 1
            continue
        csv_path = jp[:-5] + ".csv"
        if o.get("request_state") != "done" or not os.path.exists(csv_path) or o.get("ball_start_m") is None:
            missing[foot] += 1
            continue
        xs, ys = read_path(csv_path)
        trials[foot].append({"name": name, "target_deg": tgt, "start": o["ball_start_m"], "xs": xs, "ys": ys,
                             "fell": bool(o.get("fell"))})
    return trials, missing


def plot_sweep_paths(work, path):
    """Write the top-view figure; returns the number of paths drawn (0: no figure written)."""
    trials, missing = collect(work)
    n = sum(len(v) for v in trials.values())
    if n == 0:
        return 0
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors
    norm = colors.Normalize(vmin=-90, vmax=90)
    cmap = matplotlib.colormaps["turbo"]
    feet = [f for f in ("right", "left") if trials[f] or missing[f]]
    fig, axes = plt.subplots(1, len(feet), figsize=(6.5 * len(feet), 6), squeeze=False)
    for ax, foot in zip(axes[0], feet):
        for t in trials[foot]:
            c = cmap(norm(t["target_deg"]))
            ax.plot(t["ys"], t["xs"], color=c, lw=1.0, alpha=0.8)
            ax.plot(t["ys"][-1], t["xs"][-1], "o", color=c, ms=5, mec="k", mew=0.4)
            if t["fell"]:
                ax.plot(t["ys"][-1], t["xs"][-1], "x", color="k", ms=7)
            a = math.radians(t["target_deg"])
            sx, sy = t["start"][0], t["start"][1]
            ax.plot([sy, sy + 1.5 * math.sin(a)], [sx, sx + 1.5 * math.cos(a)], color=c, lw=0.6, ls="--", alpha=0.6)
        ax.plot([0], [0], "ks", ms=6)
        ax.annotate("robot", (0, 0), textcoords="offset points", xytext=(6, -10), fontsize=8)
        ax.set_aspect("equal")
        ax.invert_xaxis()  # y to the left, as seen from above looking along +x
        ax.set_xlabel("y (m, + = robot's left)")
        ax.set_ylabel("x (m, ahead of the robot)")
        ax.grid(alpha=0.3)
        ax.set_title("%s foot: %d ball paths and landing points%s" %
                     (foot, len(trials[foot]), ("; %d refused or failed" % missing[foot]) if missing[foot] else ""))
    sm = cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=list(axes[0]), label="target direction (deg); dashed: the target from the ball's start")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return n


def main(argv=None):
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes="0 written, 1 no finished trial in --work, 2 usage")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments", "direction"),
                    help="exp_direction.py's work directory (default %(default)s)")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "direction", "results_direction_paths.png"))
    a = ap.parse_args(argv)
    n = plot_sweep_paths(a.work, a.out)
    if n == 0:
        print("plot_paths: no finished direction-sweep trial in %s" % a.work, file=sys.stderr)
        return 1
    print("plot_paths: %d ball paths -> %s" % (n, os.path.relpath(a.out, ROOT)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
