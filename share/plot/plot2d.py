#!/usr/bin/python3
"""A 2-D strand run folder as the paper's figures.

    /usr/bin/python3 share/plot/plot2d.py RUN_DIR [--out DIR] [--prefix NAME] [--title NAME]
                                         [--panels 4] [--every K]

Reads RUN_DIR with strand.load (the installed strand package): its snapshots (columns curve, x,
y, z, alpha, kappa, ...), diagnostics and run.json, from run.h5 when it has one, else the .vtp
files. Writes into DIR (default: RUN_DIR/figures), NAME defaulting to the
run folder's name, which also titles the figures (--title replaces it):
  NAME_curves.png   the curve (x, y; equal aspect) at the snapshot times, split over --panels
                    panels of consecutive time ranges (the paper's (a)-(d)), coloured by t;
  NAME_kappa.png    kappa against alpha at every K-th snapshot, coloured by t (the paper's Fig. 3);
  NAME_history.png  L; kappa_max and kappa_min; for closed curves the area as the relative
                    deviation from its law (area_preserving2d: A(0); curvature2d: A(0) - 2 pi t,
                    since dA/dt = -oint kappa ds = -2 pi) and 4 pi A / L^2; for open curves y_max and
                    y_min; the closure residual (log axes for deviations and the residual).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402


def closed_loop(x, y):
    """The points of a closed curve joined back to the first; an x-periodic one is left open."""
    closed = abs(x[-1] - x[0]) < 0.5 * np.ptp(x) and abs(y[-1] - y[0]) < 0.5 * max(np.ptp(y), 1e-12)
    return (np.append(x, x[0]), np.append(y, y[0])) if closed else (x, y)


def plot_curves(snaps, panels, title, path):
    times = [t for t, _ in snaps]
    norm, colour = fs.time_colours(times)
    panels = max(1, min(panels, len(snaps)))
    edges = np.linspace(times[0], times[-1], panels + 1)
    fig, axes = plt.subplots(1, panels, figsize=(3.9 * panels + 0.8, 4.0), squeeze=False, constrained_layout=True)
    allx = np.concatenate([s["x"] for _, s in snaps])
    ally = np.concatenate([s["y"] for _, s in snaps])
    pad = 0.05 * max(np.ptp(allx), np.ptp(ally), 1e-12)
    for p, ax in enumerate(axes[0]):
        lo, hi = edges[p], edges[p + 1]
        for t, s in snaps:
            if lo - 1e-12 <= t <= hi + 1e-12:
                ax.plot(*closed_loop(s["x"], s["y"]), lw=0.9, color=colour(t))
        ax.set_xlim(allx.min() - pad, allx.max() + pad)
        ax.set_ylim(ally.min() - pad, ally.max() + pad)
        ax.set_aspect("equal")
        fs.label_axes(ax, "x", "y")
        ax.set_title(f"({chr(97 + p)}) t = {lo:.3g} to {hi:.3g}", fontsize=9)
    fs.time_colourbar(fig, axes[0].tolist(), norm)
    fig.suptitle(f"{title}: the curve at {len(snaps)} times", fontsize=10)
    return fs.save(fig, path)


def plot_kappa(snaps, title, path, every):
    chosen = [(t, s) for i, (t, s) in enumerate(snaps) if i % every == 0 or i == len(snaps) - 1]
    norm, colour = fs.time_colours([t for t, _ in chosen])
    fig, ax = plt.subplots(figsize=(6.4, 4), constrained_layout=True)
    for t, s in chosen:
        ax.plot(s["alpha"], s["kappa"], lw=0.9, color=colour(t))
    fs.label_axes(ax, "alpha", "kappa")
    fs.time_colourbar(fig, ax, norm)
    ax.set_title(f"{title}: " + r"$\kappa(\alpha)$" + f" at {len(chosen)} times", fontsize=10)
    return fs.save(fig, path)


def history_panels(d, model):
    """[(title, kind, columns, y label)] of the diagnostics this run has: kind "lines" (against t),
    "law" (relative deviation from a law, log axis) or "log" (a positive residual, log axis)."""
    panels = [("L", "lines", ["L"], "L"), (r"$\kappa_{\max}$, $\kappa_{\min}$", "lines", ["kappa_max", "kappa_min"], "kappa")]
    if "area" in d:
        panels.append((r"$|A - (A(0) - 2\pi t)|\,/\,A(0)$" if model == "curvature2d" else r"$|A - A(0)|\,/\,A(0)$",
                       "law", ["area"], ""))
        panels.append((r"$4\pi A/L^2$", "lines", ["isoperimetric"], "isoperimetric"))
    elif "y_max" in d:
        panels.append((r"$y_{\max}$, $y_{\min}$", "lines", ["y_max", "y_min"], "y"))
    if "closure" in d:
        panels.append(("closure residual", "log", ["closure"], "closure"))
    return panels


def plot_history(d, model, title, path):
    panels = history_panels(d, model)
    t = d["t"]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.5 * len(panels), 3.3), squeeze=False, constrained_layout=True)
    for ax, (name, kind, columns, ylabel) in zip(axes[0], panels):
        if kind == "lines":
            for c in columns:
                ax.plot(t, d[c], ".-", ms=3, lw=0.9, label=fs.symbol(c))
            if len(columns) > 1:
                ax.legend(fontsize=7)
            fs.label_axes(ax, "t", ylabel)
        elif kind == "law":
            # curvature2d: dA/dt = -oint kappa ds = -2 pi for a closed curve; area_preserving2d keeps A.
            law = d["area"][0] - 2.0 * np.pi * t if model == "curvature2d" else None
            fs.relative_deviation(ax, t, d["area"], law)
            ax.set_ylabel("relative deviation")
        else:
            fs.log_positive(ax, t, d[columns[0]])
            fs.label_axes(ax, "t", ylabel)
        ax.set_title(name, fontsize=9)
    fig.suptitle(f"{title}: diagnostics against t", fontsize=10)
    return fs.save(fig, path)


def main(argv=None):
    ap = fs.parser(__doc__)
    ap.add_argument("folder", metavar="RUN_DIR")
    ap.add_argument("--prefix", metavar="NAME", help="file name prefix (default: the run folder's name)")
    ap.add_argument("--panels", type=int, default=4, help="curve panels (consecutive time ranges)")
    ap.add_argument("--every", type=int, default=1, metavar="K", help="plot kappa at every K-th snapshot")
    a = ap.parse_args(argv)
    out = fs.out_dir(a, a.folder)
    prefix = a.prefix or fs.run_name(a.folder)
    title = a.title or fs.run_name(a.folder)
    run = fs.load("plot2d", a.folder)
    snaps = list(run.snapshots)  # each unpacks as (t, {column: array})
    if not snaps:
        fs.fail("plot2d", f"no snapshots in {fs.run_name(a.folder)} (snapshots.pvd and its .vtp files, or run.h5)")
    return [plot_curves(snaps, a.panels, title, os.path.join(out, f"{prefix}_curves.png")),
            plot_kappa(snaps, title, os.path.join(out, f"{prefix}_kappa.png"), max(1, a.every)),
            plot_history(run.diagnostics, run.meta.get("model", ""), title, os.path.join(out, f"{prefix}_history.png"))]


if __name__ == "__main__":
    main()
