"""Helpers shared by the reproduction section modules (share/repro/sec*.py) and the driver; run
folders are read with strand.load (the strand package: installed, or the build's python/ on
PYTHONPATH; importable from here as common.strand)."""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
try:  # installed, on PYTHONPATH, or by share/setup.sh's .pth
    import strand
except ImportError:  # the checkout's own build
    sys.path.insert(0, os.path.join(REPO, "build", "python"))
    import strand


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


def study_arguments(doc, name):
    """The command line of a study script: --runner (default build/bin/runner) and --work
    (default runs/<name>); the caller adds its own options and parses."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--runner", default=os.path.join(REPO, "build", "bin", "runner"))
    parser.add_argument("--work", default=os.path.join(REPO, "runs", name))
    return parser


def runner_env():
    """The environment for runner subprocesses: one OpenMP thread unless the caller chose."""
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def load(folder):
    """The run in output folder `folder` (strand.load) and its diagnostics as a list of rows
    {column: float}, in file order."""
    run = strand.load(folder)
    d = run.diagnostics
    return run, [dict(zip(d, map(float, row))) for row in zip(*d.values())]


def ratio_verdict(ours, paper, factor=2.0):
    """A table's verdict on a number the paper prints: within `factor` of it, or how far off."""
    if ours is None or paper is None or (isinstance(ours, float) and math.isnan(ours)):
        return "not measured"
    r = ours / paper
    if 1 / factor <= r <= factor:
        return f"agrees (×{r:.2g})"
    return f"**differs** (×{r:.3g})"


def shape_error(folder, reference):
    """max_i |X_i - X_ref(alpha_i)| / R_ref between the last snapshots of two runs of one curve, the
    reference's N a multiple of the run's (its every (N_ref/N)-th node is at the run's alpha_i);
    R_ref = max |X_ref - its centroid|, as scan-dt's shape test (share/docs/stability.md)."""
    a, b = (strand.load(f).snapshots[-1].columns for f in (folder, reference))
    keys = [k for k in ("x", "y", "z") if k in a]
    x, ref = (np.column_stack([c[k] for k in keys]) for c in (a, b))
    step, rest = divmod(len(ref), len(x))
    if rest:
        raise ValueError(f"{reference}: N = {len(ref)} is not a multiple of {folder}'s N = {len(x)}")
    scale = np.linalg.norm(ref - ref.mean(axis=0), axis=1).max()
    return float(np.linalg.norm(x - ref[::step], axis=1).max() / scale)
