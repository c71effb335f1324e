#!/usr/bin/python3
"""3-D curve snapshots of a strand run folder: three projections and a 3-D view of every
snapshot, and kappa, kappa1, kappa2 (when present) against arclength for the last snapshot.

    /usr/bin/python3 share/plot/plot3d.py RUN_DIR [RUN_DIR ...]     # writes RUN_DIR/curves3d.png,
                                                                    # RUN_DIR/kappa.png
    /usr/bin/python3 share/plot/plot3d.py --overlay OUT.png FIELD RUN_DIR[=LABEL] ...
        # FIELD (e.g. kappa) of each run's last snapshot against arclength, on one axes (Fig. 13)
(Debian's /usr/bin/python3 has numpy and matplotlib; the pyenv python3 on PATH may not.)
Each snapshot is snapshots/snap_NNNNNN.csv with columns curve,x,y,z,<point fields>.
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    return d


def arclength(d):
    x = np.array([d["x"], d["y"], d["z"]])
    seg = np.linalg.norm(np.diff(np.concatenate([x, x[:, :1]], axis=1), axis=1), axis=0)
    return np.concatenate([[0.0], np.cumsum(seg)[:-1]])


def plot_run(run):
    snaps = sorted(glob.glob(os.path.join(run, "snapshots", "snap_*.csv")))
    if not snaps:
        sys.exit(f"plot3d: no snapshots in {run}/snapshots")
    fig = plt.figure(figsize=(14, 4))
    axes = [fig.add_subplot(1, 4, i + 1) for i in range(3)] + [fig.add_subplot(1, 4, 4, projection="3d")]
    colors = plt.cm.viridis(np.linspace(0, 1, len(snaps)))
    for path, c in zip(snaps, colors):
        d = load(path)
        for ax, (i, j) in zip(axes[:3], [("x", "y"), ("x", "z"), ("y", "z")]):
            ax.plot(np.append(d[i], d[i][0]), np.append(d[j], d[j][0]), color=c, lw=0.8)
            ax.set_xlabel(i)
            ax.set_ylabel(j)
            ax.set_aspect("equal", adjustable="datalim")
        axes[3].plot(np.append(d["x"], d["x"][0]), np.append(d["y"], d["y"][0]), np.append(d["z"], d["z"][0]),
                     color=c, lw=0.8)
    fig.suptitle(f"{run}: {len(snaps)} snapshots (dark = early)")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "curves3d.png"), dpi=120)
    plt.close(fig)

    d = load(snaps[-1])
    s = arclength(d)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name in ("kappa", "kappa1", "kappa2", "tau"):
        if name in d.dtype.names:
            ax.plot(s, d[name], label=name)
    ax.set_xlabel("arclength s")
    ax.legend()
    ax.set_title(f"{run}: last snapshot {os.path.basename(snaps[-1])}")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "kappa.png"), dpi=120)
    plt.close(fig)
    print(f"wrote {run}/curves3d.png, {run}/kappa.png")


def overlay(out, field, runs):
    fig, ax = plt.subplots(figsize=(7, 4))
    for spec in runs:
        run, _, label = spec.partition("=")
        snaps = sorted(glob.glob(os.path.join(run, "snapshots", "snap_*.csv")))
        if not snaps:
            sys.exit(f"plot3d: no snapshots in {run}/snapshots")
        d = load(snaps[-1])
        ax.plot(arclength(d), d[field], label=label or run)
    ax.set_xlabel("arclength s")
    ax.set_ylabel(field)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] == "--overlay":
        if len(sys.argv) < 5:
            sys.exit(__doc__)
        overlay(sys.argv[2], sys.argv[3], sys.argv[4:])
    else:
        for r in sys.argv[1:]:
            plot_run(r)
