#!/usr/bin/python3
"""Every plot script of share/plot/ on tiny runs (registered with CTest by tests/CMakeLists.txt):
plot2d.py on curvature2d and area_preserving2d runs, plot3d.py (default figures, --gallery,
--history, --overlay) on curvature3d and kirchhoff runs, plot_sheet.py on a vortex_sheet run,
plot_spectrum.py and plot_diagnostic.py on the 2-D runs, plot_convergence.py and plot_dt_max.py
on two scan-dt JSON files, plot_michell.py on a two-point sweep, plot_work_precision.py on a
two-row CSV, and (with --module: the strand Python module is on PYTHONPATH) plot_stability.py;
with --hdf5 (a build with HDF5 output) plot2d.py on the curvature2d run written as run.h5 must
draw the same pixels as from its .vtp files. Each must write every figure it promises, into
RUN_DIR/figures/ unless --out says otherwise, leaving the run folder's own files as they were
(a rerun of the run clears figures/); every axes that shows data has both axis labels; no
title carries the scratch folder's path or a snapshot file name, only the run's name; and every
script's --help prints its usage and exits 0.

    /usr/bin/python3 share/plot/test_plots.py RUNNER SCRATCH_DIR [--module] [--hdf5]
"""
import contextlib
import io
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plot2d  # noqa: E402
import plot3d  # noqa: E402
import plot_convergence  # noqa: E402
import plot_diagnostic  # noqa: E402
import plot_dt_max  # noqa: E402
import plot_michell  # noqa: E402
import plot_sheet  # noqa: E402
import plot_spectrum  # noqa: E402
import plot_stability  # noqa: E402
import plot_work_precision  # noqa: E402

SCRIPTS = [plot2d, plot3d, plot_convergence, plot_diagnostic, plot_dt_max, plot_michell, plot_sheet, plot_spectrum,
           plot_stability, plot_work_precision]
TITLES, UNLABELLED = [], []
_savefig = Figure.savefig


def _savefig_checking(fig, path, *args, **kwargs):
    TITLES.extend(ax.get_title() for ax in fig.axes)
    if fig._suptitle is not None:
        TITLES.append(fig._suptitle.get_text())
    for ax in fig.axes:
        if ax.get_label() != "<colorbar>" and ax.has_data() and not (ax.get_xlabel() and ax.get_ylabel()):
            UNLABELLED.append(f"{os.path.basename(str(path))}: {ax.get_title()!r}")
    return _savefig(fig, path, *args, **kwargs)


Figure.savefig = _savefig_checking


def run(runner, model, out, *sets, command=()):
    cmd = [runner, *command, "-q", "--model", model]
    cmd += ["--output", out, "--overwrite"] if not command else []
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def require(paths):
    for path in paths:
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            sys.exit(f"error: {path} was not written")


