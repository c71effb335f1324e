"""A twisted elastic ring above Michell's threshold writhes: its growth rate, fitted from the
callback's data, by the intrinsic and the independent Cartesian formulation.

A ring (Gamma = 1) with total twist 2, above Michell's threshold sqrt(3)/Gamma = 1.73, and a
1e-4 out-of-plane perturbation: the bending energy's departure from the ring's pi/Gamma grows
as exp(s t). The callback records the departure and the largest height |z| of the centreline;
a least-squares line through log(departure) over 2.5 <= t <= 5 gives s, for both formulations
(which share no code beyond the kernel); the height grows at about s/2 (the energy is
quadratic in it). The third panel shows how the link splits into twist and writhe as the ring
writhes, from the diagnostics the callback gets (a dict: name -> value).

    PYTHONPATH=build/python /usr/bin/python3 share/examples/twisted_ring.py --output runs/examples
    # its run in runs/examples/twisted_ring/, the figure in runs/examples/twisted_ring/figures/twisted_ring.png
"""
import matplotlib.pyplot as plt
import numpy as np

import strand
from example_common import run_folder, save_figure

run = run_folder(__file__, __doc__)
ring = {
    "grid": {"N": 32, "period": 2 * np.pi},
    "time": {"dt": 5e-4, "t_end": 5.0, "scheme": "sbdf2"},
    "output": {"every": 5.0},
    "model": {"gamma": 1.0, "omega": "1", "link": 2.0},
    "curve": {"x": "cos(a) + 1e-4*cos(2*a)", "y": "sin(a)", "z": "1e-4*sin(2*a)"},
}
formulations = {"intrinsic": ({}, "-"), "cartesian-rk4": ({"model.formulation": "cartesian-rk4", "time.scheme": "rk4"}, ":")}
fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(16, 4.5))
for name, (overrides, style) in formulations.items():
    t, departure, height, twist, writhe = [], [], [], [], []

    def record(ti, d, curves):
        t.append(ti)
        departure.append(abs(d["bending"] - np.pi / ring["model"]["gamma"]))
        height.append(np.abs(curves[0].points[:, 2]).max())
        twist.append(d["twist"])
        writhe.append(d["writhe"])

    # The intrinsic run writes its output folder (the runner's files); the reference only computes.
    sim = strand.Simulation("kirchhoff", config=ring, set=overrides, output=run if name == "intrinsic" else None)
    sim.run(every=0.05, callback=record)
    t, departure, height = map(np.array, (t, departure, height))
    window = t >= 2.5
    rate, offset = np.polyfit(t[window], np.log(departure[window]), 1)
    height_rate = np.polyfit(t[window], np.log(height[window]), 1)[0]
    print(f"{name:14s} growth rate of the bending departure {rate:.6f}, of the height {height_rate:.6f}")
    ax.semilogy(t, departure, style, lw=2, label=f"{name}: fitted rate {rate:.4f}")
    ax.semilogy(t[window], np.exp(offset + rate * t[window]), "k--", lw=0.8)
    bx.semilogy(t, height, style, lw=2, label=f"{name}: rate {height_rate:.4f}")
    cx.plot(t, twist, style, color="C0", label=f"{name}: twist Tw")
    cx.plot(t, writhe, style, color="C1", label=f"{name}: writhe Wr")
    print(repr(sim))
ax.set_xlabel("t")
ax.set_title("|bending energy - pi/Gamma| (fit over t >= 2.5 dashed)")
ax.legend()
bx.set_xlabel("t")
bx.set_title("largest |z| of the centreline")
bx.legend()
cx.set_xlabel("t")
cx.set_title("Tw + Wr = Lk = 2")
cx.legend(fontsize=8)
figure = save_figure(fig, run)
print(f"figure {figure}")
