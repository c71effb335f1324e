"""§7.1-7.2: plane curves under U = kappa and U = kappa - <kappa> (curvature2d, area_preserving2d).

Runs fig01, fig04, fig06, fig07, fig08, the three ellipse max-stable-dt tables for the kappa-L
method (sbdf4) with both reconstructions of X (frenet; the paper's evolve + eq. (88)) and the
Cartesian explicit reference (cartesian-rk4), the evolve reconstruction unfiltered, the max
stable dt against time of Figs. 2 and 5, and the SBDF schemes' observed order on the shrinking
circle; see share/reproduce.py for the module interface.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures as plots  # noqa: E402
from common import ratio_verdict, shape_error, strand  # noqa: E402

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
BOUNDED = ["--tolerance", "1e6"]  # criterion 1 alone (share/docs/stability.md, "Bounded only")


def in_band(r):
    return r is not None and 1.6 <= r <= 2.5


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
    # What the paper shows in each figure, and the verdict's test of ours against it.
    paper = {"fig01": "relaxes to a straight line by t = 0.08", "fig01_n512": "(Fig. 1 at N = 128)",
             "fig04": "relaxes to a straight line by t = 0.08", "fig04_n128": "N = 128 runs to t = 0.08",
             "fig06": "relaxes to a circle", "fig07": "relaxes to a circle (area kept)",
             "fig08": "shrinks to a point"}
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
    out.append("| run | paper | status | t reached | L(0) → L(end) | max κ(0) → max κ(end) | notes | verdict |\n"
               "|---|---|---|---|---|---|---|---|")
    res = {}
    for name, model, sets, title in runs:
        cfg = ctx.config(name.split("_")[0] + ".toml")
        code, folder = ctx.run(model, cfg, name, sets)
        d = strand.load(folder).diagnostics
        res[name] = d
        if len(d["t"]) < 2:
            out.append(f"| {name} | {paper[name]} | exit {code} | {d['t'][-1]:.4g} | — | — | blew up in the first output "
                       "interval | **differs** |")
            res[name + "_png"] = None
            continue
        pngs = ctx.plot(folder, name, title)
        note = ""
        if "area" in d:
            if model == "area_preserving2d":
                drift = np.max(np.abs(d["area"] - d["area"][0])) / d["area"][0]
                note = f"max relative area drift {drift:.2e}; 4πA/L² {d['isoperimetric'][0]:.4f} → {d['isoperimetric'][-1]:.6f}"
                ok = drift < 1e-4 and d["isoperimetric"][-1] > 0.99
            else:
                exact = d["area"][0] - 2 * math.pi * d["t"]
                dev = np.max(np.abs(d["area"] - exact))
                note = f"max deviation of the area from A0 − 2πt: {dev:.2e}"
                ok = dev < 1e-3 * d["area"][0] if name == "fig08" else d["isoperimetric"][-1] > 0.99
                if name == "fig06":
                    note += f"; 4πA/L² at the end {d['isoperimetric'][-1]:.4f}"
        else:
            span = d["y_max"] - d["y_min"]
            closure = d["closure"].max()
            note = (f"y range at the end [{d['y_min'][-1]:.4g}, {d['y_max'][-1]:.4g}]; closure residual max "
                    f"{closure:.3g}")
            ok = span[-1] < 0.2 * span[0] and closure < 1e-2
        # One closure rule for closed and periodic curves alike: a residual of 1e-2 or more is an
        # under-resolved run, whatever else agrees.
        if "closure" in d and "area" in d:
            note += f"; closure residual max {d['closure'].max():.3g}"
            ok = ok and d["closure"].max() < 1e-2
        verdict = "agrees" if ok and code == 0 else "**differs**"
        if not ok and "closure" in d and d["closure"].max() >= 1e-2:
            verdict = "**under-resolved** (closure residual above 10⁻²)"
        out.append(f"| {name} | {paper[name]} | {'ok' if code == 0 else f'exit {code}'} | {d['t'][-1]:.4g} | "
                   f"{d['L'][0]:.5g} → {d['L'][-1]:.5g} | {d['kappa_max'][0]:.4g} → {d['kappa_max'][-1]:.4g} | {note} | "
                   f"{verdict} |")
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
    out.append("| t | paper | y_max N=128 | y_max N=512 | L N=128 | L N=512 | verdict (N = 128 within 1 % of N = 512) |\n"
               "|---|---|---|---|---|---|---|")
    for t in common:
        i, j = np.argmin(abs(a["t"] - t)), np.argmin(abs(b["t"] - t))
        same = abs(a["L"][i] - b["L"][j]) <= 0.01 * b["L"][j] and abs(a["y_max"][i] - b["y_max"][j]) <= 0.01 * b["y_max"][j]
        out.append(f"| {t:g} | not printed (Fig. 1 is N = 128) | {a['y_max'][i]:.5f} | {b['y_max'][j]:.5f} | "
                   f"{a['L'][i]:.5f} | {b['L'][j]:.5f} | {'agrees' if same else '**N = 128 under-resolved**'} |")
    out.append(f"\nThe N = 128 run needs the exponential filter and a closure limit of 0.2: its closure "
               f"residual reaches {a['closure'].max():.3f} (N = 512 unfiltered: {b['closure'].max():.2e}). Without the "
               "filter the N = 128 κ–L run blows up near t ≈ 4e-4 for every dt (the semi-discrete system, not dt, is the "
               "problem; see share/configs/fig01.toml).\n")
    return "\n".join(out), res


def initial_kappa(ctx, res):
    out = ["### Initial maximum curvature (paper: fig01 ≈ 130, fig04 ≈ 143)\n",
           "| curve | paper | analytic max κ (2·10⁶-point sampling of the formula, numpy) | max κ on the N = 128 nodes | "
           "on the N = 512 nodes | verdict (analytic within 5 %) |",
           "|---|---|---|---|---|---|"]
    f1 = analytic_kappa_max(lambda a: a + 0.2 * np.cos(4 * np.pi * a), lambda a: 0.5 * np.sin(2 * np.pi * a))
    f4 = analytic_kappa_max(lambda a: a + 0.1 * np.sin(2 * np.pi * a), lambda a: 0.5 * np.cos(2 * np.pi * a))
    k4_512 = max(abs(res["fig04"]["kappa_max"][0]), abs(res["fig04"]["kappa_min"][0]))
    k1 = max(abs(res["fig01"]["kappa_max"][0]), abs(res["fig01"]["kappa_min"][0]))
    k1_512 = max(abs(res["fig01_n512"]["kappa_max"][0]), abs(res["fig01_n512"]["kappa_min"][0]))
    k4 = max(abs(res["fig04_n128"]["kappa_max"][0]), abs(res["fig04_n128"]["kappa_min"][0]))
    out.append(f"| fig01 | ≈ 130 | {f1:.1f} | {k1:.1f} | {k1_512:.1f} | {ratio_verdict(f1, 130, 1.05)} |")
    out.append(f"| fig04 | ≈ 143 | {f4:.1f} | {k4:.1f} | {k4_512:.1f} | {ratio_verdict(f4, 143, 1.05)} |")
    out.append("\nThe nodes are at equal arclength, so at N = 128 they straddle the sharp peak; the analytic peak matches the paper.\n")
    return "\n".join(out)


def tables(ctx):
    out = ["### Max stable Δt tables (paper §7.2)\n",
           "End time 0.9 × the extinction time under U = κ (X1: 3.6, X2: 0.9, X3: 0.225), for both laws "
           "(see share/configs/table_x*.toml). κ–L: sbdf4, reference the same at dt/8. Cartesian: cartesian-rk4 with "
           "the equal-arclength tangential velocity and the exponential filter (without it the Cartesian points develop "
           "a grid-scale instability near t ≈ 0.5 at N = 128 for every dt), reference the κ–L run at a small dt. "
           "Every scan compares L, κ_max and the points at every output time (t_end/10, 2 t_end/10, ...; "
           "share/docs/stability.md).\n"]
    kl, ca, ev, kl_bounded, ev_bounded, kl_end = {}, {}, {}, {}, {}, {}
    for tab in ("x1", "x2", "x3"):
        cfg = ctx.config(f"table_{tab}.toml")
        for model in ("curvature2d", "area_preserving2d"):
            paper = PAPER[(tab, model)]
            for i, n in enumerate(NS):
                base = [f"grid.N={n}", f"time.dt={paper[i] / 4}"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl", base)
                kl[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl_end", base, ["--end-only"])
                kl_end[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_ev", base + EVOLVE)
                ev[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_kl_bounded", base, BOUNDED)
                kl_bounded[(tab, model, n)] = j and j["dt_max"]
                j = ctx.scan(model, cfg, f"scan_{tab}_{model}_{n}_ev_bounded", base + EVOLVE, BOUNDED)
                ev_bounded[(tab, model, n)] = j and j["dt_max"]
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
               "both sbdf4 with the same κ, L equations, tolerance 10⁻³; **frenet, t_end only** = frenet under the "
               "earlier definition (`--end-only`: L and κ_max at t_end alone); **bounded only** = the same scans with "
               "criterion 1 alone (`--tolerance 1e6`: no blow-up, whatever the accuracy). Verdicts: within a factor 2 of the "
               "paper's value. The paper prints no Cartesian step for 2-D.\n")
    ratios = {"frenet": [], "evolve": [], "evolve_bounded": [], "frenet_bounded": []}
    within2 = {"frenet": [0, 0], "evolve": [0, 0]}
    for tab in ("x1", "x2", "x3"):
        out.append(f"**{tab.upper()}**\n")
        out.append("| law | N | paper | frenet | verdict | evolve | verdict | frenet, bounded only | "
                   "evolve, bounded only | frenet, t_end only | Cartesian rk4 |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for model in ("curvature2d", "area_preserving2d"):
            for i, n in enumerate(NS):
                p, v, e, c = PAPER[(tab, model)][i], kl[(tab, model, n)], ev[(tab, model, n)], ca[(tab, model, n)]
                for key, val in (("frenet", v), ("evolve", e)):
                    if val:
                        within2[key][1] += 1
                        within2[key][0] += 0.5 <= val / p <= 2.0
                out.append(f"| {LAW[model]} | {n} | {p:g} | {fmt(v)} | {ratio_verdict(v, p)} | {fmt(e)} "
                           f"| {ratio_verdict(e, p)} | {fmt(kl_bounded[(tab, model, n)])} | {fmt(ev_bounded[(tab, model, n)])} "
                           f"| {fmt(kl_end[(tab, model, n)])} | {fmt(c)} |")
        out.append("\nRatios Δt(N)/Δt(2N) (Δt ∝ h gives 2; the band 1.6–2.5 counts as h-scaling). "
                   "\"bounded\": the bounded-only scans. Verdict: which of ours scale like the paper's (in the band when the paper's is):\n")
        out.append("| law | N | paper | frenet | evolve | frenet bounded | evolve bounded | Cartesian | verdict |\n"
                   "|---|---|---|---|---|---|---|---|---|")
        for model in ("curvature2d", "area_preserving2d"):
            for i in range(2):
                n, m = NS[i], NS[i + 1]
                p = PAPER[(tab, model)][i] / PAPER[(tab, model)][i + 1]
                cells, agree = [], []
                for key, d in (("frenet", kl), ("evolve", ev), ("frenet_bounded", kl_bounded), ("evolve_bounded", ev_bounded),
                               (None, ca)):
                    a, b = d[(tab, model, n)], d[(tab, model, m)]
                    r = a / b if a and b else None
                    if key:
                        ratios[key].append(r)
                        if r is not None and in_band(r) == in_band(p):
                            agree.append(key.replace("_", " "))
                    cells.append(fmt(r))
                verdict = "agrees: " + ", ".join(agree) if agree else "**differs**: none of ours"
                out.append(f"| {LAW[model]} | {n}/{m} | {p:.3g} | " + " | ".join(cells) + f" | {verdict} |")
        out.append("")
    out.append("**Summary (computed from the tables above)**\n")
    for key, label in (("frenet", "frenet"), ("evolve", "evolve"), ("frenet_bounded", "frenet, bounded only"),
                       ("evolve_bounded", "evolve, bounded only")):
        rs = [r for r in ratios[key] if r is not None]
        out.append(f"- {label}: {sum(in_band(r) for r in rs)} of {len(rs)} ratios Δt(N)/Δt(2N) in 1.6–2.5 "
                   f"(range {min(rs):.3g}–{max(rs):.3g})" if rs else f"- {label}: no ratios")
    for key in ("frenet", "evolve"):
        a, b = within2[key]
        out.append(f"- {key}: {a} of {b} cells within a factor 2 of the paper's")
    out.append("")
    # kappa - <kappa>: the end state is the circle of the initial area, whatever the transient.
    ap = [(tab, n) for tab in ("x1", "x2", "x3") for n in NS
          if kl[(tab, "area_preserving2d", n)] and kl_end[(tab, "area_preserving2d", n)]]
    if ap:
        steps_end = [round(0.9 * SCALE[tab] ** 2 / kl_end[(tab, "area_preserving2d", n)]) for tab, n in ap]
        shrink = [kl_end[(tab, "area_preserving2d", n)] / kl[(tab, "area_preserving2d", n)] for tab, n in ap]
        out.append("**U = κ − ⟨κ⟩ over the whole run.** Under κ − ⟨κ⟩ every ellipse ends at the circle of its "
                   "area, so a test at t_end alone passes any bounded run: with the earlier end-only definition the "
                   f"frenet cells pass with {min(steps_end)}–{max(steps_end)} steps over the whole interval. Compared at "
                   f"every output time, the largest stable Δt is {min(shrink):.3g}–{max(shrink):.3g} times smaller "
                   "(column frenet against frenet, t_end only).\n")
    # X1, X2, X3 are dilations of one another.
    sc = [kl[("x1", m, n)] / kl[("x2", m, n)] for m in LAW for n in NS if kl[("x1", m, n)] and kl[("x2", m, n)]]
    sc += [kl[("x2", m, n)] / kl[("x3", m, n)] for m in LAW for n in NS if kl[("x2", m, n)] and kl[("x3", m, n)]]
    pp = [PAPER[(a, m)][i] / PAPER[(b, m)][i] for a, b in (("x1", "x2"), ("x2", "x3")) for m in LAW for i in range(3)]
    out.append("**Δt ∝ 1/κ² from scaling alone.** X1 = 2 X2 = 4 X3: if X(α, t) solves X_t = U n, so does "
               "c X(α, t/c²) (κ scales by 1/c, time by c²), and the end times 3.6, 0.9, 0.225 scale with it. The κ–L "
               "method, the Cartesian one and the relative tolerances are invariant under that dilation at the same N, "
               "so every trial of X1 at Δt is the dilated copy of the X2 trial at Δt/4: the ratio 4 between the tables "
               "follows from the scaling, not from a stability constraint ∝ 1/κ² (measured, frenet: "
               f"{min(sc):.4g}–{max(sc):.4g} over {len(sc)} pairs). The paper's own ratios X1/X2 and X2/X3 are "
               f"{', '.join(f'{r:.3g}' for r in pp)}: not all 4, so its tables do not come from an exactly scaled test.\n")
    out.append("**κ–L / Cartesian step ratio at N = 512**\n")
    out.append("| curve | law | paper | κ–L dt_max | Cartesian dt_max | ratio | verdict |\n|---|---|---|---|---|---|---|")
    for tab in ("x1", "x2", "x3"):
        for model in ("curvature2d", "area_preserving2d"):
            a, c = kl[(tab, model, 512)], ca[(tab, model, 512)]
            if a and c:
                out.append(f"| {tab.upper()} | {LAW[model]} | not printed (2-D) | {fmt(a)} | {fmt(c)} | {a / c:.0f} | "
                           f"{'stiffness removed (κ–L step > 100× explicit)' if a / c > 100 else '**not**'} |")
    out.append("")
    return "\n".join(out)


# Fig. 1's spatial convergence: N against the finest run (its N a multiple of every other), at one
# small fixed dt, no filter, at t = SPACE_T (past the near-cusp of the start, kappa_max 126, before
# the curve flattens); N = 256 and below do not resolve the initial near-cusp (their kappa_max at
# t = 0 is 77, the finer grids' 126). Quick: the two smallest against the largest.
SPACE_NS, SPACE_REF, SPACE_DT, SPACE_T = (384, 512, 768, 1024, 1536), 3072, 2.5e-5, 0.01


def spatial(ctx):
    """Fig. 1's L and shape at SPACE_T against N (the finest run the reference)."""
    ns, ref = (SPACE_NS[:2], SPACE_NS[-1]) if ctx.quick else (SPACE_NS, SPACE_REF)
    sets = [f"time.dt={SPACE_DT}", "filter.kind=none", f"time.t_end={SPACE_T}", f"output.every={SPACE_T}"]
    done = {}
    for n in ns + (ref,):
        code, folder = ctx.run("curvature2d", ctx.config("fig01.toml"), f"space_fig01_{n}", [f"grid.N={n}"] + sets)
        d = strand.load(folder).diagnostics
        done[n] = (folder, d["L"][-1]) if code == 0 and abs(d["t"][-1] - SPACE_T) < 1e-12 else None
    ok = [n for n in ns if done[n] and done[ref]]
    series = {"L": [(n, abs(done[n][1] / done[ref][1] - 1) if n in ok else None) for n in ns],
              "shape": [(n, shape_error(done[n][0], done[ref][0]) if n in ok else None) for n in ns]}
    return ("### Spatial convergence: Fig. 1 (error against N)\n\n"
            f"`share/configs/fig01.toml` (κ–L, SBDF4) without the filter at Δt = {SPACE_DT:g} for every N, to "
            f"t = {SPACE_T:g}, against the run at N = {ref}: |L/L_ref − 1| and the shape, max_i |X_i − X_ref(α_i)| / "
            "R_ref (scan-dt's shape test; κ_max, a maximum over the grid's nodes, does not converge spectrally). "
            "N = 256 and below do not resolve the initial near-cusp (κ_max(0) far below the finer grids'), and N = 128 "
            "blows up unfiltered (the figures' notes). The paper prints no spatial convergence study.\n\n"
            + plots.spatial_convergence(ctx.report_dir, "space_fig01", f"fig01 at t = {SPACE_T:g}: error against N",
                                        series, 1e-10))


