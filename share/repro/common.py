"""Helpers shared by the reproduction section modules (share/repro/sec*.py)."""
import os
import subprocess

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git_head():
    """The short commit hash the report is generated at ("?" outside a git checkout)."""
    try:
        return subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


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
