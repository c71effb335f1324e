#!/usr/bin/python3
"""Checks that the demo of share/run.sh is resolved: the same run at twice its N changes no
diagnostic by more than 1e-6 (relative to the column's largest magnitude, or absolutely for a
column below 1, such as a round-off closure residual), at every diagnostics row.

    /usr/bin/python3 share/check_demo.py build/bin/runner SCRATCH_DIR

Reads the demo's model and config from share/run.sh (demo_model=, demo_config=), so it checks
what run.sh runs. Exit 0 when resolved, 1 (with the worst column) when not.
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "repro"))
from common import REPO, load  # noqa: E402

TOLERANCE = 1e-6


def demo():
    with open(os.path.join(REPO, "share", "run.sh")) as f:
        text = f.read()
    return (re.search(r"^demo_model=(\S+)$", text, re.M).group(1),
            os.path.join(REPO, re.search(r"^demo_config=(\S+)$", text, re.M).group(1)))


def main():
    runner, scratch = sys.argv[1], sys.argv[2]
    model, config = demo()
    rows = {}
    for factor in (1, 2):
        out = os.path.join(scratch, f"demo_x{factor}")
        n = None
        if factor == 2:
            with open(config) as f:
                n = int(re.search(r"^N\s*=\s*(\d+)", f.read(), re.M).group(1)) * 2
        cmd = [runner, "-q", "--model", model, "--config", config, "--output", out, "--overwrite"]
        subprocess.run(cmd + (["--set", f"grid.N={n}"] if n else []), check=True)
        rows[factor] = load(out)[1]
    a, b = rows[1], rows[2]
    if [r["t"] for r in a] != [r["t"] for r in b]:
        sys.exit("error: the two runs wrote diagnostics at different times")
    worst = (0.0, "")
    for key in a[0]:
        if key in ("t", "dt"):
            continue
        scale = max(1.0, max(abs(r[key]) for r in b))
        d = max(abs(x[key] - y[key]) for x, y in zip(a, b)) / scale
        worst = max(worst, (d, key))
    print(f"{os.path.relpath(config, REPO)} ({model}): doubling N changes the diagnostics by at most "
          f"{worst[0]:.2e} ({worst[1]}); tolerance {TOLERANCE:g}")
    if not worst[0] < TOLERANCE:
        sys.exit(1)


if __name__ == "__main__":
    main()