def convergence(ctx):
    """SBDF2-4 on the shrinking circle: |L(0.25) - 2 pi sqrt(0.5)| against dt and the observed order."""
    exact = 2 * math.pi * math.sqrt(0.5)
    dts = [0.0125, 0.00625, 0.003125, 0.0015625]  # each divides 0.25: every run ends at t = 0.25
    out = ["### Order of the schemes: the shrinking circle\n",
           "`share/configs/circle.toml`: the unit circle under U = κ, N = 64, to t = 0.25, where L = 2π√0.5 "
           "exactly (r(t) = √(1 − 2t)). Error |L(0.25) − 2π√0.5| at each Δt, and the observed order "
           "log₂(e(2Δt)/e(Δt)). The paper's scheme (83) is SBDF4; it prints no convergence study.\n",
           "| scheme | paper | " + " | ".join(f"error, Δt = {dt:g}" for dt in dts) + " | observed orders | verdict |",
           "|---|---|" + "---|" * len(dts) + "---|---|"]
    for scheme, order in (("sbdf2", 2), ("sbdf3", 3), ("sbdf4", 4)):
        errs = []
        for dt in dts:
            code, folder = ctx.run("curvature2d", ctx.config("circle.toml"), f"circle_{scheme}_{dt}",
                                   [f"time.scheme={scheme}", f"time.dt={dt}"])
            d = strand.load(folder).diagnostics
            errs.append(abs(d["L"][-1] - exact) if code == 0 and abs(d["t"][-1] - 0.25) < 1e-12 else float("nan"))
        orders = [math.log2(a / b) for a, b in zip(errs, errs[1:])]
        ok = all(abs(o - order) <= 0.5 for o in orders)
        out.append(f"| {scheme} | {'fourth order (scheme (83))' if scheme == 'sbdf4' else 'not printed'} | "
                   + " | ".join(f"{e:.3e}" for e in errs) + f" | {', '.join(f'{o:.2f}' for o in orders)} | "
                   f"{'order ' + str(order) + ' observed' if ok else '**order ' + str(order) + ' not observed**'} |")
    out.append("")
    return "\n".join(out)


