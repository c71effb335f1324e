#!/usr/bin/python3
"""Sec. 7.5 (the Kirchhoff rod): runs share/configs/rod.toml (Fig. 15) and fig16.toml (Fig. 16)
to t = 12, draws them at the paper's snapshot times (plot3d.py --gallery) with Tw, Wr, Lk, E and
the closest contact against t, scans the largest stable dt of both formulations
(share/configs/rod_stability.toml, runner scan-dt): the report section kept as
share/report/kirchhoff/README.md (run by share/reproduce.py; `--only sec75` for this one), with
what the runs measure beside what the paper reports. quick skips the damping study and N = 512.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO, load, ratio_verdict, runner_env, strandrun  # noqa: E402

DIR, CACHE = "kirchhoff", "README.md"  # where share/reproduce.py keeps this section
RUNS = {
    "rod": ("share/configs/rod.toml", "Fig. 15", "0,1.6,2.1,2.6,4,12", 1.6, "clover"),
    "fig16": ("share/configs/fig16.toml", "Fig. 16", "0,1.2,2.4,2.8,4,6,12", 1.2, "plectoneme"),
}


# The damping pairs (eta1, eta2) of the end-state study; the paper gives none and reports that
# they change the rate, not the end state.
DAMPING = ((0.5, 0.5), (0.5, 2.0), (2.0, 2.0), (0.5, 0.05))
# Every IMEX scheme on Fig. 15 at the paper's dt to t = 4 (through the writhing), refusals
# overridden: which are stable, and how well each keeps Tw + Wr.
SCHEMES = ("sbdf1", "sbdf2", "sbdf3", "sbdf4", "cnab2", "cnlf", "ark213", "ars222", "ark324", "ark436")


def end_state(run):
    """What the last snapshot's centreline is: the share of nodes with a partner closer than 12
    grid spacings (pairs nearer than (pi/2) 12 in index excluded, as the contact law does), the
    interwinding order |<exp(2 pi i (i + j) / N)>| over those pairs (1 when they pair node i with
    c - i all along: two antiparallel arms, a plectoneme), the strongest Fourier mode of kappa(s)
    (3 for a three-lobed clover), and a name from those."""
    last = strandrun.load(run).snapshots[-1].fields
    x = np.column_stack([last["x"], last["y"], last["z"]])
    n = len(x)
    ds = np.linalg.norm(np.roll(x, -1, 0) - x, axis=1).sum() / n
    i, j = np.indices((n, n))
    k = np.abs(i - j)
    near = (np.linalg.norm(x[:, None] - x[None], axis=2) < 12 * ds) & (np.minimum(k, n - k) > np.pi / 2 * 12)
    pairs = (i + j)[near] % n
    order = float(np.abs(np.exp(2j * np.pi * pairs / n).mean())) if pairs.size else 0.0
    kappa = last["kappa"]
    mode = int(np.argmax(np.abs(np.fft.rfft(kappa - kappa.mean()))[1:n // 4]) + 1)
    name = "plectoneme (interwound)" if order > 0.9 else "clover (three lobes)" if mode == 3 else f"lobed (mode {mode})"
    return {"contact": float(near.any(1).mean()), "order": order, "mode": mode, "name": name}


def run_rod(runner, config, out, sets=(), check=True):
    """Runs the rod into out; its diagnostics and run.json."""
    shutil.rmtree(out, ignore_errors=True)
    cmd = [runner, "-q", "--model", "kirchhoff", "--config", os.path.join(REPO, config), "--output", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, env=runner_env(), check=check, capture_output=not check)
    run, diag = load(out)
    return diag, run.meta


def scheme_study(runner):
    """A row per scheme: how far it got, max |Lk - Lk(0)|, max closure, wall time."""
    rows = []
    for scheme in SCHEMES:
        out = os.path.join(REPO, "runs", "sec75", f"scheme_{scheme}")
        d, info = run_rod(runner, "share/configs/rod.toml", out,
                          [f"time.scheme={scheme}", "time.override_refusal=true", "time.t_end=4"], check=False)
        link = max(abs(r["link"] - d[0]["link"]) for r in d)
        closure = max(r["closure"] for r in d)
        verdict = "stable" if info["status"] == "completed" else f"blew up at t = {info['t_reached']:.3g}"
        keeps = "met" if info["status"] == "completed" and link <= 1e-3 else "**missed**"
        rows.append(f"| {scheme} | not printed | {verdict} | {link:.2g} | {closure:.2g} | {info['wall_seconds']:.1f} | "
                    f"{keeps} |")
    return rows


def scan(runner, n, sets):
    """dt_max of runner scan-dt on rod_stability.toml at N = n with the given overrides."""
    out = os.path.join(REPO, "runs", "sec75", f"scan_{n}_{len(sets)}.json")
    cmd = [runner, "scan-dt", "--model", "kirchhoff", "--config",
           os.path.join(REPO, "share", "configs", "rod_stability.toml"), "--set", f"grid.N={n}", "--json", out, "-q"]
    for s in sets:
        cmd += ["--set", s] if not s.startswith("ref:") else ["--reference-set", s[4:]]
    subprocess.run(cmd, env=runner_env(), check=True, capture_output=True)
    with open(out) as f:
        return json.load(f)["dt_max"]


def section(runner, report, quick):
    runner = os.path.abspath(runner)
    os.makedirs(report, exist_ok=True)
    rows, study = [], []
    for name, (config, figure, times, paper_start, paper_end) in RUNS.items():
        out = os.path.join(REPO, "runs", "sec75", name)
        d, _ = run_rod(runner, config, out)
        subprocess.run(["/usr/bin/python3", os.path.join(REPO, "share", "plot", "plot3d.py"), out, "--gallery", times,
                        "--history", "twist,writhe,link,energy,contact_distance"], check=True, capture_output=True)
        for kind in ("gallery", "history"):
            shutil.copy(os.path.join(out, f"{kind}.png"), os.path.join(report, f"{name}_{kind}.png"))
        start = next(r["t"] for r in d if r["kappa_max"] > 1.5)
        link = max(abs(r["link"] - d[0]["link"]) for r in d)
        closest = min(r["contact_distance"] for r in d)
        closure = max(r["closure"] for r in d)
        end = d[-1]
        state = end_state(out)
        same = paper_end in state["name"]
        rows.append(f"| {figure} (`{config}`) | {paper_start} / {start:.2g} | {paper_end} / {state['name']} | {link:.2g} "
                    f"| {closest:.3g} | {closure:.2g} | {end['twist']:.4g} | {end['writhe']:.4g} | {end['energy']:.4g} "
                    f"| end state {'agrees' if same else '**differs**'}; start {ratio_verdict(start, paper_start, 1.25)} |")
        for eta1, eta2 in DAMPING if not quick else ():
            sets = [f"model.eta1={eta1!r}", f"model.eta2={eta2!r}"]
            dd = run_rod(runner, config, os.path.join(REPO, "runs", "sec75", f"{name}_eta_{eta1}_{eta2}"), sets)[0]
            tail = dd[-1]
            begins = next(r["t"] for r in dd if r["kappa_max"] > 1.5)
            e = end_state(os.path.join(REPO, "runs", "sec75", f"{name}_eta_{eta1}_{eta2}"))
            study.append(f"| {figure} | {paper_end} (damping not printed) | {eta1:g} | {eta2:g} | {begins:.2g} | "
                         f"{e['name']} | {e['order']:.2f} | {e['contact']:.2f} | {e['mode']} | {tail['writhe']:.3f} | "
                         f"{tail['energy']:.4g} | {tail['kinetic']:.2g} | "
                         f"{'agrees' if paper_end in e['name'] else '**differs**'} |")
    schemes = scheme_study(runner)
    explicit = ["model.formulation=cartesian-rk4", "time.scheme=rk4", "ref:model.formulation=intrinsic",
                "ref:time.scheme=sbdf2"]
    table, first = [], None
    for n in (64, 128, 256) if quick else (64, 128, 256, 512):
        intrinsic = scan(runner, n, [])
        ark = scan(runner, n, ["time.scheme=ark324"])
        first = first or intrinsic
        flat = "agrees: no N-dependence" if abs(intrinsic / first - 1) <= 0.1 else "**depends on N**"
        if n <= 256:
            cartesian = scan(runner, n, explicit + [f"time.dt={12.0 / (n * n) / 2!r}"])
            table.append(f"| {n} | no time-step constraint | {intrinsic:.3g} | {ark:.3g} | {cartesian:.3g} | "
                         f"{intrinsic / cartesian:.3g} | {flat} |")
        else:
            table.append(f"| {n} | no time-step constraint | {intrinsic:.3g} | {ark:.3g} | (not run: about "
                         f"{12.0 / (n * n):.2g}) | about {intrinsic * n * n / 12.0:.3g} | {flat} |")
    damping = ("" if quick else """