def main():
    runner, scratch = sys.argv[1], os.path.abspath(sys.argv[2])
    with_module, with_hdf5 = "--module" in sys.argv[3:], "--hdf5" in sys.argv[3:]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    for script in SCRIPTS:
        text = io.StringIO()
        with contextlib.redirect_stdout(text), contextlib.suppress(SystemExit):
            script.main(["--help"])
        if not text.getvalue().startswith("usage:") or "--out" not in text.getvalue():
            sys.exit(f"error: {script.__name__}.py --help printed no usage with --out")

    def at(*parts):
        return os.path.join(scratch, *parts)

    run(runner, "curvature2d", at("plane"), "grid.N=32", "time.t_end=0.02", "output.every=0.005")
    run(runner, "area_preserving2d", at("area"), "grid.N=32", "time.t_end=0.02", "output.every=0.005")
    own = {name: open(at("plane", name), "rb").read() for name in ("config.toml", "run.json", "diagnostics.csv",
                                                                    "snapshots.pvd")}
    written = plot2d.main([at("plane")])
    require(written + plot2d.main([at("area"), "--out", at("figs"), "--title", "ellipse"]))
    if {os.path.dirname(p) for p in written} != {at("plane", "figures")}:
        sys.exit(f"error: plot2d.py wrote {written}, not into the run's figures/")
    if any(open(at("plane", name), "rb").read() != text for name, text in own.items()):
        sys.exit("error: plotting changed a file of the run folder")
    if with_hdf5:
        run(runner, "curvature2d", at("plane_h5"), "grid.N=32", "time.t_end=0.02", "output.every=0.005",
            "output.format=hdf5")
        h5 = plot2d.main([at("plane_h5"), "--out", at("figs", "h5"), "--title", "plane", "--prefix", "plane"])
        for path in h5:
            from_vtp = os.path.join(at("plane", "figures"), os.path.basename(path))
            if not np.array_equal(matplotlib.image.imread(path), matplotlib.image.imread(from_vtp)):
                sys.exit(f"error: {os.path.basename(path)} from run.h5 differs from the one from the .vtp files")
    require(plot_spectrum.main([at("plane"), at("area") + "=ellipse", "--out", at("figs")]))
    require(plot_diagnostic.main([at("plane"), at("area"), "--out", at("figs")]))

    run(runner, "curvature3d", at("space"), "grid.N=128", "time.t_end=0.02", "time.dt=0.001", "output.every=0.01")
    require(plot3d.main([at("space"), "--gallery", "0,0.02", "--history", "L,closure"]))
    # A rerun of the run (here a shorter one) leaves no figure of the earlier one behind.
    run(runner, "curvature3d", at("space"), "grid.N=128", "time.t_end=0.01", "time.dt=0.001", "output.every=0.01")
    if os.path.exists(at("space", "figures")):
        sys.exit("error: a rerun of the run kept the earlier run's figures/")
    require(plot3d.main([at("space"), "--times", "2"]))
    require(plot3d.main(["--overlay", at("overlay.png"), "kappa", at("space") + "=label", at("space")]))
    run(runner, "kirchhoff", at("rod"), "time.t_end=0.02", "output.every=0.01")
    require(plot3d.main([at("rod"), "--out", at("figs", "rod"), "--history", "twist,link"]))
    require(plot_diagnostic.main([at("rod"), "--column", "link", "--out", at("figs")]))

    run(runner, "vortex_sheet", at("sheet"), "grid.N=64", "time.t_end=0.002", "time.dt=0.001", "output.every=0.001")
    require(plot_sheet.main([at("sheet"), "--compare", at("sheet")]))

    scans = []
    for scheme in ("sbdf2", "sbdf4"):
        scans.append(at(f"scan_{scheme}.json"))
        # A smooth ellipse (area_preserving2d's default): its stable trials have errors to plot; the
        # fig01 curve at N = 32 is stable only at the reference's own dt under the whole-run test.
        run(runner, "area_preserving2d", None, "grid.N=32", "time.t_end=0.05", "time.dt=0.0005",
            f"time.scheme={scheme}", command=("scan-dt", "--json", scans[-1], "--resolution", "0.2"))
    require(plot_convergence.main(scans + ["--out", at("figs")]))
    # A label with "=" in it, as the report's "U = κ, κ–L frenet".
    require(plot_dt_max.main(["U = κ, kappa-L=" + ",".join(scans), "--paper", "U = κ, kappa-L=32:0.001,64:0.0005",
                              "--out", at("figs")]))

    sweep = at("sweep")
    os.makedirs(sweep)
    with open(os.path.join(sweep, "sweep.csv"), "w") as f:
        f.write("point,model.gamma,model.link,status\np0000,1,0,completed\np0001,1,2,completed\n")
    for point, growth in (("p0000", 0.0), ("p0001", 1.0)):
        os.makedirs(os.path.join(sweep, point))
        with open(os.path.join(sweep, point, "diagnostics.csv"), "w") as f:
            f.write("t,kappa_max,kappa_min\n" + "".join(
                f"{0.1 * i:g},{1 + 1e-4 * 2.718281828 ** (growth * 0.1 * i):.12g},1\n" for i in range(40)))
    plot_michell.main([sweep])
    require([os.path.join(sweep, "figures", "michell.png")])

    wp = at("wp", "work_precision.csv")
    os.makedirs(os.path.dirname(wp))
    with open(wp, "w") as f:
        f.write("case,method,parameter,error,wall_seconds,rhs_evaluations,steps,rejected_steps\n"
                "fig06,sbdf2,0.001,1e-4,0.5,100,100,0\nfig06,sbdf2,0.0005,2.5e-5,1.0,200,200,0\n")
    plot_work_precision.main([wp])
    require([at("wp", "work_precision.png")])

    if with_module:
        require(plot_stability.main(["curvature2d", "vortex_sheet:" + os.path.join(HERE, "..", "configs", "fig09.toml"),
                                     "--out", at("figs")]))

    bad = [t for t in TITLES if scratch in t or "snap_" in t]
    if bad:
        sys.exit(f"error: titles carry the run folder's path or a snapshot file: {bad}")
    if UNLABELLED:
        sys.exit(f"error: axes without both axis labels: {UNLABELLED}")
    print(f"ok: every figure written, {len(TITLES)} titles without a path, every axes labelled")


if __name__ == "__main__":
    main()
