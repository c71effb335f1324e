#!/usr/bin/python3
"""Figures 9-11 of Hou, Klapper & Si (1998) from a vortex_sheet output folder.

    runner --model vortex_sheet --output runs/fig09
    /usr/bin/python3 share/plot/plot_sheet.py runs/fig09 [--out DIR] [--compare runs/fig09_thetaL]

Writes into DIR (default: the run folder):
  fig09_interface.png  interface at t = 0, 0.6, 0.8, 1.2, 1.4 and a close-up of the pinching
                       region (the narrowest neck) at t = 1.4
  fig10_gamma.png      gamma(alpha) at t = 0, 0.6, 0.8, 1.0, 1.2, 1.4
  fig11_kappa.png      kappa(alpha) at the same times
  diagnostics.png      L, kappa_max, y_amplitude, min_neck against t
  min_neck.png         min_neck against t (log scale): the pinching
With --compare, a second run (e.g. theta-L) is overlaid dashed (red) on every panel;
--label / --compare-label name the two in the legends (default "run" / "compare").
Times not among the snapshots (set by [output] every) are replaced by the nearest one.
Needs numpy and matplotlib (Debian's /usr/bin/python3 has both).
"""
import argparse
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def snapshots(run):
    """[(t, path)] from snapshots.pvd, sorted by time."""
    pvd = os.path.join(run, "snapshots.pvd")
    out = []
    with open(pvd) as f:
        for m in re.finditer(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read()):
            csv_path = os.path.join(run, m.group(2)).replace(".vtp", ".csv")
            out.append((float(m.group(1)), csv_path))
    return sorted(out)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def nearest(snaps, t):
    return min(snaps, key=lambda s: abs(s[0] - t))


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


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--out")
    p.add_argument("--compare")
    p.add_argument("--label", default="run")
    p.add_argument("--compare-label", default="compare")
    a = p.parse_args(argv)
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    snaps = snapshots(a.run)
    other = snapshots(a.compare) if a.compare else None
    if not snaps:
        sys.exit(f"no snapshots in {a.run}")

    times = [0.0, 0.6, 0.8, 1.2, 1.4]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for ax, t in zip(axes.flat, times):
        ts, path = nearest(snaps, t)
        draw_sheet(ax, load(path), "k-", a.label)
        if other:
            draw_sheet(ax, load(nearest(other, t)[1]), "r--", a.compare_label)
        if t == 0.0 and other:
            ax.legend(loc="upper right", fontsize=8)
        ax.set_xlim(0, 1)
        ax.set_ylim(-0.35, 0.35)
        ax.set_aspect("equal")
        ax.set_title(f"t = {ts:.2f}")
    ts, path = nearest(snaps, 1.4)
    s = load(path)
    d, i, j, shift = neck(s["x"], s["y"])
    cx, cy = 0.5 * (s["x"][i] + s["x"][j] + shift), 0.5 * (s["y"][i] + s["y"][j])
    ax = axes.flat[5]
    draw_sheet(ax, s, "k.-")
    if other:
        draw_sheet(ax, load(nearest(other, 1.4)[1]), "r--")
    w = max(6 * d, 0.02)
    ax.set_xlim(cx - w, cx + w)
    ax.set_ylim(cy - w, cy + w)
    ax.set_aspect("equal")
    ax.set_title(f"close-up of the neck, t = {ts:.2f} (gap {d:.2e})")
    fig.suptitle("vortex sheet interface (HKS 1998 Fig. 9)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig09_interface.png"), dpi=130)

    for name, field, fig_no in (("fig10_gamma.png", "gamma", 10), ("fig11_kappa.png", "kappa", 11)):
        fig, axes = plt.subplots(2, 3, figsize=(13, 7))
        for ax, t in zip(axes.flat, [0.0, 0.6, 0.8, 1.0, 1.2, 1.4]):
            ts, path = nearest(snaps, t)
            s = load(path)
            ax.plot(s["alpha"], s[field], "k-", lw=0.8, label=a.label)
            if other:
                o = load(nearest(other, t)[1])
                ax.plot(o["alpha"], o[field], "r--", lw=0.8, label=a.compare_label)
                if t == 0.0:
                    ax.legend(fontsize=8)
            ax.set_title(f"t = {ts:.2f}")
            ax.set_xlabel("alpha")
            ax.set_ylabel(field)
        fig.suptitle(f"{field} (HKS 1998 Fig. {fig_no})")
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=130)

    diag = load(os.path.join(a.run, "diagnostics.csv"))
    odiag = load(os.path.join(a.compare, "diagnostics.csv")) if a.compare else None
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.4))
    for ax, key in zip(axes, ["L", "kappa_max", "y_amplitude", "min_neck"]):
        if key in diag:
            ax.plot(diag["t"], diag[key], "k.-", label=a.label)
            if odiag and key in odiag:
                ax.plot(odiag["t"], odiag[key], "r--", label=a.compare_label)
            ax.set_xlabel("t")
            ax.set_title(key)
            if key in ("kappa_max", "min_neck"):
                ax.set_yscale("log")
    if odiag:
        axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "diagnostics.png"), dpi=130)

    fig, ax = plt.subplots(figsize=(6, 4))
    if "min_neck" in diag:
        ax.plot(diag["t"], diag["min_neck"], "k.-", label=a.label)
        if odiag and "min_neck" in odiag:
            ax.plot(odiag["t"], odiag["min_neck"], "r+--", label=a.compare_label)
    ax.set_yscale("log")
    ax.set_xlabel("t")
    ax.set_ylabel("min_neck")
    ax.set_title("narrowest neck (pinching); none while a graph", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "min_neck.png"), dpi=130)
    print(f"wrote fig09_interface.png, fig10_gamma.png, fig11_kappa.png, diagnostics.png, min_neck.png to {out}")


if __name__ == "__main__":
    main()