### The end state against the damping

Each run to t = 12 with only (eta1, eta2) changed. Interwound order: |<exp(2 pi i (i + j)/N)>|
over node pairs (i, j) closer than 12 grid spacings (1: two antiparallel arms); contact share:
nodes with such a partner; kappa mode: the strongest Fourier mode of kappa(s).

| run | paper's end state | eta1 | eta2 | writhing starts | end state | interwound order | contact share | kappa mode | Wr(12) | E(12) | kinetic(12) | verdict |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(study) + "\n")
    text = """## §7.5 The Kirchhoff rod (`kirchhoff`, Figs. 15, 16)

N = 256, dt = 0.00125, ark324, Gamma = 1, contact stiffness M(d) (d0/d)^10 with d0 = 6 grid
spacings; damping eta1 = eta2 = 0.5 for Fig. 15, eta1 = 0.5, eta2 = 2 for Fig. 16 (the paper gives
none; the study below shows why Fig. 16's matters). The configs explain each choice.
"Writhing starts" is the first row with kappa_max > 1.5 (the ring has 1). The end state is named
from the last snapshot by `end_state()` in share/repro/sec75.py: interwound order > 0.9 is a
plectoneme; otherwise kappa(s)'s strongest mode 3 is a three-lobed clover. Verdict: the end state
the paper's; the start within 25 % of the paper's.

| run | writhing starts, paper / here | end state, paper / here | max \\|Lk - Lk(0)\\| | closest strands [L/N] | max closure | Tw(12) | Wr(12) | E(12) | verdict |
|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + """

