#!/usr/bin/python3
"""The kernel's IMEX schemes' stability regions for the stiff part alone, with the models' stiff
spectra (dt x the eigenvalues of each model's stiff symbol at t = 0) overlaid.

    /usr/bin/python3 share/plot/plot_stability.py curvature2d:share/configs/fig06.toml \\
        vortex_sheet:share/configs/fig09.toml=fig09 ... [--out DIR] [--name stability] [--title NAME]

MODEL[:CONFIG][=LABEL] (label: the config's name, else the model's). Needs the strand Python
module (PYTHONPATH=build/python, or share/setup.sh's .pth): its schemes() gives the tables of
kernel/include/strand/time/scheme.hpp and Simulation.stiff_spectrum() the plugin's own stiff symbol.

For u' = lambda u treated by the implicit part alone (explicit part 0), z = lambda dt:
  multistep   sum_j (a_j - z c_j) zeta^(s-j) = 0, amplification R = max |zeta|;
  additive RK the ESDIRK table ai: R = 1 + z b^T (I - z ai)^-1 1;
  rk4         everything explicit: R = 1 + z + z^2/2 + z^3/6 + z^4/24.
Left panel: the curves |R| = 1 in the z plane (symmetric-log axes; stable where the model's points
lie inside each scheme's region, outside for SBDF3/4 near the imaginary axis) and each model's
spectrum. Right panel: |R(iy)| on the imaginary axis, where the dispersive models' spectra lie
(vortex sheet: +- i sqrt(S/2) |q|^1.5 / s_alpha^1.5; klein_majda: +- i Gamma q^2), with the range
of y = dt |lambda| each such model's modes cover. SBDF3 and SBDF4 exceed 1 for 0 < y < sqrt(15)/2
and 0 < y < 10 sqrt(2)/3: every mode of the sheet in that band grows every step, which is why
sbdf4 blows up on fig09 at any dt. Writes DIR/NAME.png (DIR: the current folder).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import plt  # noqa: E402

try:
    import strand
except ImportError:
    strand = None

LINTHRESH = 0.1  # the symmetric-log axes' linear range, |z| < 0.1


def amplification(scheme, z):
    """|R| of the scheme's implicit part (rk4: the whole) for the array z = lambda dt."""
    z = np.asarray(z, dtype=complex)
    flat = z.ravel()
    if scheme["kind"] == "explicit_rk":
        r = 1 + flat + flat ** 2 / 2 + flat ** 3 / 6 + flat ** 4 / 24
    elif scheme["kind"] == "additive_rk":
        ai, b = np.array(scheme["ai"]), np.array(scheme["b"])
        m = np.eye(len(b)) - flat[:, None, None] * ai
        r = 1 + flat * (np.linalg.solve(m, np.ones((len(flat), len(b), 1)))[..., 0] @ b)
    else:  # the roots of sum_j (a_j - z c_j) zeta^(s-j): eigenvalues of the companion matrix
        a, c = np.array(scheme["a"]), np.array(scheme["c"])
        coeffs = a[None, :] - flat[:, None] * c[None, :]
        coeffs[:, 0] = np.where(coeffs[:, 0] == 0, 1e-300, coeffs[:, 0])  # z = a_0 / c_0: a pole, |R| = inf
        steps = len(a) - 1
        companion = np.zeros((len(flat), steps, steps), dtype=complex)
        companion[:, 0, :] = -coeffs[:, 1:] / coeffs[:, :1]
        companion[:, np.arange(1, steps), np.arange(steps - 1)] = 1.0
        r = np.abs(np.linalg.eigvals(companion)).max(axis=1)
    return np.abs(r).reshape(z.shape)


def symlog_grid(limit, n):
    """n values spread evenly over symmetric-log coordinates in [-limit, limit]."""
    top = np.log10(limit / LINTHRESH) + 1
    u = np.linspace(-top, top, n)
    return np.where(np.abs(u) <= 1, u * LINTHRESH, np.sign(u) * LINTHRESH * 10 ** (np.abs(u) - 1))


