#!/usr/bin/python3
"""The Fourier spectrum |f_k| of a point field against k at one time, for one or more runs: how
well N resolves the field (an under-resolved start has a tail that does not fall to round-off).

    /usr/bin/python3 share/plot/plot_spectrum.py runs/fig01 runs/fig01_n512=N=512 [--field kappa] [--time 0]
                                                 [--out DIR] [--name spectrum] [--title NAME]

RUN_DIR[=LABEL] (label: the run's name). |f_k| = |sum_j f_j e^{-2 pi i jk/N}| / N of the snapshot
nearest to --time (each curve of it), k = 0 .. N/2, on a log axis; the dotted line marks the
kernel's spectral-tail band k > 3N/8 of each run. Writes DIR/NAME.png (DIR: the first run folder).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figure (default: the first run folder's figures/)")
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    ap.add_argument("--field", default="kappa", help="the point field (default kappa)")
    ap.add_argument("--time", type=float, default=0.0, help="the snapshot nearest to this t (default 0)")
    ap.add_argument("--name", default="spectrum", help="the figure's file name, without .png")
    a = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6.8, 4.4), constrained_layout=True)
    times = []
    for r, spec in enumerate(a.runs):
        run, label = fs.split_label(spec)
        snaps = fs.load("plot_spectrum", run).snapshots
        if not len(snaps):
            fs.fail("plot_spectrum", f"no snapshots in {fs.run_name(run)}")
        t, s = snaps.at(a.time)
        if a.field not in s:
            fs.fail("plot_spectrum", f"{fs.run_name(run)} has no point field {a.field!r}")
        times.append(t)
        curve = s["curve"] if "curve" in s else np.zeros(len(s[a.field]))
        for c in np.unique(curve):
            f = s[a.field][curve == c]
            amp = np.abs(np.fft.rfft(f)) / len(f)
            k = np.arange(len(amp))
            keep = amp > 0
            text = label if len(np.unique(curve)) == 1 else f"{label}, curve {int(c)}"
            line, = ax.semilogy(k[keep], amp[keep], ".", ms=2.5, label=text if "N =" in text else f"{text} (N = {len(f)})")
        ax.axvline(3 * len(f) / 8, color=line.get_color(), ls=":", lw=0.8)
    ax.set_xlabel(r"wavenumber $k$")
    ax.set_ylabel(f"|{fs.symbol(a.field)}" + r"$_k$|")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    span = f"t = {min(times):.3g}" if max(times) == min(times) else f"t = {min(times):.3g} to {max(times):.3g}"
    name = a.title or fs.run_name(fs.split_label(a.runs[0])[0])
    ax.set_title(f"{name}: spectrum of {fs.symbol(a.field)} at {span} (dotted: k = 3N/8)", fontsize=10)
    out = fs.out_dir(a, fs.split_label(a.runs[0])[0])
    return [fs.save(fig, os.path.join(out, a.name + ".png"))]


if __name__ == "__main__":
    main()