The link number is conserved to the scheme's time error (the next table measures it for every
scheme at the paper's dt; the issue asks for 1e-3). The rods writhe earlier here than in the
paper. For Fig. 15 the bump's amplitude is our choice (eq. (104) is garbled), and a smaller bump
starts later; Fig. 16's perturbation is the paper's, and the damping (not given) barely moves the
start (the damping study's "writhing starts" column), so the gap there is unexplained: a
different time unit (mass or damping scaling) in the paper's runs is one candidate. The galleries (`rod_gallery.png`,
`fig16_gallery.png`) draw the rod as a tube of radius 3 grid spacings with a dark stripe along the
material normal N1.

![Fig. 15 gallery](rod_gallery.png)

![Fig. 15 history](rod_history.png)

![Fig. 16 gallery](fig16_gallery.png)

![Fig. 16 history](fig16_history.png)

### The schemes at the paper's dt

Fig. 15 (`share/configs/rod.toml`) to t = 4, through the writhing, with `time.scheme` changed and
the model's refusals overridden (`time.override_refusal`); wall time on this machine, one run
each. The model refuses sbdf3/4 (their implicit part amplifies on part of the imaginary axis,
where the bending waves are) and cnab2/cnlf (their Crank-Nicolson part leaves the stiff waves
undamped); `plugins/kirchhoff/model.cpp` says why in each refusal. The maxima are over the
diagnostics rows a run reached (a run that stopped early never saw the writhing). Verdict: the
issue's target, stable with max |Lk - Lk(0)| <= 1e-3.

| scheme | paper | at dt = 0.00125 | max \\|Lk - Lk(0)\\| | max closure | wall [s] | verdict |
|---|---|---|---|---|---|---|
""" + "\n".join(schemes) + "\n" + damping + """
### Largest stable dt (runner scan-dt, share/docs/stability.md; share/configs/rod_stability.toml)

A perturbed ring below the Michell threshold, t in [0, 0.5], tolerance 1e-3 on L, kappa_max and
the points against a reference run. The paper claims no time-step constraint for the intrinsic
method (it prints no table); the verdict asks whether its dt_max is the same (to 10 %) at every
N. The explicit one is RK4's stability, dt ~ 12 / N^2 (plugins/kirchhoff/test_cartesian.cpp).

| N | paper | intrinsic (sbdf2) | intrinsic (ark324) | cartesian-rk4 | ratio sbdf2 / rk4 | verdict |
|---|---|---|---|---|---|---|
""" + "\n".join(table) + "\n"
    return text
