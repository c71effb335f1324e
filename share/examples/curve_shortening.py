"""Curve shortening of a plane curve, driven from Python and plotted (in a notebook: inline).

A three-lobed curve r = 1 + 0.25 cos 3 theta, given as numpy points equally spaced in theta
(not in arclength: the kernel interpolates and reparametrises them), shrinks by
X_t = kappa n: it rounds and vanishes at t = A0 / (2 pi) = 0.516 (Gage-Hamilton-Grayson). The
callback collects the curves; the diagnostics give L(t) and the area, which for any simple
closed curve falls at exactly dA/dt = -2 pi: the figure shows both, the script prints the rate.

    PYTHONPATH=build/python /usr/bin/python3 share/examples/curve_shortening.py --output runs/examples
    # its run in runs/examples/curve_shortening/, the figure in runs/examples/curve_shortening/figures/curve_shortening.png
"""
import matplotlib.pyplot as plt
import numpy as np

import strand
from example_common import run_folder, save_figure

run = run_folder(__file__, __doc__)
a = 2 * np.pi * np.arange(128) / 128
r = 1 + 0.25 * np.cos(3 * a)
points = np.column_stack([r * np.cos(a), r * np.sin(a)])
sim = strand.Simulation("curvature2d", config={
    "grid": {"N": 128, "period": 2 * np.pi},
    "time": {"dt": 2e-4, "t_end": 0.45, "scheme": "sbdf4"},
    "output": {"every": 0.05},
    "curve": {"points": points},
}, output=run)
shapes = []
sim.run(every=0.05, callback=lambda t, d, curves: shapes.append((t, curves[0].points)))

t, length, area = (sim.diagnostics[k] for k in ("t", "L", "area"))
rate = np.polyfit(t, area, 1)[0]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
for ti, p in shapes:
    ax.plot(*np.vstack([p, p[:1]])[:, :2].T, color=plt.cm.viridis(ti / t[-1]), lw=1)
ax.plot(*np.vstack([points, points[:1]]).T, "k.", ms=2, label="the numpy points")
ax.set_aspect("equal")
ax.set_title("X_t = kappa n, every 0.05")
ax.legend(loc="lower right")
bx.plot(t, length, label="L")
bx.plot(t, area, label=f"area (slope {rate:.6f}; exact -2 pi = {-2 * np.pi:.6f})")
bx.set_xlabel("t")
bx.legend()
figure = save_figure(fig, run)
print(f"area rate {rate:.8f} (exact {-2 * np.pi:.8f}); figure {figure}")
