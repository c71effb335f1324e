#!/usr/bin/python3
"""The plot scripts on tiny output folders (registered with CTest by tests/CMakeLists.txt):
plot2d.py on a curvature2d run, plot3d.py (default figures, --gallery, --history, --overlay) on
a curvature3d run, plot_sheet.py on a vortex_sheet run. Each must write every figure it
promises, and no title may carry the run folder's path, only the run's name.

    /usr/bin/python3 share/plot/test_plots.py RUNNER SCRATCH_DIR
"""
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot2d  # noqa: E402
import plot3d  # noqa: E402
import plot_sheet  # noqa: E402

TITLES = []
_savefig = Figure.savefig


def _savefig_recording_titles(fig, *args, **kwargs):
    TITLES.extend(ax.get_title() for ax in fig.axes)
    if fig._suptitle is not None:
        TITLES.append(fig._suptitle.get_text())
    return _savefig(fig, *args, **kwargs)


Figure.savefig = _savefig_recording_titles


def run(runner, model, out, *sets):
    cmd = [runner, "-q", "--model", model, "--output", out, "--overwrite"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)


def require_figures(folder, names):
    for name in names:
        path = os.path.join(folder, name)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            sys.exit(f"error: {path} was not written")


def main():
    runner, scratch = sys.argv[1], os.path.abspath(sys.argv[2])
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)

    plane = os.path.join(scratch, "plane")
    run(runner, "curvature2d", plane, "grid.N=32", "time.t_end=0.02", "output.every=0.005")
    plot2d.main([plane])
    require_figures(plane, ["plane_curves.png", "plane_kappa.png", "plane_history.png"])

    space = os.path.join(scratch, "space")
    run(runner, "curvature3d", space, "grid.N=128", "time.t_end=0.02", "time.dt=0.001", "output.every=0.01")
    plot3d.main([space, "--gallery", "0,0.02", "--history", "L,closure"])
    require_figures(space, ["curves3d.png", "kappa.png", "gallery.png", "history.png"])
    plot3d.main(["--overlay", os.path.join(scratch, "overlay.png"), "kappa", space + "=label", space])
    require_figures(scratch, ["overlay.png"])

    sheet = os.path.join(scratch, "sheet")
    run(runner, "vortex_sheet", sheet, "grid.N=64", "time.t_end=0.002", "time.dt=0.001", "output.every=0.001")
    plot_sheet.main([sheet])
    require_figures(sheet, ["fig09_interface.png", "fig10_gamma.png", "fig11_kappa.png", "diagnostics.png",
                            "min_neck.png"])

    with_path = [t for t in TITLES if scratch in t]
    if with_path:
        sys.exit(f"error: titles carry the run folder's path: {with_path}")
    print(f"ok: every figure written, {len(TITLES)} titles without a path")


if __name__ == "__main__":
    main()
