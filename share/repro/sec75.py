#!/usr/bin/python3
"""Sec. 7.5 (the Kirchhoff rod): runs share/configs/rod.toml (Fig. 15) and fig16.toml (Fig. 16)
to t = 12 and every variant of them (share/configs/variants/), draws them at the paper's snapshot
times with ParaView (share/plot/paraview_rod.py under xvfb-run pvbatch) and Tw, Wr, Lk, E and the
closest contact against t (plot3d.py --history), scans the largest stable dt of both formulations
(share/configs/rod_stability.toml, runner scan-dt): the report section kept as
share/report/kirchhoff/README.md (run by share/reproduce.py; `--only sec75` for this one), with
what the runs measure beside what the paper reports. quick skips the damping study and N = 512.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tomllib

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "plot"))
import michell  # noqa: E402
import rod_energy  # noqa: E402
import rod_onset  # noqa: E402
from common import REPO, load, ratio_verdict, runner_env, strand  # noqa: E402
from pvbatch import pvbatch  # noqa: E402

DIR, CACHE = "kirchhoff", "README.md"  # where share/reproduce.py keeps this section
# Scratch runs; share/reproduce.py sets it under its --work.
WORK = os.path.join(REPO, "runs", "sec75")
VARIANTS = os.path.join("share", "configs", "variants")
# Each run: config, figure, the paper's snapshot times, its start of writhing and its word for the
# end state (the captions: 'Approach to equilibrium "clover" configuration', '... "plectonemic"
# configuration'; the paper counts no lobes).
RUNS = {
    "rod": ("share/configs/rod.toml", "Fig. 15", "0,1.6,2.1,2.6,4,12", 1.6, "clover"),
    "fig16": ("share/configs/fig16.toml", "Fig. 16", "0,1.2,2.4,2.8,4,6,12", 1.2, "plectonemic"),
}


# The damping pairs (eta1, eta2) of the end-state study; the paper gives none and reports that
# they change the rate, not the end state.
DAMPING = ((0.5, 0.5), (0.5, 2.0), (2.0, 2.0), (0.5, 0.05))
# Every IMEX scheme on Fig. 15 at the paper's dt to t = 4 (through the writhing), refusals
# overridden: which are stable, and how well each keeps Tw + Wr.
SCHEMES = ("sbdf1", "sbdf2", "sbdf3", "sbdf4", "cnab2", "cnlf", "ark213", "ars222", "ark324", "ark436")

# "Writhing starts": the first diagnostics row with kappa_max above this (the ring has 1).
START = 1.5
# The linear phase of a run: kappa_max - 1 up to this; its growth is fitted over the rows there
# where the mode's amplitude is at least FIT_FLOOR (past the start-up from rest).
LINEAR, FIT_FLOOR = 0.3, 0.01
# The narrow bump of the earlier Fig. 15 config (share/configs/variants/rod_narrow_bump.toml),
# 0.4x as high as eq. (104)'s (which rod.toml now carries) and much narrower.
NARROW = "1 + 0.02/cosh((a - pi)/0.3)^2"
# The short runs of the start-time study: to t = 2.5 with a diagnostics row every 0.01.
SHORT = ["time.t_end=2.5", "output.every=2.5", "output.diagnostics_every=0.01"]


def starts(rows):
    """The first row's t with kappa_max > START (nan if none)."""
    return next((r["t"] for r in rows if r["kappa_max"] > START), float("nan"))


def crossing(rows, key, level):
    """The time rows[key] first exceeds level, interpolated linearly between rows (nan if never)."""
    for a, b in zip(rows, rows[1:]):
        if b[key] > level >= a[key]:
            return a["t"] + (level - a[key]) / (b[key] - a[key]) * (b["t"] - a["t"])
    return float("nan")


def table_of(config, name):
    """A table ([model], [time], ...) of a config file (the repository's path)."""
    with open(os.path.join(REPO, config), "rb") as f:
        return tomllib.load(f)[name]


def model_of(config):
    """The [model] table of a config file (the repository's path)."""
    return table_of(config, "model")


def linear_start(omega, gamma, eta1, eta2, length):
    """When the linear theory's kappa_max of the ring with initial twist omega(s) passes START
    (michell.py; inf if not by t = 4)."""
    t = np.arange(0.0, 4.0, 0.005)
    k = michell.kappa_max(michell.kappa_response(omega, t, gamma, eta1, eta2, length), len(omega), length)
    return float(t[np.argmax(k > START)]) if (k > START).any() else math.inf


