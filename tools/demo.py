#!/usr/bin/python3
"""make demo: kick the ball forward once in SIL and say what happened in one line.

    tools/demo.py [--foot right|left] [--direction DEG] [--seed N] [--transport lcm|dds]
                  [--via lola]

Starts bezkickd and nao_sim in a private network namespace (tools/sil_run.py), kicks once,
prints e.g. `kick_forward (right foot): ball 5.1 m at 1.3 deg off target; robot stayed up;
34x real time`, and draws build/demo/kick.png: the commanded sole targets of the kick
(bezkick-motion sample, with the dynamic points for the ball the firmware was told), the true
and measured gyro, and the balancing offsets from the trace, all on the sim-time axis. It
renders the kick with build/bin/nao_replay (sky, light, SPL field lines, the ball's trail,
the target direction as an arrow, a camera that keeps robot and ball in view) and writes the
animation build/demo/kick.gif (Pillow; also kick.mp4 where ffmpeg exists) and its first and
contact frames as build/demo/kick_first.png and kick_contact.png. Exit 0 when the robot stayed up and
the ball went at least 1 m within 15 deg of the target, 1 otherwise, 2 when it could not run.
"""

import argparse
import csv
import io
import math
import os
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import sil_run  # noqa: E402
import sil_stats  # noqa: E402
import sil_trace  # noqa: E402

ROOT = sil_run.ROOT
MOTION_TOOL = os.path.join(ROOT, "build", "bin", "bezkick-motion")
REPLAY = os.path.join(ROOT, "build", "bin", "nao_replay")
OUT_DIR = os.path.join(ROOT, "build", "demo")
BALL_RADIUS_M = 0.0325



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def summary_line(motion, foot, outcome):
    """The demo's one line from a nao_sim outcome."""
    parts = []
    d = outcome.get("ball_distance_m")
    try:
        dev = sil_stats.signed_deviation_deg(outcome)
        dev_txt = "at %.1f deg off target" % abs(dev)
    except (KeyError, ValueError):
        dev_txt = "with no direction"
    parts.append("ball %s m %s" % ("?" if not isinstance(d, (int, float)) else "%.1f" % d, dev_txt))
    if outcome.get("fell") is False:
        parts.append("robot stayed up")
    else:
        parts.append("robot FELL (max torso tilt %s deg)" % outcome.get("max_torso_tilt_deg"))
    rtf = outcome.get("realtime_factor")
    if isinstance(rtf, (int, float)) and math.isfinite(rtf):
        parts.append("%.0fx real time" % rtf)
    return "%s (%s foot): %s" % (motion, foot, "; ".join(parts))