def spectrum(spec):
    """(label, dt, eigenvalues (flat, complex)) of one MODEL[:CONFIG][=LABEL]."""
    what, _, label = spec.partition("=")
    model, _, config = what.partition(":")
    sim = strand.Simulation(model, config or None)
    dt = sim.config["time"]["dt"]
    eig = np.concatenate([b.ravel() for b in sim.stiff_spectrum()]) if sim.stiff_spectrum() else np.zeros(0)
    name = label or (os.path.splitext(os.path.basename(config))[0] if config else model)
    return f"{name} ({model}, dt = {dt:g})", dt, eig[np.abs(eig) > 0]


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figure (default: the current folder)")
    ap.add_argument("cases", nargs="*", metavar="MODEL[:CONFIG][=LABEL]")
    ap.add_argument("--name", default="stability", help="the figure's file name, without .png")
    a = ap.parse_args(argv)
    if strand is None:
        fs.fail("plot_stability", "needs the strand Python module (PYTHONPATH=build/python)")
    schemes = [s for s in strand.schemes()]
    cases = [spectrum(c) for c in a.cases]
    limit = max([1e3] + [2 * np.abs(e * dt).max() for _, dt, e in cases if len(e)])
    fig, (ax, ay) = plt.subplots(1, 2, figsize=(13, 5.6), constrained_layout=True)
    x = symlog_grid(limit, 241)
    zx, zy = np.meshgrid(x, x)
    styles = {}
    for k, s in enumerate(schemes):
        colour = fs.COLOURS[k % len(fs.COLOURS)]
        ls = "--" if s["kind"] == "explicit_rk" else ("-" if s["kind"] == "multistep" else "-.")
        styles[s["name"]] = (colour, ls)
        r = amplification(s, zx + 1j * zy)
        ax.contour(zx, zy, r, levels=[1.0], colors=[colour], linestyles=[ls], linewidths=1.0)
        ax.plot([], [], color=colour, ls=ls, label=s["name"])
    markers = "ox+^sv"
    for k, (label, dt, eig) in enumerate(cases):
        z = eig * dt
        ax.plot(z.real, z.imag, markers[k % len(markers)], ms=3, color="k", mfc="none", alpha=0.6, label=label)
    for axis in (ax.set_xscale, ax.set_yscale):
        axis("symlog", linthresh=LINTHRESH)
    ax.set_xlim(-limit, limit)
    ax.set_ylim(-limit, limit)
    ax.set_aspect("equal")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.axvline(0, color="0.7", lw=0.5)
    ax.set_xlabel(r"Re $\lambda\Delta t$")
    ax.set_ylabel(r"Im $\lambda\Delta t$")
    ax.set_title(r"$|R(\lambda\Delta t)| = 1$ of each scheme's implicit part (rk4: the whole), the models' "
                 r"$\lambda\Delta t$ (black)" + "\nimplicit parts: unstable inside the curves on the right; rk4: stable inside",
                 fontsize=9)
    ax.legend(fontsize=6, ncol=2, loc="lower left", framealpha=0.9)

    y = np.logspace(-3, np.log10(limit), 400)
    for s in schemes:
        if s["kind"] == "explicit_rk":
            continue
        colour, ls = styles[s["name"]]
        ay.semilogx(y, amplification(s, 1j * y), color=colour, ls=ls, label=s["name"])
    ay.axhline(1.0, color="k", lw=0.6)
    for k, (label, dt, eig) in enumerate(cases):
        z = eig * dt
        if len(z) and np.abs(z.real).max() <= 1e-9 * np.abs(z).max():  # dispersive: on the imaginary axis
            lo, hi = np.abs(z.imag[z.imag != 0]).min(), np.abs(z.imag).max()
            ay.axvspan(lo, hi, color=fs.COLOURS[(k + 3) % len(fs.COLOURS)], alpha=0.15,
                       label=f"{label}: y = {lo:.2g} to {hi:.2g}")
    ay.set_xlabel(r"$y = \Delta t\,|\lambda|$, $\lambda\Delta t = iy$")
    ay.set_ylabel(r"$|R(iy)|$")
    ay.set_ylim(0.0, 1.6)
    ay.grid(True, which="both", alpha=0.25)
    ay.legend(fontsize=6, ncol=2, loc="lower left", framealpha=0.9)
    ay.set_title("the imaginary axis: SBDF3/4 amplify (|R| > 1) on a band every dispersive spectrum meets",
                 fontsize=9)
    fig.suptitle(a.title or "IMEX stability regions and the models' stiff spectra at t = 0", fontsize=10)
    out = fs.out_dir(a, ".", figures=False)
    return [fs.save(fig, os.path.join(out, a.name + ".png"))]


if __name__ == "__main__":
    main()
