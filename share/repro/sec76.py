#!/usr/bin/python3
"""Sec. 7.6 (the antiparallel vortex pair, klein_majda): runs share/configs/fig17.toml (the
paper's pair, N = 1024, dt = 0.00125, CNLF) in every variant of the interaction ([model] self,
partner, distance), at several N, and with every IMEX scheme; draws Fig. 17 (kappa and omega of
filament 2 at the collapse), Figs. 18-20 (the pair at t = 0, 0.73 and the last state before the
collapse, in 3-D and from above), the separation against time, and the bundle of
share/configs/bundle.toml: the report section kept as share/report/klein_majda/README.md (run by
share/reproduce.py; `--only sec76` for this one), every number measured here beside the paper's.
~2 min on the 2-core machine; quick drops N = 2048 and the schemes below the paper's dt.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO, load, runner_env, strand  # noqa: E402

DIR, CACHE = "klein_majda", "README.md"  # where share/reproduce.py keeps this section
CONFIG = os.path.join(REPO, "share", "configs", "fig17.toml")
WORK = os.path.join(REPO, "runs", "sec76")
PAPER_COLLAPSE = 0.79
DT = 0.00125
# Runs that follow the collapse check the closure every step (diagnostics every dt) against this
# relaxed limit: the default 1e-3 stops them at the start of the plunge, where the residual grows.
FOLLOW = [f"output.diagnostics_every={DT}", "run.closure_limit=0.1", "time.t_end=1.2", "output.every=1"]
VARIANTS = [("kappaB", "alpha", "3d"), ("kappaB", "alpha", "planar"), ("kappaB", "z", "planar"),
            ("asymptotic", "alpha", "3d"), ("asymptotic", "alpha", "planar"), ("asymptotic", "z", "planar")]
INVARIANTS = ("impulse_x", "impulse_y", "angular_impulse", "hamiltonian")
# Largest stable dt (runner scan-dt, share/docs/stability.md) over t in [0, SCAN_END], before the
# plunge, on a coarse bisection; BOUNDED is criterion 1 alone (no tolerance a run can miss).
SCAN_END = 0.2
SCAN = [f"time.t_end={SCAN_END!r}", "output.every=0.05", "time.override_refusal=true"]
BOUNDED = ["--tolerance", "1e6"]
# Schemes scanned at N = 1024; sbdf3, sbdf4 and cnab2 fail at every dt tried below it (their scan
# would halve dt without end: SBDF4's bounded dt_max is 3e-5 at N = 256 already, see DT_N).
SCANNED = ("cnlf", "sbdf2", "sbdf1", "ark213", "ark324", "ark436")
# Largest stable dt against N: the paper's CNLF (both criteria) and SBDF4 (bounded only: its
# scan costs ~40 s at N = 192, ~100 s at 256, ~10x a doubling); quick: the two smallest.
DT_N = {"cnlf": (128, 256, 512, 1024), "sbdf4": (96, 128, 192)}


def scan(runner, name, sets, extra=()):
    """runner scan-dt of fig17.toml with SCAN and sets; the JSON's dt_max (None on failure)."""
    out = os.path.join(WORK, name + ".json")
    cmd = [runner, "scan-dt", "-q", "--model", "klein_majda", "--config", CONFIG, "--json", out,
           "--resolution", "0.1", *extra]
    for s in SCAN + list(sets):
        cmd += ["--set", s]
    done = subprocess.run(cmd, env=runner_env(), capture_output=True)
    if done.returncode != 0 or not os.path.exists(out):
        return None
    with open(out) as f:
        return json.load(f)["dt_max"]


def dt_g(dt):
    return "—" if dt is None else f"{dt:.3g}" + (" (one step)" if dt >= SCAN_END - 1e-12 else "")


