"""Report figures drawn by the share/plot/ scripts from the runs and scans of a section: one call
per figure in a section module, returning the Markdown that links it. The scripts are the source
of truth (each can be rerun on the same run folders or JSON files by hand)."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO  # noqa: E402

PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
# Every IMEX scheme of the kernel (rk4 is the explicit reference of the Cartesian formulations).
SCHEMES = ("sbdf1", "sbdf2", "sbdf3", "sbdf4", "cnab2", "cnlf", "ark213", "ark324", "ark436")


def plot(script, *args, runner=None):
    """share/plot/<script>.py with args; with runner, the strand Python module of its build on
    PYTHONPATH (plot_stability.py needs it)."""
    env = dict(os.environ)
    if runner:
        env["PYTHONPATH"] = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(runner))), "python")
    p = subprocess.run([PY, os.path.join(REPO, "share", "plot", script + ".py"), *args], capture_output=True,
                       text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"{script}.py {' '.join(args)} failed: {p.stderr.strip()[-400:]}")


def scheme_convergence(ctx, model, config, name, sets, dt0):
    """scan-dt of the config with every scheme from dt0 (reference dt0 / 4; tolerance 0.1, so the
    doubling runs past the asymptotic range) and the error-against-dt figure NAME.png of the
    stable trials; Markdown."""
    scans, failed = [], []
    for scheme in SCHEMES:
        j = ctx.scan(model, ctx.config(config), f"{name}_{scheme}", [f"time.scheme={scheme}", f"time.dt={dt0}", *sets],
                     ["--reference-dt", repr(dt0 / 4), "--tolerance", "0.1"])
        path = os.path.join(ctx.work_dir, f"{name}_{scheme}.json")
        if j and any(t["stable"] and t["difference"] > 0 for t in j["trials"]):
            scans.append(path)
        else:
            failed.append(scheme)
    plot("plot_convergence", *scans, "--out", ctx.report_dir, "--name", name)
    note = f" (no stable trial, not drawn: {', '.join(failed)})" if failed else ""
    return (f"Error against Δt, every IMEX scheme, `{config}` ({' '.join(sets) or 'as configured'}): `runner scan-dt` "
            f"from Δt = {dt0:g} (tolerance 0.1), each scheme against its own run at Δt = {dt0 / 4:g}; drawn by "
            f"`share/plot/plot_convergence.py`{note}.\n\n![error against Δt]({name}.png)\n")


def dt_max(out_dir, name, series, paper, title):
    """plot_dt_max.py: series [(label, [json paths])], paper [(label, [(N, dt)])]; Markdown."""
    args = [f"{label}={','.join(paths)}" for label, paths in series if paths]
    for label, pts in paper:
        args += ["--paper", f"{label}=" + ",".join(f"{n}:{dt}" for n, dt in pts)]
    plot("plot_dt_max", *args, "--out", out_dir, "--name", name, "--title", title)
    return f"![largest stable Δt against N]({name}.png)\n"


def spectra(out_dir, name, runs, title):
    """plot_spectrum.py of kappa at t = 0 for runs [(folder, label)]; Markdown."""
    plot("plot_spectrum", *[f"{r}={label}" for r, label in runs], "--out", out_dir, "--name", name, "--title", title)
    return f"![|κ_k| against k at t = 0]({name}.png)\n"


def closure(out_dir, name, runs, title):
    """plot_diagnostic.py of the closure residual against t for runs [(folder, label)]; Markdown."""
    plot("plot_diagnostic", *[f"{r}={label}" for r, label in runs], "--column", "closure", "--out", out_dir,
         "--name", name, "--title", title)
    return f"![closure residual against t]({name}.png)\n"


def stability(runner, out_dir, name="stability"):
    """plot_stability.py with the report's models at their configs; Markdown."""
    cases = [("curvature2d", "fig06"), ("vortex_sheet", "fig09"), ("curvature3d", "fig12"), ("kirchhoff", "rod"),
             ("klein_majda", "fig17")]
    plot("plot_stability", *[f"{m}:{os.path.join(REPO, 'share', 'configs', c + '.toml')}={c}" for m, c in cases],
         "--out", out_dir, "--name", name, runner=runner)
    return (f"![stability regions of the IMEX schemes with the models' stiff spectra]({name}.png)\n\n"
            "Left: |R(λΔt)| = 1 of each scheme's implicit part (explicit part 0), and Δt times the eigenvalues of "
            "each model's stiff symbol at t = 0 (the plugin's own `stiff_symbol`, through the Python module). "
            "The diffusive spectra (curvature2d, curvature3d: −(2πk/L)²) lie on the negative real axis, inside "
            "every implicit region; the vortex sheet's (±i (S/2)^½ |q|^1.5 / s_α^1.5) and the filaments' (±i Γ q²) "
            "on the imaginary axis, the rod's just left of it (damped). Right: |R(iy)| on the imaginary axis: SBDF3 "
            "and SBDF4 exceed 1 for 0 < y < √15/2 and 0 < y < 10√2/3, and the sheet's modes cover that band at any "
            "useful Δt, so some mode grows every step: SBDF4 blows up on fig09 whatever the Δt or filter.\n")


