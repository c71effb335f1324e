"""Helpers shared by the reproduction section modules (share/repro/sec*.py) and the driver."""
import math
import os
import subprocess

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def stamp():
    """(short commit hash, dirty) of the checkout the report is generated from; dirty when a file
    outside share/report/ (the report's own output) differs from the commit. ("?", True) outside git."""
    try:
        head = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
        status = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--", ".", ":(exclude)share/report"],
                                capture_output=True, text=True, check=True).stdout
        return head, bool(status.strip())
    except (OSError, subprocess.CalledProcessError):
        return "?", True


def runner_env():
    """The environment for runner subprocesses: one OpenMP thread unless the caller chose."""
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def read_csv(path):
    """A numeric CSV with a header row (diagnostics.csv, snapshot CSVs; '#' lines skipped) as a list of dicts."""
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    keys = lines[0].split(",")
    return [dict(zip(keys, (float(v) for v in ln.split(",")))) for ln in lines[1:]]


def ratio_verdict(ours, paper, factor=2.0):
    """A table's verdict on a number the paper prints: within `factor` of it, or how far off."""
    if ours is None or paper is None or (isinstance(ours, float) and math.isnan(ours)):
        return "not measured"
    r = ours / paper
    if 1 / factor <= r <= factor:
        return f"agrees (×{r:.2g})"
    return f"**differs** (×{r:.3g})"
