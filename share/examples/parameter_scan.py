"""A parameter scan in one process: the time step of every IMEX scheme on the shrinking circle.

A circle of radius 1 shrinking by X_t = kappa n has L(t) = 2 pi sqrt(1 - 2t) exactly. Each
scheme runs at five time steps to t = 0.25 (one Simulation per run, all in this process);
the error of L against the exact value gives the observed order of each scheme, printed and
plotted on log-log axes.

    PYTHONPATH=build/python /usr/bin/python3 share/examples/parameter_scan.py --output runs/examples
    # its run in runs/examples/parameter_scan/, the figure in runs/examples/parameter_scan/figures/parameter_scan.png
"""
import matplotlib.pyplot as plt
import numpy as np

import strand
from example_common import run_folder, save_figure

run = run_folder(__file__, __doc__)
t_end = 0.25
steps = 0.005 / 2.0 ** np.arange(5)  # each divides t_end
fig, ax = plt.subplots(figsize=(6, 4.5))
for scheme in ("sbdf1", "sbdf2", "sbdf3", "sbdf4", "cnab2"):
    errors = []
    for dt in steps:
        sim = strand.Simulation("curvature2d", config={
            "grid": {"N": 32, "period": 2 * np.pi},
            "time": {"dt": dt, "t_end": t_end, "scheme": scheme},
            "output": {"every": t_end},
            # kappa L = 2 pi holds only to the scheme's error here: the closure gap is that error.
            "run": {"closure_limit": 0.1},
            "curve": {"x": "cos(a)", "y": "sin(a)"},
        })
        sim.run()
        t, length = sim.t, sim.diagnostics["L"][-1]
        errors.append(abs(length - 2 * np.pi * np.sqrt(1 - 2 * t)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    print(f"{scheme:6s} error at dt = {steps[-1]:.3g}: {errors[-1]:.3g}; observed orders "
          + " ".join(f"{p:.2f}" for p in orders))
    ax.loglog(steps, errors, "o-", label=f"{scheme} (order {orders[-1]:.2f})")
ax.set_xlabel("dt")
ax.set_ylabel(f"|L({t_end}) - 2 pi sqrt(1 - 2 t)|")
ax.set_title("shrinking circle, N = 32")
ax.legend()
figure = save_figure(fig, run)
print(f"figure {figure}")