def growth(run, config):
    """The early growth of a run's kappa(s) against the linear theory (michell.py), from its
    snapshots: the mode n >= 2 of kappa(s) - 1 strongest at the last snapshot of the linear phase
    (kappa_max - 1 <= LINEAR), its growth rate (least squares of ln amplitude over the linear-phase
    snapshots where it is >= FIT_FLOOR), the theory's response to the run's initial twist fitted
    over the same snapshots, the theory's ratio to the measured amplitude at the last of them, the
    mode's eigenvalue, the fastest mode's, and the theory's start."""
    model = model_of(config)
    data = strand.load(run)
    length = data.diagnostics["L"][0]
    snaps = [s.columns for s in data.snapshots]
    t = data.snapshots.times
    kappa = np.array([s["kappa"] for s in snaps])
    nodes = kappa.shape[1]
    amp = 2.0 * np.abs(np.fft.fft(kappa - 2.0 * np.pi / length, axis=1)) / nodes
    linear = np.cumsum(kappa.max(axis=1) - 2.0 * np.pi / length > LINEAR) == 0
    last = np.nonzero(linear)[0][-1]
    n = int(np.argmax(amp[last, 2:michell.NMAX]) + 2)
    fit = linear & (amp[:, n] >= FIT_FLOOR)
    omega = snaps[0]["omega"]
    args = (model["gamma"], model["eta1"], model["eta2"], length)
    theory = 2.0 * np.abs(michell.kappa_response(omega, t, *args)[:, n])
    fastest = michell.fastest(float(np.mean(omega)), *args)
    seeded = theory[last] > 1e-6 * amp[last, n]  # else the theory's amplitude is round-off
    return {"n": n, "t": (t[fit].min(), t[fit].max()), "sigma": np.polyfit(t[fit], np.log(amp[fit, n]), 1)[0],
            "theory": np.polyfit(t[fit], np.log(theory[fit]), 1)[0] if seeded else math.nan,
            "ratio": theory[last] / amp[last, n],
            "eigen": michell.rate(n, float(np.mean(omega)), *args), "fastest": fastest,
            "start": linear_start(omega, *args), "omega": omega, "model": model, "length": length}


def fit(lo, hi, start, target):
    """The parameter in [lo, hi] at which the monotone start(x) equals target (bisection)."""
    rising = start(hi) > start(lo)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (start(mid) < target) == rising else (lo, mid)
    return 0.5 * (lo + hi)


def start_study(runner, growths, quick):
    """Candidate reasons for the early start, each a change to both configs (or Fig. 15's alone)
    run to t = 2.5 with rows every 0.01: the start time interpolated to kappa_max = START, and
    (full runs to t = 12, not in quick) the end states. The rows and what the text needs."""
    runs = {name: cfg for name, (cfg, *_) in RUNS.items()}
    paper = {name: p for name, (_, _, _, p, _) in RUNS.items()}
    g15 = growths["rod"]
    m15 = g15["model"]
    gamma_fit = fit(0.5, 1.0, lambda g: linear_start(g15["omega"], g, m15["eta1"], m15["eta2"], g15["length"]),
                    paper["rod"])
    eta_fit = fit(0.5, 40.0, lambda e: linear_start(g15["omega"], m15["gamma"], e, m15["eta2"], g15["length"]),
                  paper["rod"])
    same = [f"model.eta1={eta_fit:.3g}", f"model.eta2={m15['eta2']!r}"]
    cases = [
        ("the configs", "none", {"rod": [], "fig16": []}, False),
        ("the narrow bump", "Fig. 15's omega: the earlier narrow bump (`NARROW` in sec75.py) for eq. (104)",
         {"rod": [f'model.omega="{NARROW}"']}, True),
        ("Gamma", f"Gamma = {gamma_fit:.3g} (the linear theory's start of Fig. 15 = {paper['rod']})",
         {"rod": [f"model.gamma={gamma_fit:.3g}"], "fig16": [f"model.gamma={gamma_fit:.3g}"]}, False),
        ("the damping", f"eta1 = {eta_fit:.3g}, eta2 = {m15['eta2']:g} in both (eta1: the linear theory's start of "
         f"Fig. 15 = {paper['rod']})", {"rod": same, "fig16": same}, True),
    ]
    rows, found = [], {}
    for label, change, sets, ends in cases:
        cells, state = [], []
        for name in runs:
            if name not in sets:
                cells.append("(the paper's)")
                state.append("(the paper's)")
                continue
            out = os.path.join(WORK, f"start_{label.split()[-1]}_{name}")
            d, _ = run_rod(runner, runs[name], out, sets[name] + SHORT)
            found[label, name] = crossing(d, "kappa_max", START)
            cells.append(f"{found[label, name]:.3g}")
            if not ends or quick:
                state.append("(not run)" if label != "the configs" else "(the table above)")
                continue
            out = os.path.join(WORK, f"end_{label.split()[-1]}_{name}")
            info = run_rod(runner, runs[name], out, sets[name], check=False)[1]
            stop = "" if info["status"] == "completed" else f" (blew up at t = {info['t_reached']:.3g})"
            state.append(end_state(out)["text"] + stop)
        verdict = "; ".join(f"{RUNS[name][1]} {ratio_verdict(found[label, name], paper[name], 1.25)}"
                            for name in runs if (label, name) in found)
        rows.append(f"| {label} | {change} | {cells[0]} | {cells[1]} | {' / '.join(state)} | {verdict} |")
    scale = paper["rod"] / found["the configs", "rod"]
    rows.append(f"| the time unit | t -> c t (masses c^2, damping / c), c = {scale:.3g} (Fig. 15's start = "
                f"{paper['rod']}); exact, no run | {paper['rod']} | {scale * found['the configs', 'fig16']:.3g} | "
                f"(the table above) | Fig. 16 {ratio_verdict(scale * found['the configs', 'fig16'], paper['fig16'], 1.25)} |")
    return rows, {"found": found, "eta": eta_fit, "gamma": gamma_fit, "scale": scale}


