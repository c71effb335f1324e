#!/usr/bin/python3
"""Max distance between the interfaces of two vortex_sheet runs at one output time.

    /usr/bin/python3 plugins/vortex_sheet/compare_runs.py RUN_A RUN_B [--t 1.0]

Both runs use the equal-arclength parameter alpha with the same anchor convention (T(0) = 0),
so points are compared at equal alpha; with different N the finer run is subsampled onto the
coarser grid (N must divide). Prints max |X_a - X_b| and max |gamma_a - gamma_b|, |kappa_a - kappa_b|.
"""
import argparse
import csv
import os
import re

import numpy as np


def snapshot(run, t):
    with open(os.path.join(run, "snapshots.pvd")) as f:
        snaps = [(float(m.group(1)), m.group(2)) for m in re.finditer(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read())]
    ts, path = min(snaps, key=lambda s: abs(s[0] - t))
    with open(os.path.join(run, path.replace(".vtp", ".csv"))) as f:
        rows = list(csv.DictReader(f))
    return ts, {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--t", type=float, default=1.0)
    args = p.parse_args()
    ta, a = snapshot(args.a, args.t)
    tb, b = snapshot(args.b, args.t)
    na, nb = len(a["x"]), len(b["x"])
    if na > nb:
        a = {k: v[:: na // nb] for k, v in a.items()}
    elif nb > na:
        b = {k: v[:: nb // na] for k, v in b.items()}
    dx = np.hypot(a["x"] - b["x"], a["y"] - b["y"]).max()
    print(f"t = {ta:g} / {tb:g}, N = {na} / {nb}: max|dX| = {dx:.3e}, max|dgamma| = "
          f"{np.abs(a['gamma'] - b['gamma']).max():.3e}, max|dkappa| = {np.abs(a['kappa'] - b['kappa']).max():.3e}")


if __name__ == "__main__":
    main()
