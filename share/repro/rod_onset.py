#!/usr/bin/env python3
"""Sec. 7.5's start of writhing, measured against the linear theory of the twisted ring
(michell.py, an independent linearisation of the rod about the ring with uniform twist).

  rates:  the growth rates of modes n = 2, 3, 4 about the ring with Gamma = 1, Tw = 5,
          eta1 = eta2 = 0.5, the theory's against a runner's ring seeded small with mode n
          (share/configs/sweeps/michell.toml at N = 64; measured_rate says how);
  onset:  when kappa_max first passes 1.5 on rod.toml (Fig. 15) and fig16.toml (Fig. 16) at
          eta1 from 0.5 to 20 (eta2 = 0.5), rows every 0.01, against the paper's 1.6 and 1.2;
  forced: Fig. 16's early mode-2 amplitude of kappa(s) against t: the twist's order-one mode 1
          drives it through the nonlinear terms from t = 0 (no exponential phase before it is
          large), so a power law A ~ t^p fits it, not e^(sigma t).

    python3 share/repro/rod_onset.py [--runner R] [--work DIR] [--check]

--check runs the rates only and exits 1 unless each agrees with the theory to 1 %.
"""
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import michell  # noqa: E402
from common import REPO, load, runner_env, study_arguments  # noqa: E402

RING = dict(gamma=1.0, tw=5.0, eta1=0.5, eta2=0.5)
MODES = (2, 3, 4)
ETA1 = (0.5, 1.0, 2.0, 5.0, 10.0, 15.2, 20.0)
PAPER_START = {"Fig. 15": 1.6, "Fig. 16": 1.2}
CONFIGS = {"Fig. 15": "share/configs/rod.toml", "Fig. 16": "share/configs/fig16.toml"}
START = 1.5  # kappa_max (the ring has 1) at which writhing has started, as sec75.py


def run(runner, config, out, sets):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [runner, "-q", "--model", "kirchhoff", "--config", os.path.join(REPO, config), "--output", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, env=runner_env(), check=False, capture_output=True)  # may end in a self-crossing
    return load(out)


def measured_rate(runner, work, n):
    """The runner's growth rate of mode n: the ring seeded with 1e-6 of mode n in its radius and
    out of its plane (x += cos(n a) alone would seed n +- 1), the mode-n Fourier amplitude A of
    kappa(s) at snapshots every 0.02, a least-squares line through ln A over the snapshots with
    20 A(0) < A < 1e-2 (past the start-up from rest, which projects the seed onto the growing
    eigenvector only in part, and before the nonlinearity). A seed of 1e-8 is overtaken by
    mode 4 before mode 2 leaves its start-up: the initial reparametrisation to equal arclength
    leaves ~1e-12 in every mode."""
    theory = michell.rate(n, RING["tw"], RING["gamma"], RING["eta1"], RING["eta2"])
    sets = ["grid.N=64", "time.dt=0.0005", f"time.t_end={14.0 / theory:.3f}", "output.every=0.02",
            f"model.gamma={RING['gamma']!r}", f"model.link={RING['tw']!r}", f"model.eta1={RING['eta1']!r}",
            f"model.eta2={RING['eta2']!r}", f'curve.x="(1 + 1e-6*cos({n}*a))*cos(a)"',
            f'curve.y="(1 + 1e-6*cos({n}*a))*sin(a)"', f'curve.z="1e-6*sin({n}*a)"']
    data = run(runner, "share/configs/sweeps/michell.toml", os.path.join(work, f"ring_mode{n}"), sets)[0]
    t = np.array(data.snapshots.times)
    kappa = np.array([s.columns["kappa"] for s in data.snapshots])
    a = 2.0 * np.abs(np.fft.rfft(kappa, axis=1)[:, n]) / kappa.shape[1]
    window = (a > 20 * a[0]) & (a < 1e-2) & (np.cumsum(a >= 1e-2) == 0)
    return np.polyfit(t[window], np.log(a[window]), 1)[0], theory, t[window].min(), t[window].max()


def rates(runner, work):
    return [(n, *measured_rate(runner, work, n)) for n in MODES]


def crossing(rows, key, level):
    for a, b in zip(rows, rows[1:]):
        if b[key] > level >= a[key]:
            return a["t"] + (level - a[key]) / (b[key] - a[key]) * (b["t"] - a["t"])
    return math.nan


