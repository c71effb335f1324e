#!/usr/bin/python3
"""Work-precision figure and summary from share/bench/bench_work_precision's CSV.

    build/bin/bench_work_precision > share/report/work_precision.csv
    /usr/bin/python3 share/plot/plot_work_precision.py share/report/work_precision.csv [--out DIR]

Writes into DIR (default: the CSV's folder): work_precision.png (per case: error at t_end against wall time and
against right-hand-side evaluations, one line per method) and work_precision.md (the table and
the issue-11 targets: fig06 right-hand sides at 1e-6 against the best SBDF4; fig12 wall time at
1e-6 against the best fixed-step run and the Cartesian rk4; fig09 adaptive against the
configured SBDF2 run at its accuracy).
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in ("parameter", "error", "wall_seconds"):
            r[key] = float(r[key])
        for key in ("rhs_evaluations", "steps", "rejected_steps"):
            r[key] = int(r[key])
    return rows


def cheapest(rows, methods, target, cost):
    """The run of the given methods with error <= target and the least cost, or None."""
    ok = [r for r in rows if r["method"] in methods and r["error"] <= target]
    return min(ok, key=lambda r: r[cost]) if ok else None


def describe(r):
    return f"{r['method']} ({r['parameter']:g}): error {r['error']:.2e}, {r['wall_seconds']:.3f} s, " \
           f"{r['rhs_evaluations']} rhs"


def targets(rows):
    out = []
    adaptive = {"ark324-adaptive", "ark436-adaptive"}
    f06 = [r for r in rows if r["case"] == "fig06"]
    if f06:
        a, f = cheapest(f06, adaptive, 1e-6, "rhs_evaluations"), cheapest(f06, {"sbdf4"}, 1e-6, "rhs_evaluations")
        if a and f:
            out.append(f"- fig06, error <= 1e-6: adaptive {describe(a)}; best SBDF4 {describe(f)}: "
                       f"**{f['rhs_evaluations'] / a['rhs_evaluations']:.1f}x** fewer right-hand sides (target 5x)")
    f12 = [r for r in rows if r["case"] == "fig12"]
    if f12:
        a = cheapest(f12, adaptive, 1e-6, "wall_seconds")
        f = cheapest(f12, {"sbdf4", "sbdf2"}, 1e-6, "wall_seconds")
        c = cheapest(f12, {"cartesian-rk4"}, 1e-6, "wall_seconds")
        if a and f:
            out.append(f"- fig12, error <= 1e-6: adaptive {describe(a)}; best fixed step {describe(f)}: "
                       f"wall-time ratio fixed / adaptive **{f['wall_seconds'] / a['wall_seconds']:.2f}** (target > 1)")
        cart = [r for r in f12 if r["method"] == "cartesian-rk4"]
        if a and c:
            out.append(f"- fig12: Cartesian {describe(c)} (error against its own run at half the step): "
                       f"**{c['wall_seconds'] / a['wall_seconds']:.1f}x** the adaptive wall time (target 10x)")
        elif a and cart:
            c = min(cart, key=lambda r: r["wall_seconds"])
            out.append(f"- fig12: no Cartesian run reached 1e-6; the cheapest, {describe(c)} (against its own run at "
                       f"half the step), took {c['wall_seconds'] / a['wall_seconds']:.1f}x the adaptive wall time")
    f09 = [r for r in rows if r["case"] == "fig09"]
    base = [r for r in f09 if r["method"] == "sbdf2" and r["parameter"] == 1.25e-4]
    if base and not math.isnan(base[0]["error"]):
        a = cheapest(f09, adaptive, base[0]["error"], "wall_seconds")
        if a:
            out.append(f"- fig09 to t = 1.4: configured {describe(base[0])}; adaptive at that accuracy "
                       f"{describe(a)}: wall-time ratio SBDF2 / adaptive **{base[0]['wall_seconds'] / a['wall_seconds']:.2f}** "
                       "(target > 1)")
        else:
            out.append(f"- fig09: no adaptive run reached the configured SBDF2 run's error {base[0]['error']:.2e}")
    return out


def main(argv=None):
    ap = fs.parser(__doc__, "folder for work_precision.png and .md (default: the CSV's)")
    ap.add_argument("csv", nargs="?", default="share/report/work_precision.csv",
                    help="bench_work_precision's output (default: share/report/work_precision.csv)")
    a = ap.parse_args(argv)
    path = a.csv
    rows = read(path)
    cases = sorted({r["case"] for r in rows}, key=["fig06", "fig12", "fig09"].index)
    fig, axes = plt.subplots(len(cases), 2, figsize=(10, 3.6 * len(cases)), squeeze=False, constrained_layout=True)
    for row_axes, case in zip(axes, cases):
        runs = [r for r in rows if r["case"] == case and not math.isnan(r["error"]) and r["error"] > 0]
        for method in sorted({r["method"] for r in runs}):
            pts = sorted((r for r in runs if r["method"] == method), key=lambda r: r["rhs_evaluations"])
            for ax, key in zip(row_axes, ("wall_seconds", "rhs_evaluations")):
                ax.loglog([r[key] for r in pts], [r["error"] for r in pts], "o-", label=method)
        for ax, label in zip(row_axes, ("wall time [s]", "right-hand-side evaluations")):
            ax.set_xlabel(label)
            ax.set_ylabel("error at t_end (accuracy columns)")
            ax.set_title(f"{a.title + ': ' if a.title else ''}{case}")
            ax.grid(True, which="both", alpha=0.3)
        row_axes[0].legend(fontsize=8)
    out_dir = fs.out_dir(a, os.path.dirname(os.path.abspath(path)), figures=False)
    fs.save(fig, os.path.join(out_dir, "work_precision.png"))
    lines = ["# Work-precision (issue 11)", "",
             f"Generated by `share/plot/plot_work_precision.py {os.path.basename(path)}` from "
             "`build/bin/bench_work_precision` (do not edit by hand). Error: the largest relative "
             "difference of the model's accuracy columns (L, kappa_max) at t_end from the reference "
             "run, as scan-dt measures it.", "", "![](work_precision.png)", "", "## Targets", ""]
    lines += targets(rows) or ["- (no case had runs at the target accuracy)"]
    lines += ["", "## Runs", "", "| case | method | dt or rtol | error | wall [s] | rhs | steps | rejected |",
              "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['method']} | {r['parameter']:g} | {r['error']:.3e} | "
                     f"{r['wall_seconds']:.3f} | {r['rhs_evaluations']} | {r['steps']} | {r['rejected_steps']} |")
    with open(os.path.join(out_dir, "work_precision.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
