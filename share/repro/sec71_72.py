"""§7.1-7.2: plane curves under U = kappa and U = kappa - <kappa> (curvature2d, area_preserving2d).

Runs fig01, fig04, fig06, fig07, fig08, the three ellipse max-stable-dt tables for both the
kappa-L method (sbdf4) and the Cartesian explicit reference (cartesian-rk4), and the max stable
dt against time of Figs. 2 and 5; see share/reproduce.py for the module interface.
"""
import csv
import math
import os

import numpy as np

TITLE = "§7.1–7.2: motion by curvature and by κ − ⟨κ⟩ in 2-D"

PAPER = {  # the paper's tables (EXPERIMENTS.md): dt_max for N = 128, 256, 512
    ("x1", "curvature2d"): [0.02, 0.01, 0.005], ("x1", "area_preserving2d"): [0.025, 0.0125, 0.00625],
    ("x2", "curvature2d"): [0.005, 0.0025, 0.00125], ("x2", "area_preserving2d"): [0.0075, 0.005, 0.0025],
    ("x3", "curvature2d"): [0.002, 0.001, 0.0005], ("x3", "area_preserving2d"): [0.002, 0.001, 0.0005],
}
SCALE = {"x1": 2.0, "x2": 1.0, "x3": 0.5}
NS = [128, 256, 512]
LAW = {"curvature2d": "U = κ", "area_preserving2d": "U = κ − ⟨κ⟩"}
CARTESIAN = ["model.formulation=cartesian-rk4", "time.scheme=rk4", "filter.kind=exponential"]


