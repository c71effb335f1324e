#!/usr/bin/env python3
"""The rod's energy balance through self-contact, under dt halving, for both contact mollifiers.

R(t) = E(t) - E(0) + int_0^t D dt', E = kinetic + bending + twisting + contact energy and D the
damping's dissipation rate: zero for the exact dynamics when the contact force is minus the
gradient of the contact energy. The runs write a diagnostics row every step (D is sampled every
step; its integral by the trapezoidal rule, O(dt^2) like ars222). With the step mollifier
(the paper's) the force has no part for the jumps of M at the band edges, so R jumps by the
jump of E whenever a pair crosses an edge: it does not fall with dt. With the smooth mollifier R
is the scheme's error and falls at its order.

    python3 share/repro/rod_energy.py [--runner build/bin/runner] [--work DIR] [--quick]
"""
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO, load, runner_env, study_arguments  # noqa: E402

CONFIGS = (("Fig. 15", "share/configs/rod.toml", 3.0), ("Fig. 16", "share/configs/fig16.toml", 2.0))
DTS = (0.0025, 0.00125, 0.000625)


def residual(rows):
    """max_t |R(t)| and R at the end, over the rows (one per step), and the time of the first
    row with a pair in range."""
    e0, integral, worst = rows[0]["energy"], 0.0, 0.0
    for a, b in zip(rows, rows[1:]):
        integral += 0.5 * (a["dissipation"] + b["dissipation"]) * (b["t"] - a["t"])
        worst = max(worst, abs(b["energy"] - e0 + integral))
    contact = next((r["t"] for r in rows if math.isfinite(r["contact_distance"])), math.inf)
    return worst, rows[-1]["energy"] - e0 + integral, contact


def study(runner, work, configs=CONFIGS, dts=DTS):
    """{(figure, mollifier): [(dt, max|R|, R(T), first contact, least contact_distance_min)]}."""
    out = {}
    for figure, config, t_end in configs:
        for mollifier in ("step", "smooth"):
            for dt in dts:
                folder = os.path.join(work, f"energy_{figure[-2:]}_{mollifier}_{dt:g}")
                shutil.rmtree(folder, ignore_errors=True)
                sets = [f"time.dt={dt!r}", f"time.t_end={t_end!r}", f"output.every={t_end!r}",
                        f"output.diagnostics_every={dt!r}", f'contact.mollifier="{mollifier}"']
                cmd = [runner, "-q", "--model", "kirchhoff", "--config", os.path.join(REPO, config), "--output",
                       folder]
                for s in sets:
                    cmd += ["--set", s]
                subprocess.run(cmd, env=runner_env(), check=True)
                rows = load(folder)[1]
                closest = min(r["contact_distance_min"] for r in rows)
                out.setdefault((figure, mollifier), []).append((dt, *residual(rows), closest))
    return out


def table(results):
    """Markdown: a row per figure, mollifier and dt, with the observed order of max |R|."""
    lines = ["| run | mollifier | dt | max_t \\|R\\| | R(T) | observed order of max \\|R\\| | closest (ds) | paper | "
             "verdict |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (figure, mollifier), rows in results.items():
        previous = None
        for dt, worst, end, _, closest in rows:
            order = math.log2(previous / worst) if previous else None
            # ars222's order 2 within 0.3, as the rule above the table says; a first row has no order.
            verdict = "" if order is None else ("order 2" if abs(order - 2) < 0.3 else "**not order 2**")
            lines.append(f"| {figure} | {mollifier} | {dt:g} | {worst:.3g} | {end:.3g} | "
                         f"{'' if order is None else f'{order:.2f}'} | {closest:.3g} | not printed | {verdict} |")
            previous = worst
    return "\n".join(lines)


def main():
    parser = study_arguments(__doc__, "rod_energy")
    parser.add_argument("--quick", action="store_true", help="Fig. 15 only, the two coarser dt")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    configs, dts = (CONFIGS[:1], DTS[:2]) if args.quick else (CONFIGS, DTS)
    print(table(study(args.runner, args.work, configs, dts)))


if __name__ == "__main__":
    main()
