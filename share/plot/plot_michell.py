#!/usr/bin/python3
"""The Michell stability diagram of a twisted ring from a `runner sweep` over model.link (the
twist Tw) and model.gamma (share/configs/sweeps/michell.toml says how to run it).

    /usr/bin/python3 share/plot/plot_michell.py SWEEP_DIR [--out DIR] [--title NAME]
        # writes DIR/michell.png and DIR/michell.md (DIR: SWEEP_DIR/figures unless given; NAME, in the
        # title: the sweep folder's name)

Reads SWEEP_DIR/sweep.csv (one row per point: its folder, model.gamma, model.link, status) and
each point's diagnostics (strand.load: run.h5, else diagnostics.csv). The
perturbation's amplitude is A(t) = kappa_max - kappa_min (first order in the mode-2 bump; 0 for
the ring), and its growth rate sigma the least-squares slope of ln A over the rows from t = T0 up to the first with A > A_LINEAR (the linear
regime: the bump starts at 1e-4). A point counts as unstable when sigma > SIGMA_MIN: a neutral
mode, which oscillates, fits |sigma| of a few 0.01 over the config's t_end = 6; the slowest
growth above a threshold in the study is ten times that. Michell's threshold for the ring is Tw = sqrt(3)/Gamma: the table says, for each Gamma,
the largest twist found stable and the smallest found unstable, and whether the threshold
lies between them.
"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt, strand  # noqa: E402

T0 = 0.2  # s: after the start-up of the rod's motion from rest
A_LINEAR = 1e-2
SIGMA_MIN = 0.2


def growth(point):
    """The growth rate sigma of one point's diagnostics (nan without them or a linear regime)."""
    try:
        d = strand.load(point).diagnostics
    except ValueError:  # the point wrote no output
        return math.nan
    if not d:
        return math.nan
    t, a = d["t"], d["kappa_max"] - d["kappa_min"]
    start = np.searchsorted(t, T0)
    past = np.nonzero(a[start:] > A_LINEAR)[0]
    end = start + past[0] if len(past) else len(t)
    if end - start < 5 or (a[start:end] <= 0).any():
        return math.nan
    return np.polyfit(t[start:end], np.log(a[start:end]), 1)[0]


def main(argv=None):
    parser = fs.parser(__doc__, "folder for michell.png and michell.md (default: the sweep's figures/)")
    parser.add_argument("sweep", metavar="SWEEP_DIR", help="the sweep's folder (holds sweep.csv)")
    args = parser.parse_args(argv)
    name = args.title or fs.run_name(args.sweep)
    with open(os.path.join(args.sweep, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows or "model.gamma" not in rows[0] or "model.link" not in rows[0]:
        fs.fail("plot_michell", f"{name}/sweep.csv: not a sweep over model.gamma and model.link")
    series = {}
    for r in rows:
        sigma = growth(os.path.join(args.sweep, r["point"]))
        series.setdefault(float(r["model.gamma"]), []).append((float(r["model.link"]), sigma))

    out = fs.out_dir(args, args.sweep)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    table = ["| Γ | threshold √3/Γ | largest stable Tw | smallest unstable Tw | threshold between |", "|---|---|---|---|---|"]
    for (gamma, points), colour in zip(sorted(series.items()), fs.COLOURS):
        points.sort()
        tw = np.array([p[0] for p in points])
        sigma = np.array([p[1] for p in points])
        unstable = sigma > SIGMA_MIN
        threshold = math.sqrt(3.0) / gamma
        ax.plot(tw, sigma, "-", color=colour, lw=0.8)
        ax.plot(tw[unstable], sigma[unstable], "o", color=colour, label=f"Γ = {gamma:g}")
        ax.plot(tw[~unstable], sigma[~unstable], "o", color=colour, mfc="none")
        ax.axvline(threshold, color=colour, ls="--", lw=0.8)
        stable_tw = tw[~unstable].max() if (~unstable).any() else math.nan
        unstable_tw = tw[unstable].min() if unstable.any() else math.nan
        between = stable_tw < threshold < unstable_tw and not (tw[unstable] < threshold).any()
        table.append(f"| {gamma:g} | {threshold:.3f} | {stable_tw:g} | {unstable_tw:g} | {'yes' if between else 'no'} |")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("twist Tw (model.link)")
    ax.set_ylabel("growth rate σ of κ_max − κ_min")
    ax.set_title(f"{name}: Michell instability of a twisted ring\n(filled: σ > {SIGMA_MIN:g}; dashed: √3/Γ)")
    ax.legend()
    fs.save(fig, os.path.join(out, "michell.png"))
    source = f"Written by share/plot/plot_michell.py from {fs.run_name(args.sweep)}/sweep.csv"
    text = source + f" (σ > {SIGMA_MIN:g}: unstable).\n\n" + "\n".join(table) + "\n"
    with open(os.path.join(out, "michell.md"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