def sample_motion(motion, ball_xyz, direction_rad, mirror):
    """Commanded limb targets of the kick from bezkick-motion sample: dict of column lists."""
    path = os.path.join(ROOT, "motions", motion + ".json")
    cmd = [MOTION_TOOL, "sample", path, "--ball", "%.6f,%.6f,%.6f" % tuple(ball_xyz),
           "--direction", "%.12g" % math.degrees(direction_rad)]
    if mirror:
        cmd += ["--foot", "left"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        raise sil_run.SilError("%s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    rd = csv.reader(io.StringIO(p.stdout))
    header = [h.strip() for h in next(rd)]
    cols = {h: [] for h in header}
    for row in rd:
        for h, v in zip(header, row):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return _foot_columns(cols)


def _foot_columns(cols):
    """Map bezkick-motion's limb columns to lfoot_x.. / rfoot_x.. (sole positions)."""
    out = {"t": cols.get("t", [])}
    for side, names in (("lfoot", ("left_foot_pos", "lfoot", "left_foot", "l_foot_pos")),
                        ("rfoot", ("right_foot_pos", "rfoot", "right_foot", "r_foot_pos"))):
        for n in names:
            if n + "_x" in cols:
                for ax in "xyz":
                    out[side + "_" + ax] = cols[n + "_" + ax]
                break
    return out


def perceived_ball(outcome, spec_ball, nominal_z):
    """The ball position the firmware was told (robot frame, m), if the outcome says it;
    otherwise the true position on the ground."""
    for k in ("ball_perceived", "perceived_ball", "ball_perceived_m", "ball_request_m"):
        v = outcome.get(k)
        if isinstance(v, list) and len(v) >= 2:
            return (float(v[0]), float(v[1]), float(v[2]) if len(v) > 2 else nominal_z)
    return (spec_ball[0], spec_ball[1], nominal_z)


def animate(trace, out_dir, direction_deg, every=3, size="480x270"):
    """Render the kick with nao_replay (centred on the contact) and put the frames into a GIF
    (Pillow), plus an MP4 where ffmpeg exists. Returns (gif, first_png, contact_png, mp4 or None)."""
    import glob
    import re
    import shutil
    frames = os.path.join(out_dir, "frames")
    shutil.rmtree(frames, ignore_errors=True)
    p = subprocess.run([REPLAY, "--trace", trace, "--out", frames, "--every", str(every), "--size", size,
                        "--direction", "%.6f" % direction_deg], capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise sil_run.SilError("nao_replay failed: " + p.stderr.strip())
    m = re.search(r"contact at frame (\d+)", p.stdout)
    pngs = sorted(glob.glob(os.path.join(frames, "frame_*.png")))
    if not pngs:
        raise sil_run.SilError("nao_replay wrote no frames")
    from PIL import Image
    imgs = [Image.open(f).convert("RGB") for f in pngs]
    gif = os.path.join(out_dir, "kick.gif")
    # one palette for all frames (the first's, adaptive): no flicker between frames
    pal = imgs[len(imgs) // 2].quantize(colors=255, method=Image.Quantize.MEDIANCUT)
    q = [im.quantize(palette=pal, dither=Image.Dither.NONE) for im in imgs]
    q[0].save(gif, save_all=True, append_images=q[1:], duration=20 * every, loop=0, optimize=False)
    first = os.path.join(out_dir, "kick_first.png")
    shutil.copyfile(pngs[0], first)
    contact = None
    if m:
        c = os.path.join(frames, "frame_%05d.png" % int(m.group(1)))
        if os.path.exists(c):
            contact = os.path.join(out_dir, "kick_contact.png")
            shutil.copyfile(c, contact)
    mp4 = None
    if shutil.which("ffmpeg"):
        mp4 = os.path.join(out_dir, "kick.mp4")
        lst = os.path.join(frames, "list.txt")
        with open(lst, "w", encoding="utf-8") as f:
            for png in pngs:
                f.write("file '%s'\nduration %g\n" % (os.path.abspath(png), 0.02 * every))
        if subprocess.run(["ffmpeg", "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", lst,
                           "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", mp4]).returncode != 0:
            mp4 = None
    return gif, first, contact, mp4


def main(argv=None):
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n\n")[0],
                           exit_codes='0 stayed up and the ball went >= 1 m within 15 deg, 1 missed, 2 usage or could not run, 130 interrupted')
    ap.add_argument("--motion", default="kick_forward")
    ap.add_argument("--foot", default="right", choices=["left", "right"])
    ap.add_argument("--direction", type=float, default=0.0, metavar="DEG",
                    help="target direction, degrees, 0 straight, +90 left (default 0)")
    bk_version.renamed(ap, "--target-angle", "--direction DEG")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--transport", default="lcm", choices=["lcm", "dds"])
    ap.add_argument("--via", default="direct", choices=["direct", "lola"],
                    help="lola: the robot path, nao_sim as a V6's LoLA -> bezkick-lola -> LCM -> "
                    "bezkickd (docs/robot.md); direct: nao_sim <-> bezkickd (default)")
    ap.add_argument("--out", default=OUT_DIR)
    ap.add_argument("--no-animation", action="store_true", help="no nao_replay rendering / GIF")
    ap.add_argument("--firmware", help="firmware command line instead of build/bin/bezkickd "
                    "--motions motions (for diagnosis)")
    a = ap.parse_args(argv)
    sil_run.install_signal_handlers()
    import experiments
    import plot_results
    nominal, _src = experiments.nominal_ball(a.motion, a.foot)
    nominal_z = experiments.nominal_ball_z(a.motion)
    spec = {"name": "kick", "scenario": "kick", "motion": a.motion, "foot": a.foot,
            "ball": nominal, "target_angle_deg": a.direction, "balance": True, "seed": a.seed}
    try:
        kw = {"firmware_cmd": shlex.split(a.firmware)} if a.firmware else {}
        if a.via == "lola":
            import lola_sil
            r = lola_sil.run([spec], a.out, "lola", log_dir=os.path.join(a.out, "bridge"))[0]
        else:
            r = sil_run.run_batch([spec], a.out, transport=a.transport, **kw)[0]
        if r["error"] or r["outcome"] is None:
            print("demo: the kick did not run: %s" % r["error"], file=sys.stderr)
            return 2
        o = r["outcome"]
        print(summary_line(a.motion, a.foot, o) +
              ("; via LoLA (nao_sim) and bezkick-lola" if a.via == "lola" else ""))
        png = os.path.join(a.out, "kick.png")
        ball = perceived_ball(o, nominal, nominal_z)
        sample = sample_motion(a.motion, ball, math.radians(a.direction), a.foot == "left")
        tr = sil_run.read_trace(r["trace"])
        named = {k: sil_trace.find(tr, k) for k in sil_trace.COLUMNS}
        named["state"] = tr.get("state")
        named["ball_x"], named["ball_y"] = tr.get("ball_x"), tr.get("ball_y")
        plot_results.plot_demo(sample, named, png,
                               "%s, %s foot, target %.0f deg: commanded sole targets"
                               % (a.motion, a.foot, a.direction))
        print("picture: %s" % os.path.relpath(png, ROOT))
        if not a.no_animation:
            gif, first, contact, mp4 = animate(r["trace"], a.out, a.direction)
            print("animation: %s (first frame %s, contact %s%s)"
                  % (os.path.relpath(gif, ROOT), os.path.relpath(first, ROOT),
                     os.path.relpath(contact, ROOT) if contact else "not found",
                     ("; " + os.path.relpath(mp4, ROOT)) if mp4 else ""))
    except sil_run.SilError as e:
        print("demo: %s" % e, file=sys.stderr)
        return 2
    except (KeyboardInterrupt, sil_run.Terminated):
        print("demo: interrupted", file=sys.stderr)
        return 130
    return 0 if not sil_stats.check_kick(o) else 1


if __name__ == "__main__":
    sys.exit(main())