def evolve_unfiltered(ctx):
    out = ["### The evolve reconstruction without a filter\n",
           "X2 under U = κ, `model.reconstruction=evolve`, `filter.kind=none`, to t = 0.9 at two step sizes; "
           "the time at which the driver stops the run (closure residual or spectral tail limit):\n",
           "| N | dt | paper | t reached | exit | driver's message | verdict |", "|---|---|---|---|---|---|---|"]
    reached = {}
    for n in NS:
        for dt in (0.00125, 0.0003125):
            code, folder = ctx.run("curvature2d", ctx.config("table_x2.toml"), f"evolve_nofilter_{n}_{dt}",
                                   [f"grid.N={n}", f"time.dt={dt}", "model.reconstruction=evolve", "filter.kind=none",
                                    "output.every=0.01"])
            run = strand.load(folder)
            d = run.diagnostics
            reached[(n, dt)] = d["t"][-1]
            msg = str(run.meta.get("message", ""))[:110]
            out.append(f"| {n} | {dt:g} | not printed (the paper mentions no filter) | {d['t'][-1]:.4g} | {code} | {msg} | "
                       f"{'blows up' if code == 3 else 'completes' if code == 0 else f'exit {code}'} |")
    change = max(abs(reached[(n, 0.00125)] - reached[(n, 0.0003125)]) / reached[(n, 0.00125)] for n in NS)
    falls = reached[(512, 0.0003125)] < reached[(128, 0.0003125)]
    out.append(f"\nDividing dt by 4 moves the blow-up time by at most {change:.0%}, while doubling N "
               f"{'moves it earlier' if falls else 'does not move it earlier'} ({reached[(128, 0.0003125)]:.2g} at N = 128, "
               f"{reached[(512, 0.0003125)]:.2g} at N = 512)"
               f"{': a ' if change <= 0.1 and falls else ' (so the reading that follows is in doubt): a '}"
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
           "step from t0 = 0.02 on). \"Bounded only\": the same window scanned with criterion 1 alone "
           "(`--tolerance 1e6`; at t0 = 0, 0.02, 0.04, 0.06), so that stability is not read from the 10⁻³ accuracy "
           "test. Frenet reconstruction, each figure's own config (fig01 N = 128 filtered, fig04 N = 512).\n"]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t0s = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07] if not ctx.quick else [0.0, 0.02, 0.04, 0.06]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ("fig01", "fig04"):
        pts = []
        out.append(f"**{name}**\n\n| t0 | paper | window w | max stable Δt | steps in the window | "
                   "max Δt, bounded only | verdict |\n|---|---|---|---|---|---|---|")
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
            # Criterion 1 alone over the same window, at every other t0 (the cost: ~5 s a scan).
            b = None if round(t0 / 0.01) % 2 else ctx.scan("curvature2d", ctx.config(name + ".toml"), f"dtt_{name}_{t0}_{w}_bounded",
                         [f"time.t_end={t0 + w}"], extra + BOUNDED)
            bounded = (f"{fmt(b['dt_max'])}{' ≥ (single step)' if b['dt_unstable'] is None else ''}" if b
                       else "(not scanned: odd t0)" if round(t0 / 0.01) % 2 else "not measured")
            first = pts[0][1] if pts else None
            verdict = ("—: the reference point" if not pts else "not measured" if not (v and first) else
                       "agrees (larger than at t = 0)" if v > first else "**differs** (not larger than at t = 0)")
            out.append(f"| {t0:g} | Fig. {'2' if name == 'fig01' else '5'}: values not printed in the text; Δt "
                       f"grows with t | {w:g} | {fmt(v)} {note} | {round(w / v) if v else '—'} | {bounded} | {verdict} |")
            pts.append((t0, v))
        out.append("")
        ok = [(t, v) for t, v in pts if v]
        ax.semilogy([t for t, _ in ok], [v for _, v in ok], "o-", label=name)
    ax.set_xlabel("t0")
    ax.set_ylabel("max stable dt")
    ax.set_title("largest stable dt from t0 (Figs. 2 and 5)")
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
            # The report calls "evolve" the paper's reconstruction (Sec. 6.2): its values carry that label.
            paper.append((f"{LAW[model]}, κ–L evolve", list(zip(NS, PAPER[(tab, model)]))))
        out.append(plots.dt_max(ctx.report_dir, f"dt_max_{tab}", series, paper, tab.upper()))
    return "**Largest stable Δt against N** (the tables above; open squares: the paper's κ–L values)\n\n" + "\n".join(out)


def markdown(ctx):
    figs, res = figures(ctx)
    return "\n".join([figs, initial_kappa(ctx, res), resolution_figures(ctx), spatial(ctx), convergence(ctx),
                      dt_vs_time(ctx),
                      tables(ctx), dt_max_figures(ctx), evolve_unfiltered(ctx)])