def onset(runner, work):
    """{(figure, eta1): start time} from runs to t = 4 with rows every 0.01."""
    out = {}
    for figure, config in CONFIGS.items():
        for eta1 in ETA1:
            sets = [f"model.eta1={eta1!r}", "time.t_end=4", "output.every=4", "output.diagnostics_every=0.01"]
            rows = run(runner, config, os.path.join(work, f"onset_{figure[-2:]}_{eta1:g}"), sets)[1]
            out[figure, eta1] = crossing(rows, "kappa_max", START)
    return out


def forced(runner, work):
    """Fig. 16's mode-2 amplitude of kappa(s) at snapshots every 0.02 to t = 0.8, and the power p
    of a least-squares line through ln A against ln t for t in [0.1, 0.6]; with the exponential
    fit over the same window for comparison (its rms residual in ln A against the power law's)."""
    data = run(runner, CONFIGS["Fig. 16"], os.path.join(work, "forced_16"),
               ["time.t_end=0.8", "output.every=0.02"])[0]
    t = np.array(data.snapshots.times)
    kappa = np.array([s.columns["kappa"] for s in data.snapshots])
    amp = 2.0 * np.abs(np.fft.rfft(kappa, axis=1)[:, 2]) / kappa.shape[1]
    w = (t >= 0.1) & (t <= 0.6)
    power = np.polyfit(np.log(t[w]), np.log(amp[w]), 1)
    expo = np.polyfit(t[w], np.log(amp[w]), 1)
    rms = lambda fit, x: float(np.sqrt(np.mean((np.polyval(fit, x) - np.log(amp[w])) ** 2)))  # noqa: E731
    return {"p": power[0], "sigma": expo[0], "rms_power": rms(power, np.log(t[w])), "rms_exp": rms(expo, t[w]),
            "window": (0.1, 0.6), "eigen2": michell.rate(2, RING["tw"], RING["gamma"], RING["eta1"], RING["eta2"])}


def report(rate_rows, starts, force):
    lines = ["Growth rates about the twisted ring (Gamma = 1, Tw = 5, eta1 = eta2 = 0.5):", "",
             "| mode n | linearisation (michell.py) | runner, seeded 1e-6 | fit window | difference | paper | verdict |",
             "|---|---|---|---|---|---|---|"]
    for n, got, want, t0, t1 in rate_rows:
        diff = 100 * (got / want - 1)
        verdict = "agrees (within 1 %)" if abs(diff) < 1 else "**differs** (above 1 %)"
        lines.append(f"| {n} | {want:.4f} | {got:.4f} | t in [{t0:.2f}, {t1:.2f}] | {diff:+.2f} % | not printed | "
                     f"{verdict} |")
    if starts:
        paper = " / ".join(f"{PAPER_START[f]:g}" for f in CONFIGS)
        lines += ["", "Start of writhing (kappa_max = 1.5) against eta1 (eta2 = 0.5); verdict: both starts within "
                  "10 % of the paper's:", "",
                  "| eta1 | " + " | ".join(CONFIGS) + f" | paper ({' / '.join(CONFIGS)}) | verdict |",
                  "|---|" + "---|" * (len(CONFIGS) + 2)]
        for eta1 in ETA1:
            near = all(abs(starts[f, eta1] / PAPER_START[f] - 1) < 0.1 for f in CONFIGS)
            early = all(starts[f, eta1] < PAPER_START[f] for f in CONFIGS)
            verdict = "agrees (both within 10 %)" if near else ("**earlier**" if early else "**differs**")
            lines.append(f"| {eta1:g} | " + " | ".join(f"{starts[f, eta1]:.3g}" for f in CONFIGS) +
                         f" | {paper} | {verdict} |")
    if force:
        lines += ["", f"Fig. 16's mode-2 amplitude of kappa for t in [{force['window'][0]}, {force['window'][1]}]: "
                  f"A ~ t^{force['p']:.2f} (rms residual of ln A {force['rms_power']:.2g}); an exponential fit "
                  f"gives sigma = {force['sigma']:.3g} ({force['sigma'] / force['eigen2']:.2g}x mode 2's eigenvalue "
                  f"{force['eigen2']:.3g}) with rms residual {force['rms_exp']:.2g}."]
    return "\n".join(lines)


def main():
    parser = study_arguments(__doc__, "rod_onset")
    parser.add_argument("--check", action="store_true", help="rates only; exit 1 unless within 1 %%")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    rate_rows = rates(args.runner, args.work)
    if args.check:
        print(report(rate_rows, None, None))
        sys.exit(0 if all(abs(got / want - 1) < 0.01 for _, got, want, _, _ in rate_rows) else 1)
    print(report(rate_rows, onset(args.runner, args.work), forced(args.runner, args.work)))


if __name__ == "__main__":
    main()