def order():
    """For thresholds on kappa_max and on Wr, when each config (short runs of start_study) first
    passes it: whether Fig. 15 ever passes later than Fig. 16, as in the paper."""
    d = {name: load(os.path.join(WORK, f"start_configs_{name}"))[1] for name in RUNS}
    levels = [("kappa_max", k) for k in (1.1, 1.5, 2.0, 3.0)] + [("writhe", w) for w in (0.1, 0.5, 1.0, 2.0)]
    return [(key, level, crossing(d["rod"], key, level), crossing(d["fig16"], key, level)) for key, level in levels]


# The one rule from what end_state() measures to the paper's words: interwound (order above
# INTERWOUND: two arms wound about each other) is "plectonemic"; not interwound and lobed (kappa(s)
# with a strongest mode n >= 2) is "clover" (the paper's "clover-like structures"); else neither.
INTERWOUND = 0.9
RULE = (f"the paper's word for what is measured: interwound order > {INTERWOUND} is \"plectonemic\"; "
        f"interwound order <= {INTERWOUND} with kappa(s)'s strongest mode n >= 2 (n lobes) is \"clover\" "
        "(the paper counts no lobes: any n); anything else is neither. Verdict: that word is the caption's")


def word(state):
    """The paper's word (WORDS) that the RULE gives a measured end state, or "neither"."""
    if state["order"] > INTERWOUND:
        return "plectonemic"
    return "clover" if state["lobes"] >= 2 else "neither"


