"""The antiparallel vortex pair (klein_majda, the paper's Sec. 7.6) approaching itself: the
distance between the two filaments, measured from the curves the callback gets.

Two perturbed, counter-rotating filaments along z (circulations +1 and -1) at N = 128: the
callback takes the filaments' points at every diagnostics row and records the least distance
between them and where along z it is. The pair's perturbations grow and the filaments close in
(the default experiment, N = 1024, runs on to t = 0.79, where they meet); here to t = 0.3.

    PYTHONPATH=build/python /usr/bin/python3 share/examples/vortex_pair.py --output runs/examples
    # its run in runs/examples/vortex_pair/, the figure in runs/examples/vortex_pair/figures/vortex_pair.png
"""
import matplotlib.pyplot as plt
import numpy as np

import strand
from example_common import run_folder, save_figure

run = run_folder(__file__, __doc__)
t, distance, where = [], [], []


def record(ti, d, curves):
    a, b = curves[0].points, curves[1].points
    gaps = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    i, j = np.unravel_index(np.argmin(gaps), gaps.shape)
    t.append(ti)
    distance.append(gaps[i, j])
    where.append(0.5 * (a[i, 2] + b[j, 2]))


sim = strand.Simulation("klein_majda", set={"grid.N": 128, "time.t_end": 0.3, "time.dt": 0.005}, output=run)
print(repr(sim))
sim.run(every=0.01, callback=record)
print(repr(sim))
print(f"least distance {distance[0]:.4f} at t = 0, {distance[-1]:.4f} at t = {t[-1]:g}")
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
ax.plot(t, distance, lw=2)
ax.set_xlabel("t")
ax.set_ylabel("least distance between the filaments")
for c, curve in enumerate(sim.curves):
    bx.plot(curve.points[:, 0], curve.points[:, 2], color=f"C{c}", label=f"{curve.name}, t = {sim.t:g}")
bx.set_xlabel("x")
bx.set_ylabel("z")
bx.legend(fontsize=8)
figure = save_figure(fig, run)
print(f"figure {figure}")
