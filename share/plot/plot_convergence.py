#!/usr/bin/python3
"""Error against the time step from `runner scan-dt --json` files: one line per file (a scheme,
a formulation), the stable trials' relative difference from the scan's reference run (the error
scan-dt measures) against dt on log-log axes, each with its fitted slope, and slope guides.

    runner scan-dt --model curvature2d --config share/configs/fig06.toml --set time.scheme=sbdf2 --json sbdf2.json
    /usr/bin/python3 share/plot/plot_convergence.py sbdf2.json sbdf4.json=SBDF4 [--out DIR] [--name convergence]
                                                    [--title NAME]

JSON[=LABEL]: the label defaults to the file's scheme (and formulation). Writes DIR/NAME.png
(DIR: the first file's folder). The observed order is the least-squares slope of log error
against log dt over the three smallest dt with an error above 1e-10 (below it the reference's own
time error and round-off dominate; larger dt are not yet asymptotic); the guides have slopes 1 to
4, the dotted line is the scan's tolerance.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402

FLOOR = 1e-10  # below this the error is the reference's round-off and the filter's, not dt's


def series(scan):
    """(dt, error) of the stable trials with an error above zero, sorted by dt."""
    pts = sorted((t["dt"], t["difference"]) for t in scan["trials"]
                 if t.get("stable") and t.get("difference") and t["difference"] > 0)
    return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])


def slope(dt, err):
    keep = np.nonzero(err > FLOOR)[0][:3]
    return np.polyfit(np.log(dt[keep]), np.log(err[keep]), 1)[0] if len(keep) >= 2 else float("nan")


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figure (default: the first file's)")
    ap.add_argument("scans", nargs="+", metavar="JSON[=LABEL]")
    ap.add_argument("--name", default="convergence", help="the figure's file name, without .png")
    a = ap.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    lo, tol = [], None  # the smallest dt and error of each series
    for spec in a.scans:
        path, _, label = spec.partition("=")
        scan = fs.read_scan(path)
        dt, err = series(scan)
        if not len(dt):
            fs.fail("plot_convergence", f"{os.path.basename(path)}: no stable trial with an error above 0")
        label = label or scan["scheme"] + (f" ({scan['formulation']})" if scan.get("formulation") else "")
        ax.loglog(dt, err, "o-", ms=4, label=f"{label}: order {slope(dt, err):.2f}")
        lo.append((dt[0], err.min()))
        tol = scan.get("tolerance", tol)
    x0, y0 = min(x for x, _ in lo), min(y for _, y in lo)
    for order in (1, 2, 3, 4):
        fs.slope_guide(ax, x0, y0 / 3, order, label=f"$\\Delta t^{order}$")
    if tol:
        ax.axhline(tol, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel(r"time step $\Delta t$")
    ax.set_ylabel("relative error against the reference run")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7)
    first = fs.read_scan(a.scans[0].partition("=")[0])
    name = a.title or f"{first['model']}, N = {first['N']}, t = {first.get('t0', 0):g} to {first['t_end']:g}"
    ax.set_title(f"{name}: error against " + r"$\Delta t$" + (f" (dotted: tolerance {tol:g})" if tol else ""),
                 fontsize=9)
    out = fs.out_dir(a, os.path.dirname(os.path.abspath(a.scans[0].partition("=")[0])), figures=False)
    return [fs.save(fig, os.path.join(out, a.name + ".png"))]


if __name__ == "__main__":
    main()
