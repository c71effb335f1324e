#!/usr/bin/python3
"""Turn a 2-D strand output folder into PNGs like the paper's figures.

    /usr/bin/python3 share/plot/plot2d.py runs/fig06 [--out DIR] [--prefix fig06] [--panels 4]
                                         [--title "..."] [--every K]

Reads DIR/snapshots.pvd (snapshot times), DIR/snapshots/snap_NNNNNN.csv (columns curve, x, y,
z and point fields such as kappa) and DIR/diagnostics.csv (t, L, kappa_max, ...). Writes
  <prefix>_curves.png     the curve at the snapshot times, overlaid, split over --panels
                          panels of consecutive time ranges (the paper's (a)-(d));
  <prefix>_kappa.png      kappa against alpha at the snapshot times (the paper's Fig. 3);
  <prefix>_history.png    L, max/min kappa and (closed curves) area against time.
Needs numpy and matplotlib (Debian python3-matplotlib, hence /usr/bin/python3); Agg backend.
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


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], [r for r in rows[1:] if r]
    data = np.array([[float(v) for v in r] for r in body]) if body else np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def snapshots(folder):
    pvd = open(os.path.join(folder, "snapshots.pvd")).read()
    out = []
    for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd):
        csv_path = os.path.join(folder, os.path.splitext(f)[0] + ".csv")
        if os.path.exists(csv_path):
            out.append((float(t), read_csv(csv_path)))
    return out


def plot_curves(snaps, panels, title, path):
    times = [t for t, _ in snaps]
    t0, t1 = times[0], times[-1]
    panels = max(1, min(panels, len(snaps)))
    edges = np.linspace(t0, t1, panels + 1)
    fig, axes = plt.subplots(1, panels, figsize=(4.2 * panels, 4.0), squeeze=False)
    allx = np.concatenate([s["x"] for _, s in snaps])
    ally = np.concatenate([s["y"] for _, s in snaps])
    pad = 0.05 * max(np.ptp(allx), np.ptp(ally), 1e-12)
    for p, ax in enumerate(axes[0]):
        lo, hi = edges[p], edges[p + 1]
        chosen = [(t, s) for t, s in snaps if (lo - 1e-12 <= t <= hi + 1e-12)]
        for t, s in chosen:
            x, y = s["x"], s["y"]
            closed = abs(x[-1] - x[0]) < 0.5 * np.ptp(x) and abs(y[-1] - y[0]) < 0.5 * max(np.ptp(y), 1e-12)
            if closed:
                x, y = np.append(x, x[0]), np.append(y, y[0])
            ax.plot(x, y, lw=0.9)
        ax.set_xlim(allx.min() - pad, allx.max() + pad)
        ax.set_ylim(ally.min() - pad, ally.max() + pad)
        ax.set_aspect("equal")
        ax.set_title(f"({chr(97 + p)}) t = {lo:.3g} to {hi:.3g}", fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_kappa(snaps, title, path, every):
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, (t, s) in enumerate(snaps):
        if i % every == 0 or i == len(snaps) - 1:
            ax.plot(s["alpha"], s["kappa"], lw=0.9, label=f"t = {t:.3g}")
    ax.set_xlabel("alpha")
    ax.set_ylabel("kappa")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_history(d, title, path):
    keys = [k for k in ("L", "kappa_max", "area", "isoperimetric") if k in d]
    fig, axes = plt.subplots(1, len(keys), figsize=(3.6 * len(keys), 3.3), squeeze=False)
    for ax, k in zip(axes[0], keys):
        ax.plot(d["t"], d[k], ".-", ms=3, lw=0.9)
        if k == "kappa_max" and "kappa_min" in d:
            ax.plot(d["t"], d["kappa_min"], ".-", ms=3, lw=0.9)
            ax.legend(["max kappa", "min kappa"], fontsize=7)
        ax.set_xlabel("t")
        ax.set_title({"isoperimetric": "4 pi A / L^2"}.get(k, k), fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder")
    ap.add_argument("--out", default=None, help="output directory (default: the folder)")
    ap.add_argument("--prefix", default=None, help="file name prefix (default: the folder's name)")
    ap.add_argument("--panels", type=int, default=4)
    ap.add_argument("--title", default=None)
    ap.add_argument("--every", type=int, default=1, help="plot kappa at every K-th snapshot")
    a = ap.parse_args(argv)
    out = a.out or a.folder
    prefix = a.prefix or os.path.basename(os.path.normpath(a.folder))
    title = a.title or prefix
    os.makedirs(out, exist_ok=True)
    snaps = snapshots(a.folder)
    if not snaps:
        sys.exit(f"error: no snapshots in {a.folder}")
    written = [os.path.join(out, f"{prefix}_{k}.png") for k in ("curves", "kappa", "history")]
    plot_curves(snaps, a.panels, title, written[0])
    plot_kappa(snaps, title, written[1], a.every)
    plot_history(read_csv(os.path.join(a.folder, "diagnostics.csv")), title, written[2])
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
