"""§7.1-7.2: plane curves under U = kappa and U = kappa - <kappa> (curvature2d, area_preserving2d).

Runs fig01, fig04, fig06, fig07, fig08, the three ellipse max-stable-dt tables for the kappa-L
method (sbdf4) with both reconstructions of X (frenet; the paper's evolve + eq. (88)) and the
Cartesian explicit reference (cartesian-rk4), the evolve reconstruction unfiltered, and the max
stable dt against time of Figs. 2 and 5; see share/reproduce.py for the module interface.
"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures as plots  # noqa: E402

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
# The paper's reconstruction (§6.2, §7.1): X evolved explicitly by X_t = κn + Ts, redistributed by eq. (88).
# Unfiltered it has a semi-discrete high-mode instability (measured in evolve_unfiltered()), so the
# tables use the exponential filter with it.
EVOLVE = ["model.reconstruction=evolve", "filter.kind=exponential"]
LOOSE = ["--tolerance", "0.1"]  # criterion 2 relaxed to 10 %: (nearly) the boundedness limit alone


def in_band(r):
    return r is not None and 1.6 <= r <= 2.5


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
    kl, ca, ev, kl_loose, ev_loose = {}, {}, {}, {}, {}
    for tab in ("x1", "x2", "x3"):
        cfg = ctx.config(f"table_{tab}.toml")
        for model in ("curvature2d", "area_preserving2d"):
            paper = PAPER[(tab, model)]
            for i, n in enumerate(NS):
                base = [f"grid.N={n}", f"time.dt={paper[i] / 4}"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl", base)
                kl[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_ev", base + EVOLVE)
                ev[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl_loose", base, LOOSE)
                kl_loose[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_ev_loose", base + EVOLVE, LOOSE)
                ev_loose[(tab, model, n)] = j and j["dt_max"]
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
    out.append("Columns: **frenet** = strand's κ–L method with X rebuilt from (κ, L, θ0, anchor) by the Frenet "
               "equations (no filter, as configured); **evolve** = the paper's reconstruction, X evolved explicitly by "
               "X_t = κn + Ts and redistributed by eq. (88) (`model.reconstruction=evolve`, exponential filter); "
               "both sbdf4 with the same κ, L equations, tolerance 10⁻³. \"×paper\" is the ratio to the paper's value.\n")
    ratios = {"frenet": [], "evolve": [], "evolve_loose": [], "frenet_loose": []}
    within2 = {"frenet": [0, 0], "evolve": [0, 0]}
    for tab in ("x1", "x2", "x3"):
        out.append(f"**{tab.upper()}**\n")
        out.append("| law | N | paper | frenet | ×paper | evolve | ×paper | Cartesian rk4 |")
        out.append("|---|---|---|---|---|---|---|---|")
        for model in ("curvature2d", "area_preserving2d"):
            for i, n in enumerate(NS):
                p, v, e, c = PAPER[(tab, model)][i], kl[(tab, model, n)], ev[(tab, model, n)], ca[(tab, model, n)]
                for key, val in (("frenet", v), ("evolve", e)):
                    if val:
                        within2[key][1] += 1
                        within2[key][0] += 0.5 <= val / p <= 2.0
                out.append(f"| {LAW[model]} | {n} | {p:g} | {fmt(v)} | {fmt(v / p) if v else '—'} | {fmt(e)} "
                           f"| {fmt(e / p) if e else '—'} | {fmt(c)} |")
        out.append("\nRatios Δt(N)/Δt(2N) (Δt ∝ h gives 2; the band 1.6–2.5 counts as h-scaling). "
                   "\"loose\": the same scan with tolerance 0.1 instead of 10⁻³, i.e. (nearly) the boundedness limit alone:\n")
        out.append("| law | N | paper | frenet | evolve | frenet loose | evolve loose | Cartesian |\n|---|---|---|---|---|---|---|---|")
        for model in ("curvature2d", "area_preserving2d"):
            for i in range(2):
                n, m = NS[i], NS[i + 1]
                p = PAPER[(tab, model)][i] / PAPER[(tab, model)][i + 1]
                cells = []
                for key, d in (("frenet", kl), ("evolve", ev), ("frenet_loose", kl_loose), ("evolve_loose", ev_loose),
                               (None, ca)):
                    a, b = d[(tab, model, n)], d[(tab, model, m)]
                    r = a / b if a and b else None
                    if key:
                        ratios[key].append(r)
                    cells.append(fmt(r))
                out.append(f"| {LAW[model]} | {n}/{m} | {p:.3g} | " + " | ".join(cells) + " |")
        out.append("")
    out.append("**Summary (computed from the tables above)**\n")
    for key, label in (("frenet", "frenet"), ("evolve", "evolve"), ("frenet_loose", "frenet, tolerance 0.1"),
                       ("evolve_loose", "evolve, tolerance 0.1")):
        rs = [r for r in ratios[key] if r is not None]
        out.append(f"- {label}: {sum(in_band(r) for r in rs)} of {len(rs)} ratios Δt(N)/Δt(2N) in 1.6–2.5 "
                   f"(range {min(rs):.3g}–{max(rs):.3g})" if rs else f"- {label}: no ratios")
    for key in ("frenet", "evolve"):
        a, b = within2[key]
        out.append(f"- {key}: {a} of {b} cells within a factor 2 of the paper's")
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


def evolve_unfiltered(ctx):
    out = ["### The evolve reconstruction without a filter\n",
           "X2 under U = κ, `model.reconstruction=evolve`, `filter.kind=none`, to t = 0.9 at two step sizes; "
           "the time at which the driver stops the run (closure residual or spectral tail limit):\n",
           "| N | dt | t reached | exit | driver's message |", "|---|---|---|---|---|"]
    reached = {}
    for n in NS:
        for dt in (0.00125, 0.0003125):
            code, folder = ctx.run("curvature2d", ctx.config("table_x2.toml"), f"evolve_nofilter_{n}_{dt}",
                                   [f"grid.N={n}", f"time.dt={dt}", "model.reconstruction=evolve", "filter.kind=none",
                                    "output.every=0.01"])
            d = diagnostics(folder)
            reached[(n, dt)] = d["t"][-1]
            msg = ""
            rj = os.path.join(folder, "run.json")
            if os.path.exists(rj):
                import json
                with open(rj) as f:
                    msg = str(json.load(f).get("message", ""))[:110]
            out.append(f"| {n} | {dt:g} | {d['t'][-1]:.4g} | {code} | {msg} |")
    same = all(abs(reached[(n, 0.00125)] - reached[(n, 0.0003125)]) <= 0.02 for n in NS)
    out.append(f"\nThe blow-up time {'does not depend' if same else 'depends'} on dt (to 0.02) and "
               f"{'falls' if reached[(512, 0.0003125)] < reached[(128, 0.0003125)] else 'does not fall'} with N: a "
               "semi-discrete instability of the explicitly advected X (a grid-scale mode near k ≈ 0.94 N/2 grows), "
               "not a time-step limit. X_t = κn + Ts advects X with the tangential velocity T and has no diffusion; the "
               "unsmoothed Fourier method for such variable-coefficient advection is not stable in general "
               "(cf. Goodman, Hou & Tadmor 1994). The paper does not mention a filter; the tables therefore use "
               "strand's exponential filter with the evolve reconstruction.\n")
    return "\n".join(out)


def dt_vs_time(ctx):
    out = ["### Max stable Δt against time (paper Figs. 2 and 5)\n",
           "Each point: run at the config's dt to t0, then scan-dt of the continuation from t0 to t0 + w. The "
           "window starts at w = 0.02 and doubles (up to 0.32) while the largest stable step spans it in fewer than "
           "10 steps (then the window, not stability, may bound the answer; the earlier fixed 0.01 was a single "
           "step from t0 = 0.02 on). Frenet reconstruction, each figure's own config (fig01 N = 128 filtered, fig04 N = 512).\n"]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t0s = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07] if not ctx.quick else [0.0, 0.02, 0.04, 0.06]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ("fig01", "fig04"):
        pts = []
        out.append(f"**{name}**\n\n| t0 | window w | max stable Δt | steps in the window |\n|---|---|---|---|")
        for t0 in t0s:
            extra = ["--t0", str(t0)] if t0 > 0 else []
            w, j = 0.02, None
            while True:
                j = ctx.scan("curvature2d", ctx.config(name + ".toml"), f"dtt_{name}_{t0}_{w}",
                             [f"time.t_end={t0 + w}"], extra)
                if not (j and (j["dt_unstable"] is None or w / j["dt_max"] < 10) and w < 0.32):
                    break
                w *= 2
            v = j and j["dt_max"]
            note = "≥ (single step)" if j and j["dt_unstable"] is None else ""
            out.append(f"| {t0:g} | {w:g} | {fmt(v)} {note} | {round(w / v) if v else '—'} |")
            pts.append((t0, v))
        out.append("")
        ok = [(t, v) for t, v in pts if v]
        ax.semilogy([t for t, _ in ok], [v for _, v in ok], "o-", label=name)
    ax.set_xlabel("t0")
    ax.set_ylabel("max stable dt")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(ctx.report_dir, "dt_vs_time.png"), dpi=110)
    plt.close(fig)
    out.append("![](dt_vs_time.png)\n")
    return "\n".join(out)


def resolution_figures(ctx):
    """|kappa_k| at t = 0 and the closure residual against t of the under-resolved runs beside resolved ones."""
    runs = [(os.path.join(ctx.work_dir, name), label) for name, label in
            (("fig01", "fig01, N = 128"), ("fig01_n512", "fig01, N = 512"), ("fig04_n128", "fig04, N = 128"),
             ("fig04", "fig04, N = 512"))]
    return "\n".join(["### Resolution of fig01 and fig04 at the paper's N = 128\n",
                      plots.spectra(ctx.report_dir, "spectrum_fig01_fig04", runs, "fig01, fig04"),
                      plots.closure(ctx.report_dir, "closure_fig01_fig04", runs, "fig01, fig04"),
                      plots.scheme_convergence(ctx, "curvature2d", "fig06.toml", "convergence_fig06",
                                                         ["time.t_end=0.05"], 1.5625e-5)])


def dt_max_figures(ctx):
    """The max-stable-dt tables' scans against N, one figure per curve, with the paper's values."""
    out = []
    for tab in ("x1", "x2", "x3"):
        series, paper = [], []
        for model in ("curvature2d", "area_preserving2d"):
            for kind, method in (("kl", "κ–L frenet"), ("ev", "κ–L evolve"), ("cart", "Cartesian rk4")):
                paths = [os.path.join(ctx.work_dir, f"scan_{tab}_{model}_{n}_{kind}.json") for n in NS]
                series.append((f"{LAW[model]}, {method}", [p for p in paths if os.path.exists(p)]))
            paper.append((f"{LAW[model]}, κ–L frenet", list(zip(NS, PAPER[(tab, model)]))))
        out.append(plots.dt_max(ctx.report_dir, f"dt_max_{tab}", series, paper, tab.upper()))
    return "**Largest stable Δt against N** (the tables above; open squares: the paper's κ–L values)\n\n" + "\n".join(out)


def markdown(ctx):
    figs, res = figures(ctx)
    return "\n".join([figs, initial_kappa(ctx, res), resolution_figures(ctx), dt_vs_time(ctx), tables(ctx),
                      dt_max_figures(ctx), evolve_unfiltered(ctx)])