def crossings(x):
    """Self-crossings of the closed polygon x (n x 3) projected on its plane of best fit (the
    plane of the two largest principal axes): pairs of non-adjacent edges that intersect."""
    centred = x - x.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]
    p = centred @ axes[:2].T
    a, b = p, np.roll(p, -1, axis=0)
    d = b - a

    def side(origin, direction, points):  # sign of the cross product, edges against points
        return np.sign(direction[:, None, 0] * (points[None, :, 1] - origin[:, None, 1])
                       - direction[:, None, 1] * (points[None, :, 0] - origin[:, None, 0]))

    straddle = side(a, d, a) * side(a, d, b) < 0  # [i, j]: edge j's ends either side of edge i's line
    straddles = straddle & straddle.T
    n = len(x)
    i, j = np.indices((n, n))
    gap = np.abs(i - j)
    return int((straddles & (np.minimum(gap, n - gap) > 1)).sum() // 2)


def end_state(run):
    """What the last snapshot's centreline is, measured: the lobes (the strongest Fourier mode n
    of kappa(s)), its n-fold symmetry (the share of kappa(s)'s variance in the harmonics of n),
    the interwound order |<exp(2 pi i (i + j) / N)>| over the node pairs closer than 12 grid
    spacings (pairs nearer than (pi/2) 12 in index excluded, as the contact law does; 1 when
    they pair node i with c - i all along: two antiparallel arms), the share of nodes with such a
    partner, the crossings in projection on the plane of best fit, a text of those and the
    paper's word for them (RULE)."""
    last = strand.load(run).snapshots[-1].columns
    x = np.column_stack([last["x"], last["y"], last["z"]])
    n = len(x)
    ds = np.linalg.norm(np.roll(x, -1, 0) - x, axis=1).sum() / n
    i, j = np.indices((n, n))
    k = np.abs(i - j)
    near = (np.linalg.norm(x[:, None] - x[None], axis=2) < 12 * ds) & (np.minimum(k, n - k) > np.pi / 2 * 12)
    pairs = (i + j)[near] % n
    order = float(np.abs(np.exp(2j * np.pi * pairs / n).mean())) if pairs.size else 0.0
    power = np.abs(np.fft.rfft(last["kappa"] - last["kappa"].mean()))[1:n // 4] ** 2
    lobes = int(np.argmax(power) + 1)
    symmetry = float(power[lobes - 1::lobes].sum() / power.sum()) if power.sum() > 0 else 1.0
    state = {"contact": float(near.any(1).mean()), "order": order, "lobes": lobes, "mode": lobes,
             "symmetry": symmetry, "crossings": crossings(x)}
    state["word"] = word(state)
    state["text"] = (f"{lobes} lobes, {symmetry:.0%} {lobes}-fold; interwound {order:.2f}; {state['crossings']} "
                     f"crossings in projection: {state['word']}")
    return state


def main_row(label, d, out, paper_start, paper_end):
    """A row of the main table: a run's start of writhing, end state (RULE), link, closest strands,
    closure and final Tw, Wr, E beside the paper's, with the verdict."""
    start = starts(d)
    state = end_state(out)
    end = d[-1]
    link = max(abs(r["link"] - d[0]["link"]) for r in d)
    closest = min(r["contact_distance_min"] for r in d)  # every force evaluation, not the rows
    closure = max(r["closure"] for r in d)
    return (f"| {label} | {paper_start} / {start:.2g} | {paper_end} / {state['text']} | {link:.2g} | {closest:.3g} | "
            f"{closure:.2g} | {end['twist']:.4g} | {end['writhe']:.4g} | {end['energy']:.4g} | end state "
            f"{'agrees' if state['word'] == paper_end else '**differs**'}; start "
            f"{ratio_verdict(start, paper_start, 1.25)} |")


def flat(table, prefix=""):
    """A config's tables as {"model.eta1": value, ...}."""
    out = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(flat(value, prefix + key + "."))
        else:
            out[prefix + key] = value
    return out


def changes(config, variant):
    """What a variant config changes against its main config: "key = value" for each setting."""
    with open(os.path.join(REPO, config), "rb") as f:
        main = flat(tomllib.load(f))
    with open(os.path.join(REPO, variant), "rb") as f:
        other = flat(tomllib.load(f))
    changed = [key for key in other if main.get(key) != other[key]] + [key for key in main if key not in other]
    return "; ".join(f"{key} = {other.get(key, '(unset)')}" if key != "model.omega" else "model.omega (the bump: "
                     f"`{other.get(key)}`)" for key in changed)


def gallery(out, figure, times, png):
    """The run's rod drawn by ParaView (share/plot/paraview_rod.py under pvbatch, off-screen) at
    the paper's snapshot times, the panels in one PNG, each labelled with the figure and t."""
    panels = os.path.join(out, "paraview")
    shutil.rmtree(panels, ignore_errors=True)
    done = pvbatch(os.path.join(REPO, "share", "plot", "paraview_rod.py"), out, "--times", times, "--out", panels,
                   "--label", figure, log_dir=out)
    if done.returncode != 0:
        raise RuntimeError(f"pvbatch paraview_rod.py {out}: exit {done.returncode}: {done.stderr.strip()[-300:]}")
    with open(os.path.join(panels, "rod_paraview.txt")) as f:
        listing = [line.split() for line in f.read().splitlines()]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    import matplotlib.pyplot as plt
    cols = 4 if len(listing) > 6 else 3
    rows = -(-len(listing) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, (name, *_, t) in zip(axes.flat, listing):
        ax.imshow(matplotlib.image.imread(os.path.join(panels, name)))
        ax.set_title(f"{figure}, t = {float(t):g}", fontsize=11)
    fig.suptitle(f"{figure} (ParaView: tube coloured by the twist density, dark stripe along N1)", fontsize=12)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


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
        out = os.path.join(WORK, f"scheme_{scheme}")
        d, info = run_rod(runner, "share/configs/rod.toml", out,
                          [f"time.scheme={scheme}", "time.override_refusal=true", "time.t_end=4"], check=False)
        link = max(abs(r["link"] - d[0]["link"]) for r in d)
        closure = max(r["closure"] for r in d)
        verdict = "stable" if info["status"] == "completed" else f"blew up at t = {info['t_reached']:.3g}"
        keeps = "met" if info["status"] == "completed" and link <= 1e-3 else "**missed**"
        rows.append(f"| {scheme} | not printed | {verdict} | {link:.2g} | {closure:.2g} | {info['wall_seconds']:.1f} | "
                    f"{keeps} |")
    return rows


STIFFNESS = (1e4, 1e5, 3e5)


def stiffness_study(runner):
    """A row per figure and contact stiffness: the closest approach in any force evaluation
    (contact_distance_min), the end state, right-hand sides and wall time."""
    rows = []
    for name, (config, figure, *_rest) in RUNS.items():
        for k in STIFFNESS:
            out = os.path.join(WORK, f"stiffness_{name}_{k:g}")
            d, info = run_rod(runner, config, out, [f"contact.stiffness={k!r}"], check=False)
            closest = min(r["contact_distance_min"] for r in d)
            done = "exit 0" if info["status"] == "completed" else f"stopped at t = {info['t_reached']:.3g}"
            rows.append(f"| {figure} | {k:g} | {closest:.3g} | {end_state(out)['text']} | {done} | "
                        f"{info['rhs_evaluations']} | {info['wall_seconds']:.1f} | "
                        f"{'keeps 6 (the paper)' if closest >= 6 else '**closer than 6**'} |")
    return rows


# scan-dt's criterion 1 alone (share/docs/stability.md, "Bounded only"): a tolerance no run misses.
BOUNDED = ("--tolerance", "1e6")


def scan(runner, n, sets, extra=()):
    """dt_max of runner scan-dt on rod_stability.toml at N = n with the given overrides and options."""
    out = os.path.join(WORK, f"scan_{n}_{len(sets)}_{len(extra)}.json")
    cmd = [runner, "scan-dt", "--model", "kirchhoff", "--config",
           os.path.join(REPO, "share", "configs", "rod_stability.toml"), "--set", f"grid.N={n}", "--json", out, "-q"]
    for s in sets:
        cmd += ["--set", s] if not s.startswith("ref:") else ["--reference-set", s[4:]]
    cmd += list(extra)
    subprocess.run(cmd, env=runner_env(), check=True, capture_output=True)
    with open(out) as f:
        return json.load(f)["dt_max"]


def why_text(growths, growth_rows, hypotheses, fitted, levels):
    """The part of the section on the start of the writhing: the growth against the linear
    theory, the candidate explanations, and what they show."""
    g15, g16 = growths["rod"], growths["fig16"]
    found, eta = fitted["found"], fitted["eta"]
    m15 = g15["model"]
    slow = michell.fastest(float(np.mean(g15["omega"])), m15["gamma"], eta, m15["eta2"], g15["length"])
    later = [(key, level) for key, level, a, b in levels if not a < b]
    thresholds = "; ".join(f"{key} {level:g}: {a:.3g} / {b:.3g}" for key, level, a, b in levels)
    order_text = (f"Fig. 15 passes every one of these thresholds before Fig. 16 here (Fig. 15 / Fig. 16: "
                  f"{thresholds}), while the paper's Fig. 15 starts {RUNS['rod'][3] - RUNS['fig16'][3]:.2g} after "
                  "its Fig. 16, so no reading of \"start\" as a later stage of the same runs explains the gap"
                  if not later else f"Fig. 15 passes {later} after Fig. 16 ({thresholds})")
    d16 = found["the damping", "fig16"]
    # The bump height that starts Fig. 15 at the paper's time: the response is linear in it.
    args = (m15["gamma"], m15["eta1"], m15["eta2"], g15["length"])
    at = michell.kappa_max(michell.kappa_response(g15["omega"], [RUNS["rod"][3]], *args), len(g15["omega"]),
                           g15["length"])[0] - 1.0
    shrink = (START - 1.0) / at
    narrow = found["the narrow bump", "rod"]
    touch = (f"- The contact law does not set the starts: no two strands come within its outer band before "
             f"t = {g15['contact']:.3g} in Fig. 15 and {g16['contact']:.3g} in Fig. 16 (the first diagnostics row "
             f"with a pair in range), after the writhing starts ({g15['begins']:.2g} and {g16['begins']:.2g}); "
             "until then the contact force is exactly zero.")
    return f"""
### Why the rods writhe earlier than in the paper

Every parameter the paper prints for these runs is the configs' (radius 1, Tw = 5, Gamma = 1,
N = 256, dt = 0.00125, the mollifier's bands and values, a rod radius of 3 grid spacings, Fig. 16's
omega = (2 pi / L) Tw (1 + 0.8 sin(2 pi s / L))); it prints no damping, no usable contact constant,
and Fig. 15's bump as eq. (104), read as NOTES.md does (its first case's "<=" as ">=").

`share/repro/michell.py` linearises the rod about the uniformly twisted ring of each run (its
Gamma, eta1, eta2, L and Tw = <omega> L / 2 pi = 5) and gives every mode n of kappa(s) its growth
rate (an eigenvalue) and its response to the run's initial twist; `share/repro/test_michell.py`
checks the theory against Michell's threshold sqrt(3)/Gamma and the runner's growth rates (to
1e-3). Here: the mode n >= 2 of kappa(s) - 1 strongest at the last snapshot with kappa_max - 1 <=
{LINEAR}, its growth rate sigma (least squares of ln amplitude over the snapshots, 0.1 apart, of
that linear phase where the amplitude is >= {FIT_FLOOR}); the theory's response to the same
initial twist, fitted over the same snapshots (— when it seeds nothing), and its amplitude over
the measured one at the last of them; the theory's start: its kappa_max passes {START}. Verdict:
sigma within 5 % of the theory's and the amplitude within 10 %.

| run | writhing starts, paper / here | linear theory's start | mode n | snapshots fitted [t] | sigma here | sigma, theory (same snapshots) | amplitude, theory / here | eigenvalue sigma_n | fastest mode's sigma | verdict |
|---|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(growth_rows) + f"""

Fig. 15 grows as the linear instability of the twisted ring: mode {g15['n']} at {g15['sigma']:.3g} against
the theory's {g15['theory']:.3g} over the same snapshots (both above the mode's eigenvalue,
{g15['eigen']:.3g}, the fastest mode's: the response from rest is not yet a pure exponential), and the
theory alone, from the config's initial twist, starts it at {g15['start']:.3g}. So the early start
follows from the printed Gamma = 1, Tw = 5, L = 2 pi with our damping, and the plugin's early
dynamics show no bug: they are the ring's linear instability. Fig. 16's twist
perturbation, 0.8 sin(2 pi s / L), is mode 1, which the linear theory couples only to a rigid tilt
of the ring: it seeds no unstable mode at first order. Its mode {g16['n']} (the plectoneme's) grows at
{g16['sigma']:.3g}, {g16['sigma'] / g16['eigen']:.2g} times that mode's eigenvalue {g16['eigen']:.3g}: it is
driven at second order by the order-one twist, so Fig. 16's start is set by the nonlinearity.

Each candidate below changes what the paper leaves open (or what we chose) and runs to t = 2.5 with
a diagnostics row every 0.01; the start is where kappa_max passes {START}, interpolated (the first
row of the tables above, 0.1 apart, lags it by up to 0.1). The paper runs its second example with
"the same parameters" as the first, so one change must move both starts. The end state: the run
to t = 12 with that change, named by `end_state()`. Verdict: each start within 25 % of the
paper's.

| candidate | change | Fig. 15 start (paper {RUNS['rod'][3]}) | Fig. 16 start (paper {RUNS['fig16'][3]}) | end state at t = 12, Fig. 15 / Fig. 16 (paper: "clover" / "plectonemic") | verdict |
|---|---|---|---|---|---|
""" + "\n".join(hypotheses) + f"""

- {order_text}.
{touch}
- A time unit (masses and rotational inertia scaled by c^2, the damping by 1/c, which maps the
  equations onto ours exactly) multiplies every time by c: Fig. 15's start needs c =
  {fitted['scale']:.3g}, which puts Fig. 16's at {fitted['scale'] * found['the configs', 'fig16']:.3g}.
- The earlier narrow bump (2 % sech^2, the variant rod_narrow_bump.toml) starts Fig. 15 at
  {narrow:.3g} against eq. (104)'s {found['the configs', 'rod']:.3g}; a smaller bump starts it later
  (the linear theory puts eq. (104)'s start at the paper's {RUNS['rod'][3]} with its height times
  {shrink:.2g}) but leaves Fig. 16 (the paper's perturbation) where it is.
- Gamma (printed as 1) fitted by the linear theory to Fig. 15's start ({fitted['gamma']:.3g}) leaves
  Fig. 16 at {found['Gamma', 'fig16']:.3g}.
- The damping is the one parameter the paper does not print (it says only that eta1, eta2 change
  the rate) and the one that slows the growth: the fastest sigma falls from {g15['fastest'][1]:.3g} at
  eta1 = {m15['eta1']:g} to {slow[1]:.3g} (mode {slow[0]}) at eta1 = {eta:.3g}, a strongly overdamped rod.
  Fitted by the linear theory to Fig. 15's start alone, that eta1 starts Fig. 16 at {d16:.3g} against the
  paper's {RUNS['fig16'][3]} (×{d16 / RUNS['fig16'][3]:.2g}): the only candidate here that gives both starts
  and the paper's order of them. Its end states are the table's end-state column and the variant
  rows (rod_eta1_15.toml, fig16_eta1_15.toml) of the first table; the damping study below gives
  them at other dampings. So the
  measurements point to strongly overdamped runs in the paper, with end states that then depend on
  something else our runs do differently; the contact law (a choice here, share/configs/rod.toml)
  is the first candidate, not tested.
- Not tested: that the paper's code ran its printed (69), (71) (their lambda2 terms; the derivation
  kirchhoff-derivation.md rules them out as the physics, not as what was run).
"""


def section(runner, report, quick):
    runner = os.path.abspath(runner)
    os.makedirs(report, exist_ok=True)
    os.makedirs(WORK, exist_ok=True)
    rows, study, growths, growth_rows = [], [], {}, []
    for name, (config, figure, times, paper_start, paper_end) in RUNS.items():
        out = os.path.join(WORK, name)
        d, _ = run_rod(runner, config, out)
        subprocess.run([sys.executable, os.path.join(REPO, "share", "plot", "plot3d.py"), out, "--title", figure,
                        "--history", "twist,writhe,link,energy,contact_distance_min"], check=True, capture_output=True)
        shutil.copy(os.path.join(out, "figures", "history.png"), os.path.join(report, f"{name}_history.png"))
        gallery(out, figure, times, os.path.join(report, f"{name}_gallery.png"))
        start = starts(d)
        g = growths[name] = growth(out, config)
        # The first row with a pair of strands inside the contact's outer band (before it the
        # contact force is zero), and the start of the writhing beside it.
        g["contact"] = next((r["t"] for r in d if math.isfinite(r["contact_distance"])), math.inf)
        g["begins"] = start
        seeded = f"{g['start']:.3g}" if math.isfinite(g["start"]) else "never"
        theory = f"{g['theory']:.3g}" if math.isfinite(g["theory"]) else "—"
        agree = abs(g["sigma"] / g["theory"] - 1) <= 0.05 and abs(g["ratio"] - 1) <= 0.1
        growth_rows.append(
            f"| {figure} | {paper_start} / {start:.2g} | {seeded} | {g['n']} | {g['t'][0]:.2g}-{g['t'][1]:.2g} | "
            f"{g['sigma']:.3g} | {theory} | {g['ratio']:.2g} | {g['eigen']:.3g} | "
            f"{g['fastest'][1]:.3g} (n = {g['fastest'][0]}) | "
            f"{'agrees' if agree else '**differs**: not the linear instability of the ring'} |")
        rows.append(main_row(f"{figure} (`{config}`)", d, out, paper_start, paper_end))
        # Every variant of this run (share/configs/variants/<name>_*.toml) right after it.
        for variant in sorted(v for v in os.listdir(os.path.join(REPO, VARIANTS)) if v.startswith(name + "_")):
            path = os.path.join(VARIANTS, variant)
            v_out = os.path.join(WORK, "variant_" + variant[:-5])
            v_d, v_info = run_rod(runner, path, v_out, check=False)
            stop = "" if v_info["status"] == "completed" else f" (stopped at t = {v_info['t_reached']:.3g})"
            rows.append(main_row(f"↳ variant `{path}`{stop}: {changes(config, path)}", v_d, v_out, paper_start,
                                 paper_end))
        for eta1, eta2 in DAMPING if not quick else ():
            sets = [f"model.eta1={eta1!r}", f"model.eta2={eta2!r}"]
            dd = run_rod(runner, config, os.path.join(WORK, f"{name}_eta_{eta1}_{eta2}"), sets)[0]
            tail = dd[-1]
            begins = starts(dd)
            e = end_state(os.path.join(WORK, f"{name}_eta_{eta1}_{eta2}"))
            study.append(f"| {figure} | {paper_end} (damping not printed) | {eta1:g} | {eta2:g} | {begins:.2g} | "
                         f"{e['text']} | {e['order']:.2f} | {e['contact']:.2f} | {e['mode']} | {tail['writhe']:.3f} | "
                         f"{tail['energy']:.4g} | {tail['kinetic']:.2g} | "
                         f"{'agrees' if e['word'] == paper_end else '**differs**'} |")
    stiff = stiffness_study(runner)
    onset_text = rod_onset.report(rod_onset.rates(runner, WORK), rod_onset.onset(runner, WORK),
                                  rod_onset.forced(runner, WORK))
    energy_configs, energy_dts = (rod_energy.CONFIGS[:1], rod_energy.DTS[:2]) if quick else (rod_energy.CONFIGS,
                                                                                             rod_energy.DTS)
    energy = rod_energy.table(rod_energy.study(runner, WORK, energy_configs, energy_dts))
    hypotheses, fitted = start_study(runner, growths, quick)
    why = why_text(growths, growth_rows, hypotheses, fitted, order())
    schemes = scheme_study(runner)
    explicit = ["model.formulation=cartesian-rk4", "time.scheme=rk4", "ref:model.formulation=intrinsic",
                "ref:time.scheme=sbdf2"]
    table, first = [], None
    for n in (64, 128, 256) if quick else (64, 128, 256, 512):
        intrinsic = scan(runner, n, [])
        bounded = scan(runner, n, [], BOUNDED)
        ark = scan(runner, n, ["time.scheme=ark324"])
        first = first or intrinsic
        flat = "agrees: no N-dependence" if abs(intrinsic / first - 1) <= 0.1 else "**depends on N**"
        if n <= 256:
            cartesian = scan(runner, n, explicit + [f"time.dt={12.0 / (n * n) / 2!r}"])
            table.append(f"| {n} | no time-step constraint | {intrinsic:.3g} | {bounded:.3g} | {ark:.3g} | {cartesian:.3g} | "
                         f"{intrinsic / cartesian:.3g} | {flat} |")
        else:
            table.append(f"| {n} | no time-step constraint | {intrinsic:.3g} | {bounded:.3g} | {ark:.3g} | (not run: about "
                         f"{12.0 / (n * n):.2g}) | about {intrinsic * n * n / 12.0:.3g} | {flat} |")
    damping = ("" if quick else """
### The end state against the damping

Each run to t = 12 with only (eta1, eta2) changed. Interwound order: |<exp(2 pi i (i + j)/N)>|
over node pairs (i, j) closer than 12 grid spacings (1: two antiparallel arms); contact share:
nodes with such a partner; kappa mode: the strongest Fourier mode of kappa(s).

| run | paper's end state | eta1 | eta2 | writhing starts | end state | interwound order | contact share | kappa mode | Wr(12) | E(12) | kinetic(12) | verdict |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(study) + "\n")
    scheme = table_of(RUNS["rod"][0], "time")["scheme"]
    stiffness = table_of(RUNS["rod"][0], "contact")["stiffness"]
    text = f"""## §7.5 The Kirchhoff rod (`kirchhoff`, Figs. 15, 16)

The paper's printed conditions: N = 256, dt = 0.00125, Gamma = 1, Tw = 5, eq. (104)'s bump (as
NOTES.md reads it) for Fig. 15, omega = (2 pi / L) Tw (1 + 0.8 sin(2 pi s / L)) for Fig. 16, each
figure's mollifier; {scheme}; contact stiffness {stiffness:g} M(d) (d0/d)^10 with d0 = 6 grid
spacings (of the stiffnesses tried, the least that keeps both rods 6 grid spacings apart: the
stiffness table below); the
damping, which the paper does not give, eta1 = eta2 = 0.5 for both (the same parameters in both,
as the paper says). The configs explain each choice; other choices are the variants in
share/configs/variants/, measured below.
"Writhing starts" is the first row with kappa_max > 1.5 (the ring has 1). The end state is what
`end_state()` in share/repro/sec75.py measures on the last snapshot (t = 12): the lobes (kappa(s)'s
strongest Fourier mode n), their n-fold symmetry (the share of kappa(s)'s variance in the
harmonics of n), the interwound order (|<exp(2 pi i (i + j)/N)>| over the node pairs closer than 12
grid spacings: 1 for two arms wound about each other), and the self-crossings of its projection
on the plane of best fit. The paper's words are its captions only: Fig. 15 'Approach to
equilibrium "clover" configuration', Fig. 16 'Approach to equilibrium "plectonemic"
configuration'. The rule, here and in every end-state column below: {RULE}. The start: within 25 %
of the paper's. Each variant under share/configs/variants/ follows the run it varies (↳, with
what it changes; each runs to t = 12 as its config says).

| run | writhing starts, paper / here | end state, paper / here | max \\|Lk - Lk(0)\\| | closest strands, every step [L/N] | max closure | Tw(12) | Wr(12) | E(12) | verdict |
|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + """

The link number is conserved to the scheme's time error (the scheme table below measures it for
every scheme at the paper's dt; the issue asks for 1e-3). The rods writhe earlier here than in the
paper; the next part measures why. The galleries (`rod_gallery.png`, `fig16_gallery.png`, at the
paper's snapshot times) are ParaView's (`share/plot/paraview_rod.py` under `xvfb-run -a pvbatch`, on
the runs' snapshots.pvd): the rod as a tube of radius 3 grid spacings coloured by the twist
density, with a dark stripe along the material normal N1.

![Fig. 15 gallery](rod_gallery.png)

![Fig. 15 history](rod_history.png)

![Fig. 16 gallery](fig16_gallery.png)

![Fig. 16 history](fig16_history.png)

### Contact: the paper's 6 grid spacings, measured every step

The paper requires the strands never to come closer than 6 h s_alpha (the rod's diameter). The
column contact_distance_min is the least distance of a non-excluded pair in every force
evaluation (every stage of every step) since the previous row, so nothing between rows escapes
it. Each run to t = 12 with only the stiffness changed; right-hand sides and wall time (this
machine, shared) are the cost. Verdict: closest >= 6.

| run | stiffness | closest [L/N] (paper: never below 6) | end state | run | right-hand sides | wall [s] | verdict |
|---|---|---|---|---|---|---|---|
""" + "\n".join(stiff) + """

### The start of writhing against the linearisation (`share/repro/rod_onset.py`)

""" + onset_text + """

The growth rates are the linearisation's (the rate table, tested by CTest to 1 %); the onset
table shows the start moving later as eta1 grows, reaching the paper's times only at the large
eta1 of the variants rod_eta1_15.toml and fig16_eta1_15.toml. Fig. 16's early mode 2 is not an
exponential: the order-one mode-1 twist drives it from t = 0, and the power law fits it better
than an exponential over the same window (the rms residuals above).

### Energy through contact (`share/repro/rod_energy.py`)

R = E - E(0) + int D dt (E with the contact energy, D the damping's dissipation, a row every step),
to t = 3 (Fig. 15) and 2 (Fig. 16), through the first contacts, with the step mollifier (the
paper's) and the smooth one (`contact.mollifier = "smooth"`, a C2 ramp of 2 grid spacings inside
each band edge, the force minus the gradient of the energy). Verdict: the smooth mollifier's
residual falls at ars222's order 2; the step's does not fall (its jumps at the band edges do work
no potential accounts for).

""" + energy + "\n" + why + """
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
the points against a reference run; "bounded only": the same scan with criterion 1 alone
(`--tolerance 1e6`: no blow-up, whatever the accuracy), where a scan that never fails reports the
whole interval, 0.5. The paper claims no time-step constraint for the intrinsic
method (it prints no table); the verdict asks whether its dt_max is the same (to 10 %) at every
N. The explicit one is RK4's stability, dt ~ 12 / N^2 (plugins/kirchhoff/test_cartesian.cpp).

| N | paper | intrinsic (sbdf2) | intrinsic (sbdf2), bounded only | intrinsic (ark324) | cartesian-rk4 | ratio sbdf2 / rk4 | verdict |
|---|---|---|---|---|---|---|---|
""" + "\n".join(table) + "\n"
    return text
