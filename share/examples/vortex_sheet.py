"""A vortex sheet rolling up (vortex_sheet, the paper's Sec. 7.3): the interface drawn from the
callback at a few times, and its narrowest neck against t from sim.diagnostics.

The default experiment (N = 1024 to t = 1.4) at N = 128 to t = 0.4 (at this resolution its
spectral tail outgrows the blow-up limit near t = 0.43): the callback keeps the interface's points
every 0.1; the diagnostics dict gives min_neck and y_amplitude over every row.

    PYTHONPATH=build/python /usr/bin/python3 share/examples/vortex_sheet.py --output runs/examples
    # its run in runs/examples/vortex_sheet/, the figure in runs/examples/vortex_sheet/figures/vortex_sheet.png
"""
import matplotlib.pyplot as plt

import strand
from example_common import run_folder, save_figure

run = run_folder(__file__, __doc__)
shapes = {}


def record(t, d, curves):
    if abs(t / 0.1 - round(t / 0.1)) < 1e-9:
        shapes[t] = curves[0].points.copy()


sim = strand.Simulation("vortex_sheet", set={"grid.N": 128, "time.t_end": 0.4, "time.dt": 2.5e-4}, output=run)
sim.run(every=0.05, callback=record)
print(repr(sim))
d = sim.diagnostics
fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.2))
for t, p in sorted(shapes.items()):
    ax.plot(p[:, 0], p[:, 1], label=f"t = {t:.1f}")
ax.set_aspect("equal", adjustable="datalim")
ax.set_xlabel("x")
ax.set_ylabel("y")
ax.legend(fontsize=8)
bx.plot(d["t"], d["y_amplitude"], label="y amplitude")
bx.plot(d["t"], d["min_neck"], label="narrowest neck")
bx.set_xlabel("t")
bx.set_ylabel("length")
bx.legend(fontsize=8)
figure = save_figure(fig, run)
print(f"figure {figure}")
