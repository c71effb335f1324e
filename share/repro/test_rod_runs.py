#!/usr/bin/env python3
"""The rod runs of Sec. 7.5 keep the paper's promise and finish (CTest label slow, ~3 min):

  * share/configs/rod.toml and fig16.toml exit 0 and their contact_distance_min (the closest
    non-excluded pair in every force evaluation) never falls below 6 grid spacings;
  * Fig. 16 at eta1 = 15.2 runs to t = 30 and exits 0, at the stiffness 1e4 (where the old
    tail check called a blow-up at t = 25.99 on a rod at rest) and at the configs' stiffness 3e5
    with either mollifier (the step one stopped at t = 13.1 under the old check);
  * the smooth mollifier's energy residual on Fig. 16 falls at ars222's order 2 (rod_energy.py).

    python3 share/repro/test_rod_runs.py RUNNER WORK_DIR
"""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rod_energy  # noqa: E402
from common import REPO, load, runner_env  # noqa: E402


def run(runner, work, name, config, sets):
    out = os.path.join(work, name)
    cmd = [runner, "-q", "--overwrite", "--model", "kirchhoff", "--config", os.path.join(REPO, config), "--output",
           out, "--set", "output.every=100", "--set", "output.diagnostics_every=0.1"]
    for s in sets:
        cmd += ["--set", s]
    code = subprocess.run(cmd, env=runner_env()).returncode
    return code, load(out)[1] if code == 0 else []


def main():
    runner, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    failures = 0

    def verdict(ok, text):
        nonlocal failures
        failures += not ok
        print(f"{'ok' if ok else 'FAIL'}: {text}")

    for name, config in (("fig15", "share/configs/rod.toml"), ("fig16", "share/configs/fig16.toml")):
        code, rows = run(runner, work, name, config, [])
        closest = min((r["contact_distance_min"] for r in rows), default=math.nan)
        verdict(code == 0 and closest >= 6.0, f"{config}: exit {code}, closest approach {closest:.3f} grid spacings")
    for name, sets in (("eta15_k1e4", ["contact.stiffness=1e4"]), ("eta15_step", []),
                       ("eta15_smooth", ['contact.mollifier="smooth"'])):
        code, _ = run(runner, work, name, "share/configs/fig16.toml", ["model.eta1=15.2", "time.t_end=30"] + sets)
        verdict(code == 0, f"Fig. 16 at eta1 = 15.2 to t = 30 with {' '.join(sets) or 'the config'}: exit {code}")
    results = rod_energy.study(runner, work, rod_energy.CONFIGS[1:], rod_energy.DTS)
    worst = [row[1] for row in results["Fig. 16", "smooth"]]
    orders = [math.log2(a / b) for a, b in zip(worst, worst[1:])]
    verdict(all(p > 1.8 for p in orders), f"Fig. 16, smooth mollifier: max |E - E0 + int D| {worst}, orders {orders}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