def dt_against_n(runner, report, quick):
    """Largest stable dt of CNLF and SBDF4 against N: the table rows and the figure."""
    rows, series = [], {}
    for scheme, ns in DT_N.items():
        previous = None
        for n in ns[:2] if quick else ns:
            sets = [f"time.scheme={scheme}", f"grid.N={n}"]
            bounded = scan(runner, f"dtn_{scheme}_{n}_bounded", sets, BOUNDED)
            accurate = scan(runner, f"dtn_{scheme}_{n}", sets) if scheme == "cnlf" else None
            series.setdefault(scheme, []).append((n, bounded, accurate))
            slope = (math.log(previous[1] / bounded) / math.log(n / previous[0])
                     if previous and previous[1] and bounded and previous[1] < SCAN_END - 1e-12 else None)
            if scheme == "sbdf4":
                paper = "needs a small dt (Δt ∝ h)"
                verdict = ("—: the first N" if slope is None else
                           f"agrees: Δt ∝ h (N^-{slope:.2g})" if 0.7 <= slope <= 1.3 else
                           f"**differs**: a small dt, but N^-{slope:.2g}, not ∝ h" if slope > 1.3 else
                           "**differs**: no fall with N")
            else:
                paper = "stable at dt = 0.00125, N = 1024"
                verdict = ("—: the paper's N is 1024" if n != 1024 else
                           "agrees" if bounded and bounded >= DT else "**differs**")
            rows.append(f"| {scheme} | {n} | {paper} | {dt_g(accurate) if scheme == 'cnlf' else '(not scanned)'} | "
                        f"{dt_g(bounded)} | {'—' if slope is None else f'{slope:.2g}'} | {verdict} |")
            previous = (n, bounded)
    fig, ax = plt.subplots(figsize=(6, 4))
    for scheme, pts in series.items():
        ax.loglog([n for n, b, _ in pts if b], [b for _, b, _ in pts if b], "o-", label=f"{scheme}, bounded only")
        if any(a for _, _, a in pts):
            ax.loglog([n for n, _, a in pts if a], [a for _, _, a in pts if a], "s--", label=f"{scheme}, tolerance 1e-3")
    ax.axhline(DT, color="k", lw=0.5, ls=":", label="the paper's dt")
    ax.set_xlabel("N")
    ax.set_ylabel(f"largest stable dt, t in [0, {SCAN_END:g}]")
    ax.set_title("the vortex pair: largest stable dt against N")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "dt_max_n.png"), dpi=100)
    plt.close(fig)
    return rows