def diagnostics(folder):
    with open(os.path.join(folder, "diagnostics.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def fmt(v):
    return "—" if v is None else f"{v:.4g}"


def analytic_kappa_max(x, y):
    a = np.linspace(0.0, 1.0, 2_000_001)
    X, Y = x(a), y(a)
    d = a[1] - a[0]
    xa, ya = np.gradient(X, d), np.gradient(Y, d)
    xaa, yaa = np.gradient(xa, d), np.gradient(ya, d)
    k = (xa * yaa - xaa * ya) / (xa**2 + ya**2) ** 1.5
    return np.abs(k[10:-10]).max()


def figures(ctx):
    out = ["### Figures (paper Figs. 1, 3, 4, 6, 7, 8)\n"]
    runs = [
        ("fig01", "curvature2d", [], "Fig. 1: N = 128, dt = 0.00025, exponential filter (as configured)"),
        ("fig01_n512", "curvature2d", ["grid.N=512", "time.dt=5e-5", "filter.kind=none", "run.closure_limit=1e-2"],
         "Fig. 1 resolved: N = 512, dt = 5e-5, no filter"),
        ("fig04_n128", "curvature2d", ["grid.N=128", "time.dt=5e-5"], "Fig. 4 at the paper's N = 128, dt = 5e-5"),
        ("fig04", "curvature2d", [], "Fig. 4 at N = 512, dt = 1e-5 (the paper's N = 128 blows up, see fig04.toml)"),
        ("fig06", "curvature2d", [], "Fig. 6: star, N = 256, dt = 0.001"),
        ("fig07", "area_preserving2d", [], "Fig. 7: ellipse under κ − ⟨κ⟩, N = 256, dt = 0.005"),
        ("fig08", "curvature2d", [], "Fig. 8: ellipse under κ, N = 256, dt = 0.0025"),
    ]
    out.append("| run | status | t reached | L(0) → L(end) | max κ(0) → max κ(end) | notes |\n|---|---|---|---|---|---|")
    res = {}
    for name, model, sets, title in runs:
        cfg = ctx.config(name.split("_")[0] + ".toml")
        code, folder = ctx.run(model, cfg, name, sets)
        d = diagnostics(folder)
        res[name] = d
        if len(d["t"]) < 2:
            out.append(f"| {name} | exit {code} | {d['t'][-1]:.4g} | — | — | blew up in the first output interval |")
            res[name + "_png"] = None
            continue
        pngs = ctx.plot(folder, name, title)
        note = ""
        if "area" in d:
            if model == "area_preserving2d":
                drift = np.max(np.abs(d["area"] - d["area"][0])) / d["area"][0]
                note = f"max relative area drift {drift:.2e}; 4πA/L² {d['isoperimetric'][0]:.4f} → {d['isoperimetric'][-1]:.6f}"
            else:
                exact = d["area"][0] - 2 * math.pi * d["t"]
                note = f"max deviation of the area from A0 − 2πt: {np.max(np.abs(d['area'] - exact)):.2e}"
        else:
            note = f"y range at the end [{d['y_min'][-1]:.4g}, {d['y_max'][-1]:.4g}]; closure residual max {d['closure'].max():.3g}"
        out.append(f"| {name} | {'ok' if code == 0 else f'exit {code}'} | {d['t'][-1]:.4g} | {d['L'][0]:.5g} → {d['L'][-1]:.5g} "
                   f"| {d['kappa_max'][0]:.4g} → {d['kappa_max'][-1]:.4g} | {note} |")
        res[name + "_png"] = pngs
    out.append("")
    for name, _, _, title in runs:
        if res[name + "_png"] is None:
            continue
        out.append(f"**{title}**\n\n![]({res[name + '_png'][0]})\n![]({res[name + '_png'][1]})\n![]({res[name + '_png'][2]})\n")
    # fig01 under-resolved vs resolved
    a, b = res["fig01"], res["fig01_n512"]
    common = [t for t in (0.02, 0.04, 0.08) if t <= a["t"][-1] + 1e-9 and t <= b["t"][-1] + 1e-9]
    out.append("**fig01 at the paper's N = 128 (filtered) against the resolved N = 512 run**\n")
    out.append("| t | y_max N=128 | y_max N=512 | L N=128 | L N=512 |\n|---|---|---|---|---|")
    for t in common:
        i, j = np.argmin(abs(a["t"] - t)), np.argmin(abs(b["t"] - t))
        out.append(f"| {t:g} | {a['y_max'][i]:.5f} | {b['y_max'][j]:.5f} | {a['L'][i]:.5f} | {b['L'][j]:.5f} |")
    out.append(f"\nThe N = 128 run needs the exponential filter and a closure limit of 0.2: its closure "
               f"residual reaches {a['closure'].max():.3f} (N = 512 unfiltered: {b['closure'].max():.2e}). Without the "
               "filter the N = 128 κ–L run blows up near t ≈ 4e-4 for every dt (the semi-discrete system, not dt, is the "
               "problem; see share/configs/fig01.toml).\n")
    return "\n".join(out), res


def initial_kappa(ctx, res):
    out = ["### Initial maximum curvature (paper: fig01 ≈ 130, fig04 ≈ 143)\n",
           "| curve | paper | analytic max κ (2·10⁶-point sampling of the formula, numpy) | max κ on the N = 128 nodes | on the N = 512 nodes |",
           "|---|---|---|---|---|"]
    f1 = analytic_kappa_max(lambda a: a + 0.2 * np.cos(4 * np.pi * a), lambda a: 0.5 * np.sin(2 * np.pi * a))
    f4 = analytic_kappa_max(lambda a: a + 0.1 * np.sin(2 * np.pi * a), lambda a: 0.5 * np.cos(2 * np.pi * a))
    k4_512 = max(abs(res["fig04"]["kappa_max"][0]), abs(res["fig04"]["kappa_min"][0]))
    k1 = max(abs(res["fig01"]["kappa_max"][0]), abs(res["fig01"]["kappa_min"][0]))
    k1_512 = max(abs(res["fig01_n512"]["kappa_max"][0]), abs(res["fig01_n512"]["kappa_min"][0]))
    k4 = max(abs(res["fig04_n128"]["kappa_max"][0]), abs(res["fig04_n128"]["kappa_min"][0]))
    out.append(f"| fig01 | ≈ 130 | {f1:.1f} | {k1:.1f} | {k1_512:.1f} |")
    out.append(f"| fig04 | ≈ 143 | {f4:.1f} | {k4:.1f} | {k4_512:.1f} |")
    out.append("\nThe nodes are at equal arclength, so at N = 128 they straddle the sharp peak; the analytic peak matches the paper.\n")
    return "\n".join(out)


def tables(ctx):
    out = ["### Max stable Δt tables (paper §7.2)\n",
           "End time 0.9 × the extinction time under U = κ (X1: 3.6, X2: 0.9, X3: 0.225), for both laws "
           "(see share/configs/table_x*.toml). κ–L: sbdf4, reference the same at dt/8. Cartesian: cartesian-rk4 with "
           "the equal-arclength tangential velocity and the exponential filter (without it the Cartesian points develop "
           "a grid-scale instability near t ≈ 0.5 at N = 128 for every dt), reference the κ–L run at a small dt.\n"]
    kl, ca = {}, {}
    for tab in ("x1", "x2", "x3"):
        cfg = ctx.config(f"table_{tab}.toml")
        for model in ("curvature2d", "area_preserving2d"):
            paper = PAPER[(tab, model)]
            for i, n in enumerate(NS):
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl", [f"grid.N={n}", f"time.dt={paper[i] / 4}"])
                kl[(tab, model, n)] = j and j["dt_max"]
            guess = 1e-4 * SCALE[tab] ** 2
            for n in NS:
                if n == 512 and (ctx.quick and not (tab == "x2" and model == "curvature2d")):
                    ca[(tab, model, n)] = None
                    continue
                ref = ["--reference-set", "model.formulation=kappa-L", "--reference-set", "time.scheme=sbdf4",
                       "--reference-set", "filter.kind=none", "--reference-dt", str(paper[0] / 40)]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_cart", [f"grid.N={n}", f"time.dt={guess}"] + CARTESIAN, ref)
                ca[(tab, model, n)] = j and j["dt_max"]
                if j:
                    guess = j["dt_max"] / 4
    for tab in ("x1", "x2", "x3"):
        out.append(f"**{tab.upper()}**\n")
        out.append("| N | paper U = κ | κ–L U = κ | ratio to paper | Cartesian U = κ | paper U = κ − ⟨κ⟩ | κ–L U = κ − ⟨κ⟩ | ratio to paper | Cartesian U = κ − ⟨κ⟩ |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for i, n in enumerate(NS):
            row = [str(n)]
            for model in ("curvature2d", "area_preserving2d"):
                p, v, c = PAPER[(tab, model)][i], kl[(tab, model, n)], ca[(tab, model, n)]
                row += [f"{p:g}", fmt(v), fmt(v / p) if v else "—", fmt(c)]
            out.append("| " + " | ".join(row) + " |")
        out.append("\nRatios Δt(N)/Δt(2N):\n")
        out.append("| law | N | paper | κ–L | Cartesian |\n|---|---|---|---|---|")
        for model in ("curvature2d", "area_preserving2d"):
            for i in range(2):
                n, m = NS[i], NS[i + 1]
                p = PAPER[(tab, model)][i] / PAPER[(tab, model)][i + 1]
                a, b = kl[(tab, model, n)], kl[(tab, model, m)]
                c, e = ca[(tab, model, n)], ca[(tab, model, m)]
                out.append(f"| {LAW[model]} | {n}/{m} | {p:.3g} | {fmt(a / b) if a and b else '—'} | {fmt(c / e) if c and e else '—'} |")
        out.append("")
    out.append("**κ–L / Cartesian step ratio at N = 512**\n")
    out.append("| curve | law | κ–L dt_max | Cartesian dt_max | ratio |\n|---|---|---|---|---|")
    for tab in ("x1", "x2", "x3"):
        for model in ("curvature2d", "area_preserving2d"):
            a, c = kl[(tab, model, 512)], ca[(tab, model, 512)]
            if a and c:
                out.append(f"| {tab.upper()} | {LAW[model]} | {fmt(a)} | {fmt(c)} | {a / c:.0f} |")
    out.append("")
    return "\n".join(out)


def dt_vs_time(ctx):
    out = ["### Max stable Δt against time (paper Figs. 2 and 5)\n",
           "Each point: run at the config's dt to t0, then scan-dt of the continuation from t0 to t0 + 0.01.\n"]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t0s = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07] if not ctx.quick else [0.0, 0.02, 0.04, 0.06]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ("fig01", "fig04"):
        pts = []
        for t0 in t0s:
            extra = ["--t0", str(t0)] if t0 > 0 else []
            j = ctx.scan("curvature2d", ctx.config(name + ".toml"), f"dtt_{name}_{t0}", [f"time.t_end={t0 + 0.01}"], extra)
            pts.append((t0, j and j["dt_max"]))
        out.append(f"**{name}**: " + ", ".join(f"t0 = {t:g}: {fmt(v)}" for t, v in pts) + "\n")
        ok = [(t, v) for t, v in pts if v]
        ax.semilogy([t for t, _ in ok], [v for _, v in ok], "o-", label=name)
    ax.set_xlabel("t0")
    ax.set_ylabel("max stable dt (window 0.01)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(ctx.report_dir, "dt_vs_time.png"), dpi=110)
    plt.close(fig)
    out.append("![](dt_vs_time.png)\n")
    return "\n".join(out)


def markdown(ctx):
    figs, res = figures(ctx)
    return "\n".join([figs, initial_kappa(ctx, res), dt_vs_time(ctx), tables(ctx)])
