#!/usr/bin/python3
"""Max distance between the interfaces of two vortex_sheet runs at one output time.

    /usr/bin/python3 plugins/vortex_sheet/compare_runs.py RUN_A RUN_B [--t 1.0]

Both runs use the equal-arclength parameter alpha with the same anchor convention (T(0) = 0),
so points are compared at equal alpha; with different N the finer run is subsampled onto the
coarser grid (N must divide). Prints max |X_a - X_b| and max |gamma_a - gamma_b|, |kappa_a - kappa_b|.

The runs are read with strand.load (the strand package); share/repro/sec73.py imports `compare`.
"""
import argparse
import math
import os
import sys

try:  # installed, on PYTHONPATH, or by share/setup.sh's .pth
    import strand
except ImportError:  # the checkout's own build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                    "build", "python"))
    import strand


def snapshot(run, t):
    """(time, {column: array}) of the snapshot of `run` nearest to time t."""
    snaps = strand.load(run).snapshots
    if not len(snaps):
        raise ValueError(f"no snapshots in {run}")
    s = snaps.at(t)
    return s.t, s.columns


def compare(run_a, run_b, t=1.0):
    """Differences at equal alpha of the snapshots nearest to t: dict with t_a, t_b, n_a, n_b,
    dX (max |X_a - X_b|), dgamma, dkappa (max abs differences)."""
    ta, a = snapshot(run_a, t)
    tb, b = snapshot(run_b, t)
    na, nb = len(a["x"]), len(b["x"])
    if max(na, nb) % min(na, nb):
        raise ValueError(f"N = {na} and {nb}: one must divide the other")
    sa, sb = max(1, na // nb), max(1, nb // na)
    a = {k: v[::sa] for k, v in a.items()}
    b = {k: v[::sb] for k, v in b.items()}

    def maxdiff(key):
        return max(abs(p - q) for p, q in zip(a[key], b[key]))

    dx = max(math.hypot(xa - xb, ya - yb) for xa, ya, xb, yb in zip(a["x"], a["y"], b["x"], b["y"]))
    return {"t_a": ta, "t_b": tb, "n_a": na, "n_b": nb, "dX": dx, "dgamma": maxdiff("gamma"), "dkappa": maxdiff("kappa")}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--t", type=float, default=1.0)
    args = p.parse_args()
    c = compare(args.a, args.b, args.t)
    print(f"t = {c['t_a']:g} / {c['t_b']:g}, N = {c['n_a']} / {c['n_b']}: max|dX| = {c['dX']:.3e}, max|dgamma| = "
          f"{c['dgamma']:.3e}, max|dkappa| = {c['dkappa']:.3e}")


if __name__ == "__main__":
    main()
