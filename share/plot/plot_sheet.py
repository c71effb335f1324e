#!/usr/bin/python3
"""Figures 9-11 of Hou, Klapper & Si (1998) from a vortex_sheet run folder.

    runner --model vortex_sheet --output runs/fig09
    /usr/bin/python3 share/plot/plot_sheet.py runs/fig09 [--out DIR] [--title NAME]
        [--compare runs/fig09_thetaL] [--label kappa-L --compare-label theta-L]

Writes into DIR (default: RUN_DIR/figures), every figure titled by the run's name (its folder's,
or --title):
  fig09_interface.png  the interface (x, y; equal aspect) at t = 0, 0.6, 0.8, 1.2, 1.4 and a
                       close-up of the pinching region (the narrowest neck) at t = 1.4
  fig10_gamma.png      gamma(alpha) at t = 0, 0.6, 0.8, 1.0, 1.2, 1.4
  fig11_kappa.png      kappa(alpha) at the same times
  diagnostics.png      L, kappa_max, y amplitude, the narrowest neck against t, and the
                       circulation (an invariant) as |q - q(0)| / |q(0)| on a log axis
  min_neck.png         the narrowest neck against t (log scale): the pinching
With --compare, a second run (e.g. theta-L) is overlaid dashed (red) on every panel;
--label / --compare-label name the two in the legends (default: the runs' names).
Times not among the snapshots (set by [output] every) are replaced by the nearest one.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402


def neck(x, y):
    """Closest pair of points at least N/16 apart along the sheet (periodic images in x)."""
    n = len(x)
    best = (np.inf, 0, 0, 0)
    idx = np.arange(n)
    for shift in (-1.0, 0.0, 1.0):
        d = np.hypot(x[:, None] - (x[None, :] + shift), y[:, None] - y[None, :])
        sep = np.abs(idx[:, None] - (idx[None, :] + shift * n))
        d[sep < n // 16] = np.inf
        k = np.unravel_index(np.argmin(d), d.shape)
        if d[k] < best[0]:
            best = (d[k], k[0], k[1], shift)
    return best


def draw_sheet(ax, s, style, label=None):
    for m in (-1, 0, 1):
        ax.plot(s["x"] + m, s["y"], style, lw=0.8, label=label if m == 0 else None)


def interface(snaps, other, labels, title, path):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    for ax, t in zip(axes.flat, [0.0, 0.6, 0.8, 1.2, 1.4]):
        ts, s = snaps.at(t)
        draw_sheet(ax, s, "k-", labels[0])
        if other:
            draw_sheet(ax, other.at(t).columns, "r--", labels[1])
            if t == 0.0:
                ax.legend(loc="upper right", fontsize=8)
        ax.set_xlim(0, 1)
        ax.set_ylim(-0.35, 0.35)
        ax.set_aspect("equal")
        fs.label_axes(ax, "x", "y")
        ax.set_title(f"t = {ts:.2f}")
    ts, s = snaps.at(1.4)
    d, i, j, shift = neck(s["x"], s["y"])
    cx, cy = 0.5 * (s["x"][i] + s["x"][j] + shift), 0.5 * (s["y"][i] + s["y"][j])
    ax = axes.flat[5]
    draw_sheet(ax, s, "k.-")
    if other:
        draw_sheet(ax, other.at(1.4).columns, "r--")
    w = max(6 * d, 0.02)
    ax.set_xlim(cx - w, cx + w)
    ax.set_ylim(cy - w, cy + w)
    ax.set_aspect("equal")
    fs.label_axes(ax, "x", "y")
    ax.set_title(f"close-up of the neck, t = {ts:.2f} (gap {d:.2e})")
    fig.suptitle(f"{title}: the interface (HKS 1998 Fig. 9)")
    return fs.save(fig, path)


def field_panels(snaps, other, labels, field, fig_no, title, path):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    for ax, t in zip(axes.flat, [0.0, 0.6, 0.8, 1.0, 1.2, 1.4]):
        ts, s = snaps.at(t)
        ax.plot(s["alpha"], s[field], "k-", lw=0.8, label=labels[0])
        if other:
            o = other.at(t).columns
            ax.plot(o["alpha"], o[field], "r--", lw=0.8, label=labels[1])
            if t == 0.0:
                ax.legend(fontsize=8)
        ax.set_title(f"t = {ts:.2f}")
        fs.label_axes(ax, "alpha", field)
    fig.suptitle(f"{title}: {fs.symbol(field)}" + r"$(\alpha)$" + f" (HKS 1998 Fig. {fig_no})")
    return fs.save(fig, path)


def history(diag, odiag, labels, invariants, title, path):
    keys = [k for k in ("L", "kappa_max", "y_amplitude", "min_neck", "circulation") if k in diag]
    fig, axes = plt.subplots(1, len(keys), figsize=(3.6 * len(keys), 3.4), squeeze=False, constrained_layout=True)
    for ax, key in zip(axes[0], keys):
        for d, style in ((diag, {"color": "k", "ls": "-", "label": labels[0]}),
                         (odiag, {"color": "r", "ls": "--", "label": labels[1]})):
            if d is None or key not in d:
                continue
            if key in invariants:
                fs.relative_deviation(ax, d["t"], d[key], **style)
            elif key in ("kappa_max", "min_neck"):
                fs.log_positive(ax, d["t"], d[key], **style)
            else:
                ax.plot(d["t"], d[key], marker=".", ms=3, **style)
        if key in invariants:
            ax.set_ylabel("relative deviation")
            ax.set_title(f"{fs.symbol(key)}: |q - q(0)| / |q(0)|", fontsize=9)
        else:
            fs.label_axes(ax, "t", key)
            ax.set_title(fs.symbol(key), fontsize=9)
        ax.set_xlabel(fs.symbol("t"))
    if odiag is not None:
        axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{title}: diagnostics against t", fontsize=10)
    return fs.save(fig, path)


def min_neck(diag, odiag, labels, title, path):
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    if "min_neck" in diag:
        fs.log_positive(ax, diag["t"], diag["min_neck"], color="k", label=labels[0])
    if odiag is not None and "min_neck" in odiag:
        fs.log_positive(ax, odiag["t"], odiag["min_neck"], color="r", ls="--", marker="+", label=labels[1])
    fs.label_axes(ax, "t", "min_neck")
    ax.set_title(f"{title}: narrowest neck (pinching); none while a graph", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fs.save(fig, path)


def main(argv=None):
    p = fs.parser(__doc__)
    p.add_argument("run", metavar="RUN_DIR")
    p.add_argument("--compare", metavar="RUN_DIR", help="a second run, overlaid dashed")
    p.add_argument("--label", help="the run's legend label (default: its name)")
    p.add_argument("--compare-label", help="the second run's legend label (default: its name)")
    a = p.parse_args(argv)
    out = fs.out_dir(a, a.run)
    title = a.title or fs.run_name(a.run)
    labels = (a.label or fs.run_name(a.run), a.compare_label or (fs.run_name(a.compare) if a.compare else None))
    run = fs.load("plot_sheet", a.run)
    compare = fs.load("plot_sheet", a.compare) if a.compare else None
    snaps = run.snapshots
    if not len(snaps):
        fs.fail("plot_sheet", f"no snapshots in {fs.run_name(a.run)}")
    other = compare.snapshots if compare else None
    diag = run.diagnostics
    odiag = compare.diagnostics if compare else None
    invariants = run.meta.get("invariant_drift", {})
    return [interface(snaps, other, labels, title, os.path.join(out, "fig09_interface.png")),
            field_panels(snaps, other, labels, "gamma", 10, title, os.path.join(out, "fig10_gamma.png")),
            field_panels(snaps, other, labels, "kappa", 11, title, os.path.join(out, "fig11_kappa.png")),
            history(diag, odiag, labels, invariants, title, os.path.join(out, "diagnostics.png")),
            min_neck(diag, odiag, labels, title, os.path.join(out, "min_neck.png"))]


if __name__ == "__main__":
    main()