def run(runner, name, sets, config=CONFIG):
    """Runs klein_majda into WORK/name; returns (run.json, diagnostics rows, folder)."""
    out = os.path.join(WORK, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [runner, "-q", "--model", "klein_majda", "--config", config, "--output", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, env=runner_env(), capture_output=True)
    loaded, diag = load(out)
    return loaded.meta, diag, out


def reason(info):
    """Why a run stopped, in a few words."""
    m = info["message"]
    for key, short in (("met at", "filaments met"), ("spectral tail", "spectral tail"),
                       ("closure", "closure"), ("graph over z", "no longer a graph over z"),
                       ("not finite", "non-finite")):
        if key in m:
            return short
    return info["status"]


def collapse(info):
    """The time of the step at which the run stopped (None if it completed)."""
    m = re.search(r"(?:blew up|met) at t = ([0-9.e+-]+)", info["message"])
    return float(m.group(1)) if m else None


def fmt_t(t):
    return "-" if t is None else f"{t:.5g}"


def drift(rows, t_max):
    """max |I(t) - I(0)| over t <= t_max of each invariant, relative to the largest |I(0)| of the
    impulse group (impulse_x, _y, angular_impulse) or to |H(0)|."""
    rows = [r for r in rows if r["t"] <= t_max]
    scale = max(abs(rows[0][c]) for c in INVARIANTS[:3])
    out = []
    for c in INVARIANTS:
        ref = abs(rows[0][c]) if c == "hamiltonian" else scale
        out.append(max(abs(r[c] - rows[0][c]) for r in rows) / ref)
    return out


def curves_at(folder, t):
    """The snapshot nearest t: (its time, [curve dicts])."""
    s = strand.load(folder).snapshots.at(t)
    return s.t, s.curves


def figures(folder, report):
    """Figs. 17-20 from the default run."""
    last = strand.load(folder).snapshots[-1].t
    times = [0.0, 0.73, last]
    fig = plt.figure(figsize=(13, 8.5))
    for k, t in enumerate(times):
        time, curves = curves_at(folder, t)
        ax = fig.add_subplot(2, 3, k + 1, projection="3d")
        top = fig.add_subplot(2, 3, k + 4)
        for c, curve in enumerate(curves):
            p = curve.points
            ax.plot(p[:, 0], p[:, 1], p[:, 2], lw=2, color=f"C{c}")
            top.plot(p[:, 0], p[:, 1], lw=1.5, color=f"C{c}", label=curve.name)
        ax.set_title(f"Fig. {18 + k}: t = {time:.4g}", fontsize=10)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
        top.set_aspect("equal")
        top.set_title(f"from above (t0 out of the page), t = {time:.4g}", fontsize=10)
        top.set_xlabel("x")
        top.set_ylabel("y")
        if k == 0:
            top.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "fig18_20_pair.png"), dpi=100)
    plt.close(fig)
    time, curves = curves_at(folder, last)
    second = curves[1]
    p = second.points
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, field in zip(axes, ("kappa", "omega")):
        ax.plot(s, second.point_data[field])
        ax.set_xlabel("arclength s")
        ax.set_ylabel(field)
        ax.set_title(f"Fig. 17: {field} of filament 2, t = {time:.5g}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "fig17_kappa_omega.png"), dpi=100)
    plt.close(fig)
    return times


def near_paper(t):
    """The verdict on a collapse time: within 0.02 of the paper's 0.79."""
    return "not measured" if t is None else "agrees" if abs(t - PAPER_COLLAPSE) <= 0.02 else f"**differs** ({t - PAPER_COLLAPSE:+.3g})"


def section(runner, report, quick):
    runner = os.path.abspath(runner)
    os.makedirs(report, exist_ok=True)
    # The paper's run, as configured (the default variant).
    info, rows, folder = run(runner, "fig17", [])
    times = figures(folder, report)

    # Every variant: collapse time, where and why the run stops, invariants before the collapse.
    variant_rows, separations, collapse_times = [], [], []
    for self_, partner, distance in VARIANTS:
        name = f"{self_}_{partner}_{distance}"
        v_info, v_rows, _ = run(runner, name, [f"model.self={self_}", f"model.partner={partner}",
                                               f"model.distance={distance}"] + FOLLOW)
        t_c = collapse(v_info)
        first_loss = next((r["t"] for r in v_rows if max(r["closure_1"], r["closure_2"]) > 1e-3), None)
        collapse_times.append(t_c)
        d = drift(v_rows, 0.6)
        default = (self_, partner, distance) == VARIANTS[0]
        exact = "yes" if partner == "z" else "no"
        variant_rows.append(f"| {self_} | {partner} | {distance} | {PAPER_COLLAPSE} | {fmt_t(t_c)} | {reason(v_info)} | "
                            f"{v_rows[-1]['min_distance']:.3g} | {fmt_t(first_loss)} | {exact} | " +
                            " | ".join(f"{x:.1e}" for x in d) +
                            (" | **default** | " if default else " | | ") + near_paper(t_c) + " |")
        separations.append((name, [r["t"] for r in v_rows], [r["min_distance"] for r in v_rows]))
    near = min(range(len(VARIANTS)), key=lambda k: abs((collapse_times[k] or 9.0) - PAPER_COLLAPSE))
    nearest = ", ".join(VARIANTS[near])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for name, t, dmin in separations:
        for ax in axes:
            ax.plot(t, dmin, label=name)
    axes[1].set_xlim(0.68, 0.8)
    axes[1].set_yscale("log")
    for ax in axes:
        ax.set_xlabel("t")
        ax.set_ylabel("min_distance")
        ax.axvline(PAPER_COLLAPSE, color="k", lw=0.5, ls="--")
    axes[0].legend(fontsize=7)
    axes[0].set_title("minimum separation of the pair (paper's collapse: dashed)", fontsize=10)
    axes[1].set_title("near the collapse", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(report, "separation.png"), dpi=100)
    plt.close(fig)

    # Resolution: the default variant's collapse at N = 256 .. 2048.
    n_rows = []
    for n in (256, 512, 1024) if quick else (256, 512, 1024, 2048):
        n_info, n_rows_d, _ = run(runner, f"n{n}", [f"grid.N={n}"] + FOLLOW)
        first_loss = next((r["t"] for r in n_rows_d if max(r["closure_1"], r["closure_2"]) > 1e-3), None)
        n_rows.append(f"| {n} | {PAPER_COLLAPSE} (N = 1024) | {fmt_t(collapse(n_info))} | {reason(n_info)} | "
                      f"{n_rows_d[-1]['min_distance']:.3g} | {fmt_t(first_loss)} | {near_paper(collapse(n_info))} |")

    # Schemes at the paper's dt (and smaller for the ones that fail).
    s_rows, sbdf4 = [], {}
    # Both criteria for the paper's CNLF, the bounded-only limit for the others (the cost: a scan
    # of N = 1024 takes ~10 s).
    limits = {scheme: (scan(runner, f"scheme_{scheme}", [f"time.scheme={scheme}"]) if scheme == "cnlf" else "—",
                       scan(runner, f"scheme_{scheme}_bounded", [f"time.scheme={scheme}"], BOUNDED))
              for scheme in (SCANNED if not quick else ("cnlf",))}
    # The paper: CNLF at dt = 0.00125; SBDF4 "requires a small time step for stability".
    paper_says = {"cnlf": "used: reaches the collapse", "sbdf4": "needs a small dt"}
    for scheme, dt in (("cnlf", DT), ("sbdf2", DT), ("sbdf1", DT), ("cnab2", DT), ("cnab2", DT / 2),
                       ("cnab2", DT / 4), ("sbdf3", DT), ("sbdf4", DT), ("sbdf4", DT / 2), ("sbdf4", DT / 4),
                       ("ark213", DT), ("ark324", DT), ("ark436", DT)):
        if quick and dt != DT:
            continue
        s_info, s_d, _ = run(runner, f"{scheme}_{dt:g}", [f"time.scheme={scheme}", f"time.dt={dt!r}",
                                                          "time.override_refusal=true", "time.t_end=1.2",
                                                          "output.every=1"])
        met = reason(s_info) == "filaments met"
        paper = paper_says.get(scheme, "not printed")
        if scheme == "sbdf4":
            sbdf4[dt] = (met, s_info["steps"])
        verdict = ("agrees" if met else "**differs**") if scheme == "cnlf" else (
            "{sbdf4}" if scheme == "sbdf4" and dt == DT else "reaches the collapse" if met else "stops before the collapse")
        cells = (" | ".join(c if c == "—" else dt_g(c) for c in limits[scheme]) if scheme in limits else
                 "(not scanned) | (not scanned)" if scheme not in SCANNED else "(quick) | (quick)")
        s_rows.append(f"| {scheme} | {dt:g} | {paper} | {s_info['t_reached']:.5g} | {s_info['steps']} | {reason(s_info)} "
                      f"| {cells} | {verdict} |")
    # The paper's claim is that SBDF4 is stable at a small enough dt: it agrees only if it fails at
    # the paper's dt and reaches the collapse at some smaller one tried.
    smaller = [dt for dt, (met, _) in sbdf4.items() if dt < DT and met]
    if not sbdf4[DT][0] and smaller:
        sbdf4_verdict = f"agrees (reaches the collapse at dt = {max(smaller):g})"
    elif sbdf4[DT][0]:
        sbdf4_verdict = "**differs**: reaches the collapse at the paper's dt"
    elif len(sbdf4) > 1:
        steps = sorted(n for _, n in sbdf4.values())
        sbdf4_verdict = (f"**differs**: fails at every dt tried, after {steps[0]} to {steps[-1]} steps (a small dt "
                         "does not make it stable)")
    else:
        sbdf4_verdict = "not decided (quick: no smaller dt tried)"
    s_rows = [row.replace("{sbdf4}", sbdf4_verdict) for row in s_rows]

    dt_n = dt_against_n(runner, report, quick)

    # The bundle.
    b_info, b_rows, b_folder = run(runner, "bundle", [], os.path.join(REPO, "share", "configs", "bundle.toml"))
    subprocess.run(["/usr/bin/python3", os.path.join(REPO, "share", "plot", "plot3d.py"), b_folder, "--gallery",
                    "0,1,2,3", "--history", "min_distance,angular_impulse,hamiltonian"], check=True,
                   capture_output=True)
    for kind in ("gallery", "history"):
        shutil.copy(os.path.join(b_folder, "figures", f"{kind}.png"), os.path.join(report, f"bundle_{kind}.png"))
    b_drift = ", ".join(f"{k} {v:.2g}" for k, v in b_info["invariant_drift"].items())

    text = f"""## §7.6 The antiparallel vortex pair (`klein_majda`, Figs. 17-20)

The paper's pair (eqs. (107), (108); Gamma = 1, -1; N = 1024, dt = {DT}, CNLF;
`share/configs/fig17.toml`) moves by eq. (81) in the kappa1-kappa2-omega-L formulation. The
paper: "the minimum separation distance decreases until the pair collapses around t = 0.79".
Here the collapse time is the time of the step at which the run stops: the filaments meet (their
partner distance falls below one grid spacing; exit 3), or the resolution is lost (the spectral
tail or the closure residual grows; exit 3). Every variant stops inside the final plunge of the
separation, which falls from 0.15 to ~0 within a few steps; "min_distance" is its value at the
last good state. These runs check the closure every step against a relaxed run.closure_limit =
0.1; "closure > 1e-3" is when it passes the default limit, at the start of the plunge.

### Collapse time of every variant (paper: about {PAPER_COLLAPSE})

`self`: kappaB (Gamma kappa B, eq. (81)) or asymptotic (Gamma t0 x X_zz, Klein-Majda-Damodaran);
`partner`: the point of the other filament at the same alpha or the same height z; `distance`:
3d |X_i - X_j*| or planar (normal to t0; the same as 3d at equal z). "exact" says whether the
impulse, angular impulse and Hamiltonian are invariants of that variant (derived in
plugins/klein_majda/README.md); their drift is measured over t <= 0.6 (before any variant collapses).

| self | partner | distance | paper | collapse t | why | min_distance | closure > 1e-3 | exact | impulse_x | impulse_y | angular_impulse | hamiltonian | | verdict (within 0.02) |
|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(variant_rows) + f"""

The collapse time ranges over {min(t for t in collapse_times if t):.4g} .. {max(t for t in collapse_times if t):.4g}
across the variants; the one nearest the paper's 0.79 is **{nearest}**, the default of klein_majda and of
fig17.toml (it is the literal reading of eq. (81): the full kappa B, the partner point at the same
alpha, the 3-D distance |X_i - X_j|).

![separation](separation.png)

### Resolution (default variant)

| N | paper | collapse t | why | min_distance | closure > 1e-3 | verdict |
|---|---|---|---|---|---|---|
""" + "\n".join(n_rows) + f"""

### Figures (default run, {info['status']}: {reason(info)} at t = {info['t_reached']:.5g})

Fig. 17 (kappa and omega of filament 2) and Figs. 18-20 at t = {', '.join(f'{t:.4g}' for t in times)}:
the paper's last panel is at t = 0.79; here the last state before the filaments meet
(`share/configs/fig17.toml` as it is: diagnostics every 0.01, the default closure limit).

![Fig. 17](fig17_kappa_omega.png)

![Figs. 18-20](fig18_20_pair.png)

### Schemes (N = 1024, default variant, as configured)

The paper: SBDF4 "requires a small time step" here; it used CNLF. time.override_refusal = true
runs the refused schemes.

The last two columns: the largest stable dt (runner scan-dt, share/docs/stability.md) over t in
[0, {SCAN_END:g}] (before the plunge), with the accuracy criterion (tolerance 1e-3 against a run at
dt/8; the paper's CNLF only) and bounded only (criterion 1: `--tolerance 1e6`); "(one step)": stable with a single step
over the interval. sbdf3, sbdf4 and cnab2 are not scanned here: they fail
at every dt tried, and the search would halve dt without end (SBDF4's limit against N is below).

| scheme | dt | paper | reached t | steps | why it stopped | dt_max, tolerance 1e-3 | dt_max, bounded only | verdict |
|---|---|---|---|---|---|---|---|---|
""" + "\n".join(s_rows) + f"""

### Largest stable dt against N (CNLF and SBDF4)

The same scans over t in [0, {SCAN_END:g}] at each N (default variant). Slope: -d ln dt_max / d ln N
from the previous N (1: dt ∝ h, 2: dt ∝ h^2). The paper: SBDF4 "requires a small time step for
stability" (dt ∝ h, the issue's reading); CNLF runs at dt = 0.00125 with N = 1024. SBDF4 is
scanned bounded only, to N = 192: its scan costs ~40 s there, ~100 s at N = 256 and about ten
times more per doubling.

| scheme | N | paper | dt_max, tolerance 1e-3 | dt_max, bounded only | slope | verdict |
|---|---|---|---|---|---|---|
""" + "\n".join(dt_n) + f"""

![largest stable dt against N](dt_max_n.png)

sbdf3/4 amplify on the imaginary axis where the (kappa1, kappa2) block lives and blow up after a
number of steps that does not grow as dt falls; cnab2 (Crank-Nicolson with AB2, weakly unstable
on the whole imaginary axis) blows up before the collapse, sooner the smaller dt. klein_majda
refuses sbdf3, sbdf4 and cnab2 with these reasons (by the schemes' declared properties:
imaginary_axis_stable, stiff_decay, explicit_imaginary_limit) and runs the others.

### A bundle of three co-rotating filaments (`share/configs/bundle.toml`)

partner z, N = 256, dt = 0.0025, to t = 3: {b_info['status']}; invariant drift (run.json):
{b_drift}.

![bundle](bundle_gallery.png)

![bundle history](bundle_history.png)
"""
    return text
