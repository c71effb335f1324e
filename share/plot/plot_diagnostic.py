#!/usr/bin/python3
"""One diagnostics.csv column against t for one or more runs, on one axes: the closure residual
(or any positive residual) on a log axis, a run's invariant (run.json invariant_drift) as
|q - q(0)| / |q(0)| on a log axis, anything else as it is.

    /usr/bin/python3 share/plot/plot_diagnostic.py runs/fig01 runs/fig01_n512=N=512 [--column closure]
                                                   [--out DIR] [--name closure] [--title NAME]

RUN_DIR[=LABEL] (label: the run's name). Writes DIR/NAME.png (NAME: the column; DIR: the first
run folder).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402

RESIDUALS = ("closure", "min_neck", "min_distance", "contact_distance")  # positive, spanning decades


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figure (default: the first run folder's figures/)")
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    ap.add_argument("--column", default="closure", help="the diagnostics.csv column (default closure)")
    ap.add_argument("--name", help="the figure's file name, without .png (default: the column)")
    a = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    kind = "lines"
    for spec in a.runs:
        run, label = fs.split_label(spec)
        loaded = fs.load("plot_diagnostic", run)
        d = loaded.diagnostics
        if a.column not in d:
            fs.fail("plot_diagnostic", f"{fs.run_name(run)} has no diagnostic {a.column!r} (it has {', '.join(list(d)[1:])})")
        if a.column in loaded.meta.get("invariant_drift", {}):
            kind = "invariant"
            fs.relative_deviation(ax, d["t"], d[a.column], label=label)
        elif a.column in RESIDUALS:
            kind = "residual"
            fs.log_positive(ax, d["t"], d[a.column], label=label)
        else:
            ax.plot(d["t"], d[a.column], ".-", ms=3, lw=0.9, label=label)
    what = f"{fs.symbol(a.column)}: |q - q(0)| / |q(0)|" if kind == "invariant" else fs.symbol(a.column)
    ax.set_xlabel(fs.symbol("t"))
    ax.set_ylabel("relative deviation" if kind == "invariant" else fs.symbol(a.column))
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    name = a.title or fs.run_name(fs.split_label(a.runs[0])[0])
    ax.set_title(f"{name}: {what} against t", fontsize=10)
    out = fs.out_dir(a, fs.split_label(a.runs[0])[0])
    return [fs.save(fig, os.path.join(out, (a.name or a.column) + ".png"))]


if __name__ == "__main__":
    main()