# The spatial-convergence rule: over the errors above the floor (the fixed dt's time error and
# round-off), ln e fitted by least squares against N (an exponential, spectral decay) and against
# ln N (an algebraic one, N^-p): spectral when the exponential's rms residual is the smaller.
SPECTRAL_RULE = ("over the errors above the floor {floor:.2g} (what the fixed Δt and round-off leave), ln e is "
                 "fitted against N (e ≈ C exp(−cN), spectral) and against ln N (e ≈ C N^−p, algebraic); "
                 "\"spectral\" when the exponential fits better (the smaller rms residual in ln e)")


def spatial_convergence(out_dir, name, title, series, floor):
    """Error against N: series {quantity: [(N, error or None)]} (the same N in each) drawn as
    NAME.png (log error against N: a spectral decay is a straight or steepening line) and a
    table, a row per quantity with both fits and the SPECTRAL_RULE verdict; Markdown."""
    import matplotlib
    import numpy as np
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    ns = [n for n, _ in next(iter(series.values()))]
    rows = ["| quantity | paper | " + " | ".join(f"N = {n}" for n in ns) + " | exponential fit: c, rms | "
            "algebraic fit: p, rms | verdict |", "|---|---|" + "---|" * len(ns) + "---|---|---|"]
    for label, points in series.items():
        good = [(n, e) for n, e in points if e is not None and e > 0]
        ax.semilogy([n for n, _ in good], [e for _, e in good], "o-", label=label)
        above = [(n, e) for n, e in good if e >= floor]
        cells = " | ".join("—" if e is None else f"{e:.2e}" for _, e in points)
        if len(above) < 3:
            rows.append(f"| {label} | not printed | {cells} | — | — | not measured: fewer than 3 errors above the "
                        "floor |")
            continue
        n, y = np.array([p[0] for p in above], float), np.log([p[1] for p in above])
        fits = {}
        for key, x in (("exp", n), ("alg", np.log(n))):
            coef, res = np.polyfit(x, y, 1, full=True)[:2]
            fits[key] = (-coef[0], float(np.sqrt(res[0] / len(y))) if len(res) else 0.0)
        spectral = fits["exp"][1] < fits["alg"][1]
        rows.append(f"| {label} | not printed | {cells} | {fits['exp'][0]:.3g}, {fits['exp'][1]:.2g} | "
                    f"{fits['alg'][0]:.3g}, {fits['alg'][1]:.2g} | "
                    f"{'spectral' if spectral else '**not spectral**: the algebraic fit is better'} |")
    ax.axhline(floor, color="k", lw=0.5, ls=":", label="floor")
    ax.set_xlabel("N")
    ax.set_ylabel("relative error against the finest run")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name + ".png"), dpi=100)
    plt.close(fig)
    return "\n".join(rows) + f"\n\nVerdict: {SPECTRAL_RULE.format(floor=floor)}.\n\n![error against N]({name}.png)\n"
