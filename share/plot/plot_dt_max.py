#!/usr/bin/python3
"""The largest stable time step against N, from `runner scan-dt --json` files, on log-log axes
with h and h^2 guides (h = L/N) and the paper's values as open markers.

    /usr/bin/python3 share/plot/plot_dt_max.py "kappa-L=scan128.json,scan256.json,scan512.json" \\
        "Cartesian rk4=c128.json,c256.json" --paper "kappa-L=128:0.02,256:0.01,512:0.005" \\
        [--out DIR] [--name dt_max] [--title NAME]

LABEL=JSON,JSON,...: one series, N and dt_max read from each file (a file without dt_max, a scan
that found no stable step, is left out). --paper LABEL=N:DT,...: the paper's points, drawn in the
colour of the series of the same label. Writes DIR/NAME.png (DIR: the first file's folder).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figure (default: the first file's)")
    ap.add_argument("series", nargs="+", metavar="LABEL=JSON,...")
    ap.add_argument("--paper", action="append", default=[], metavar="LABEL=N:DT,...")
    ap.add_argument("--name", default="dt_max", help="the figure's file name, without .png")
    a = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    colour, first, ns = {}, None, []
    for k, spec in enumerate(a.series):
        label, _, files = spec.rpartition("=")  # a label may hold "=" (U = κ)
        if not files:
            fs.fail("plot_dt_max", f"{spec}: not LABEL=JSON,...")
        pts = []
        for path in files.split(","):
            scan = fs.read_scan(path)
            first = first or (path, scan)
            if scan.get("dt_max"):
                pts.append((scan["N"], scan["dt_max"]))
        pts.sort()
        colour[label] = fs.COLOURS[k % len(fs.COLOURS)]
        if pts:
            n, dt = np.array(pts).T
            ax.loglog(n, dt, "o-", color=colour[label], label=f"{label} (ours)")
            ns += list(n)
    for spec in a.paper:
        label, _, pts = spec.rpartition("=")
        n, dt = np.array([[float(v) for v in p.split(":")] for p in pts.split(",")]).T
        ax.loglog(n, dt, "s--", mfc="none", color=colour.get(label, "k"), label=f"{label} (paper)")
        ns += list(n)
    if ns:
        n0, n1 = min(ns), max(ns)
        ref = ax.get_ylim()
        y0 = np.sqrt(ref[0] * ref[1])
        for power, style in ((1, "--"), (2, ":")):
            ax.loglog([n0, n1], [y0, y0 * (n0 / n1) ** power], style, color="0.4", lw=0.8,
                      label=r"$\propto h$" if power == 1 else r"$\propto h^2$")
    ax.set_xlabel(r"$N$ (grid points; $h = L/N$)")
    ax.set_ylabel(r"largest stable $\Delta t$")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7)
    name = a.title or (f"{first[1]['model']}" if first else "")
    ax.set_title(f"{name}: largest stable " + r"$\Delta t$" + " against N", fontsize=10)
    out = fs.out_dir(a, os.path.dirname(os.path.abspath(first[0])) if first else ".", figures=False)
    return [fs.save(fig, os.path.join(out, a.name + ".png"))]


if __name__ == "__main__":
    main()
