#!/usr/bin/python3
"""Plots for the SIL experiments and the demo (matplotlib, Agg backend, no display).

PNGs carry no timestamp or version metadata, so the same data gives the same file."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

PNG_META = {"Software": None}


def _save(fig, path):
    fig.savefig(path, dpi=100, metadata=PNG_META)
    plt.close(fig)


def plot_kick_experiment(s, title, path):
    """Like the paper's Fig. 4: deviation per trial with mean and +/- std (left); empirical CDF
    against the fitted normal with the KS tolerance band at alpha (right)."""
    dev = np.asarray(s["deviations_deg"], dtype=float)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    fig.suptitle(title)
    if dev.size:
        k = np.arange(1, dev.size + 1)
        a.plot(k, dev, "o", color="tab:red", label="deviation per trial")
        m = s["deviation_deg"]["mean"]
        a.axhline(m, color="tab:green", label="mean %.2f deg" % m)
        sd = s["deviation_deg"]["std"]
        if sd is not None:
            a.axhline(m + sd, color="tab:blue", ls="--", label="mean +/- std (%.2f deg)" % sd)
            a.axhline(m - sd, color="tab:blue", ls="--")
    a.set_xlabel("trial")
    a.set_ylabel("|ball direction - target| (deg)")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    ks = s["ks"]
    if ks["statistic"] is not None:
        x = np.sort(dev)
        n = x.size
        m, sd = s["deviation_deg"]["mean"], s["deviation_deg"]["std"]
        xs = np.linspace(x[0] - sd, x[-1] + sd, 200)
        cdf = stats.norm.cdf(xs, m, sd)
        b.plot(xs, cdf, color="tab:green", label="normal(mean, std)")
        b.fill_between(xs, np.clip(cdf - ks["critical_d"], 0, 1), np.clip(cdf + ks["critical_d"], 0, 1),
                       color="tab:green", alpha=0.15,
                       label="KS tolerance, alpha %.2f (D = %.3f)" % (ks["alpha"], ks["critical_d"]))
        b.step(x, np.arange(1, n + 1) / n, where="post", color="tab:red", label="empirical CDF")
        b.set_title("KS D = %.3f, p = %.3f (Lilliefors p = %.3f): %s"
                    % (ks["statistic"], ks["p_value"], ks["p_value_lilliefors"],
                       "normal not rejected" if ks["normal"] else "normal rejected"), fontsize=9)
    b.set_xlabel("deviation (deg)")
    b.set_ylabel("cumulative probability")
    b.grid(alpha=0.3)
    if b.get_legend_handles_labels()[0]:
        b.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    _save(fig, path)


def plot_pendulum(with_bal, without_bal, band, path):
    """Like the paper's Fig. 5: gyro error (rad/s) and the balancing joint offset (rad) over the
    frames after the hit, without balancing (left) and with it (right). Each argument is a list
    of dicts: frames (ints from the impact), error, joint, fell, label; the first is drawn bold."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, runs, title in ((axes[0], without_bal, "without balancing"),
                            (axes[1], with_bal, "with balancing")):
        for i, r in enumerate(runs):
            lw, al = (1.6, 1.0) if i == 0 else (0.6, 0.35)
            ax.plot(r["frames"], r["error"], color="tab:blue", lw=lw, alpha=al,
                    label="gyro error (rad/s)" if i == 0 else None)
            if r.get("joint") is not None:
                ax.plot(r["frames"], r["joint"], color="tab:orange", lw=lw, alpha=al,
                        label="standing hip pitch command - at hit (rad)" if i == 0 else None)
        ax.axhspan(-band, band, color="gray", alpha=0.15, label="band +/- %.2f rad/s" % band)
        falls = sum(1 for r in runs if r.get("fell"))
        ax.set_title("%s: %d/%d fell" % (title, falls, len(runs)))
        ax.set_xlabel("frames after the hit (20 ms)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_demo(sample, trace, path, title):
    """The demo picture, every panel on the one sim-time axis: commanded foot targets of the
    kick (x and z of both soles; bezkick-motion sample's motion time shifted to the frame the
    motion started in the trace, state RUNNING), true and measured gyro, and the balancing
    offsets; the motion's start and the ball contact marked on all three."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    t = trace["t"]
    state = trace.get("state")
    t0 = None
    if state is not None:
        t0 = next((ti for ti, s in zip(t, state) if s == 1), None)  # engine_status_t.STATE_RUNNING
    t_contact = None
    bx, by = trace.get("ball_x"), trace.get("ball_y")
    if bx is not None and by is not None and len(bx):
        t_contact = next((ti for ti, x, y in zip(t, bx, by)
                          if (x - bx[0]) ** 2 + (y - by[0]) ** 2 > 0.005 ** 2), None)
    ax = axes[0]
    shift = t0 if t0 is not None else 0.0
    for key, lab, c in (("lfoot", "left sole", "tab:blue"), ("rfoot", "right sole", "tab:red")):
        if key + "_x" in sample:
            ts = [x + shift for x in sample["t"]]
            ax.plot(ts, sample[key + "_x"], color=c, label=lab + " x")
            ax.plot(ts, sample[key + "_z"], color=c, ls="--", label=lab + " z")
    ax.set_ylabel("commanded sole target (m)")
    ax.set_title(title)
    ax = axes[1]
    for key, lab, c, ls in (("gyro_true_x", "true gyro x", "tab:blue", "-"),
                            ("gyro_meas_x", "measured gyro x", "tab:blue", ":"),
                            ("gyro_true_y", "true gyro y", "tab:red", "-"),
                            ("gyro_meas_y", "measured gyro y", "tab:red", ":")):
        if trace.get(key) is not None:
            ax.plot(t, trace[key], color=c, ls=ls, label=lab)
    ax.set_ylabel("angular velocity (rad/s)")
    ax = axes[2]
    for key, lab, c in (("gyro_offset_roll", "gyro offset, hip roll (eq. 13a)", "tab:blue"),
                        ("gyro_offset_pitch", "gyro offset, hip pitch (eq. 13b)", "tab:red"),
                        ("com_tilt_x", "COM tilt about x (eq. 9)", "tab:cyan"),
                        ("com_tilt_y", "COM tilt about y (eq. 9)", "tab:orange")):
        if trace.get(key) is not None:
            ax.plot(t, trace[key], color=c, label=lab)
    ax.set_ylabel("balancing offset (rad)")
    ax.set_xlabel("sim time (s)" + ("; the motion starts at %.2f s" % t0 if t0 is not None else ""))
    for i, ax in enumerate(axes):
        if t0 is not None:
            ax.axvline(t0, color="0.4", lw=0.8, ls="-.", label="motion starts" if i == 0 else None)
        if t_contact is not None:
            ax.axvline(t_contact, color="k", lw=0.8, ls="--", label="ball contact" if i == 0 else None)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    _save(fig, path)


if __name__ == "__main__":
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    bk_version.library_main(__doc__, _os.path.basename(__file__))
