#!/usr/bin/python3
"""paraview_rod.py under ParaView's pvbatch, off-screen (registered with CTest, label paraview,
when pvbatch and xvfb-run are installed): a short kirchhoff run's snapshots.pvd opened by
ParaView's reader and rendered at two chosen times as a tube coloured by twist with a stripe
along N1 (images of the requested size, mostly not background, in many colours), and a run
without N1 refused with exit 2 and one line.

    /usr/bin/python3 share/plot/test_paraview_rod.py RUNNER SCRATCH_DIR
"""
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402
from pvbatch import pvbatch as run_pvbatch  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview_rod.py")


def pvbatch(*args):
    return run_pvbatch(SCRIPT, *args)


def main(runner, scratch):
    shutil.rmtree(scratch, ignore_errors=True)
    rod, curve = os.path.join(scratch, "rod"), os.path.join(scratch, "curve")
    subprocess.run([runner, "-q", "-m", "kirchhoff", "--set", "time.t_end=0.2", "--set", "output.every=0.1",
                    "-o", rod], check=True)
    done = pvbatch(rod, "--times", "0,0.2")
    assert done.returncode == 0, done.stderr
    figures = os.path.join(rod, "figures")
    with open(os.path.join(figures, "rod_paraview.txt")) as f:
        listing = [line.split() for line in f.read().splitlines()]
    assert [row[0] for row in listing] == ["rod_paraview_0.png", "rod_paraview_1.png"], listing
    assert [float(row[3]) for row in listing] == [0.0, 0.2], listing
    for name, *_ in listing:
        image = matplotlib.image.imread(os.path.join(figures, name))[:, :, :3]
        assert image.shape[:2] == (700, 900), image.shape
        drawn = np.any(image < 0.95, axis=2).mean()  # the background is white
        colours = len(np.unique((image * 255).astype(np.uint8).reshape(-1, 3), axis=0))
        assert 0.05 < drawn < 0.9, f"{name}: {drawn:.3f} of the pixels drawn"
        assert colours > 200, f"{name}: {colours} colours (a tube shaded and coloured by twist has many)"

    subprocess.run([runner, "-q", "-m", "curvature2d", "--set", "time.t_end=0.01", "-o", curve], check=True)
    refused = pvbatch(curve)
    assert refused.returncode == 2, (refused.returncode, refused.stderr)
    lines = [line for line in refused.stderr.splitlines() if line.startswith("paraview_rod:")]
    assert len(lines) == 1 and "no N1 point data" in lines[0], refused.stderr
    print("paraview_rod.py: 2 renderings of the rod checked, a 2-D run refused")


if __name__ == "__main__":
    main(*sys.argv[1:3])
