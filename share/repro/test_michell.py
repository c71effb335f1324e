#!/usr/bin/python3
"""Checks share/repro/michell.py, the linear theory of the twisted ring sec75.py compares with:

  * its mode-2 growth rate changes sign at Michell's threshold Tw = sqrt(3)/Gamma (Gamma = 0.5,
    1, 2), with and without damping;
  * the growth rate the runner measures on a ring with a 1e-8 mode-2 bump (the Michell sweep's
    config, share/configs/sweeps/michell.toml), at two Gamma, undamped and damped, is the theory's
    to 1e-3 (relative): a least-squares line through ln(kappa_max - kappa_min) over the rows with
    1e-5 < kappa_max - kappa_min < 1e-3 (past the start-up, before the nonlinearity).

    /usr/bin/python3 share/repro/test_michell.py RUNNER WORK_DIR
"""
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import michell  # noqa: E402
from common import REPO, load, runner_env  # noqa: E402


def threshold(gamma, eta1, eta2):
    """The twist where mode 2 turns unstable, by bisection."""
    lo, hi = 0.0, 10.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if michell.rate(2, mid, gamma, eta1, eta2) > 1e-12 else (mid, hi)
    return 0.5 * (lo + hi)


def measured(runner, work, gamma, tw, eta1, eta2):
    out = os.path.join(work, f"ring_{gamma:g}_{tw:g}_{eta1:g}_{eta2:g}")
    shutil.rmtree(out, ignore_errors=True)  # a folder left by an earlier run would refuse this one
    sets = [f"model.gamma={gamma!r}", f"model.link={tw!r}", f"model.eta1={eta1!r}", f"model.eta2={eta2!r}",
            'curve.x="cos(a) + 1e-8*cos(2*a)"', 'curve.z="1e-8*sin(2*a)"', "time.t_end=14", "output.every=14"]
    cmd = [runner, "-q", "--model", "kirchhoff", "--config",
           os.path.join(REPO, "share", "configs", "sweeps", "michell.toml"), "--output", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, env=runner_env(), check=False, capture_output=True)  # Gamma = 0.5 ends in contact
    d = load(out)[0].diagnostics
    t, a = d["t"], d["kappa_max"] - d["kappa_min"]
    window = (a > 1e-5) & (a < 1e-3) & (np.cumsum(a >= 1e-3) == 0)
    return np.polyfit(t[window], np.log(a[window]), 1)[0], t[window].min(), t[window].max()


def main():
    runner, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    failures = 0
    for gamma in (0.5, 1.0, 2.0):
        for eta1, eta2 in ((0.0, 0.0), (0.5, 2.0)):
            got, want = threshold(gamma, eta1, eta2), math.sqrt(3.0) / gamma
            ok = abs(got - want) < 1e-8
            failures += not ok
            print(f"{'ok' if ok else 'FAIL'}: Gamma = {gamma:g}, eta = ({eta1:g}, {eta2:g}): mode 2 unstable from "
                  f"Tw = {got:.10f}, Michell's sqrt(3)/Gamma = {want:.10f}")
    for gamma, tw, eta1, eta2 in ((1.0, 2.0, 0.0, 0.0), (0.5, 4.0, 0.0, 0.0), (1.0, 2.0, 0.5, 2.0)):
        got, t0, t1 = measured(runner, work, gamma, tw, eta1, eta2)
        want = michell.rate(2, tw, gamma, eta1, eta2)
        ok = abs(got - want) < 1e-3 * want
        failures += not ok
        print(f"{'ok' if ok else 'FAIL'}: Gamma = {gamma:g}, Tw = {tw:g}, eta = ({eta1:g}, {eta2:g}): runner's growth "
              f"rate {got:.6f} (t in [{t0:.2f}, {t1:.2f}]), theory's {want:.6f}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
