#!/usr/bin/env python3
"""Runs every shipped config (share/configs/*.toml, and each model's default experiment) with two
runners, an old build and a new one, and reports per run the largest change of any diagnostic
(relative to that column's largest magnitude in the old run), whether both stopped alike, and the
wall-time ratio. For refactors that must keep every model's results to round-off.

    share/repro/compare_builds.py --old ../main/build/bin/runner --new build/bin/runner [--quick]
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def configs():
    """(label, model, config path or None for the model's default experiment)."""
    out = []
    folder = os.path.join(ROOT, "share", "configs")
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".toml"):
            continue
        path = os.path.join(folder, name)
        with open(path) as f:
            m = re.search(r"--model ([a-z_0-9]+)", f.read())
        if m:
            out.append((name[:-5], m.group(1), path))
    for model in sorted(os.listdir(os.path.join(ROOT, "plugins"))):
        if os.path.exists(os.path.join(ROOT, "plugins", model, "default.toml")):
            out.append((f"{model} default", model, None))
    return out


def run(runner, model, config, sets, out):
    cmd = [runner, "-q", "--model", model, "--output", out, "--overwrite"]
    if config:
        cmd += ["--config", config]
    for s in sets:
        cmd += ["--set", s]
    start = time.perf_counter()
    code = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True).returncode
    wall = time.perf_counter() - start
    rows = []
    path = os.path.join(out, "diagnostics.csv")
    if os.path.exists(path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
    message = ""
    run_json = os.path.join(out, "run.json")
    if os.path.exists(run_json):
        with open(run_json) as f:
            message = json.load(f).get("message", "")
    return code, rows, wall, message


def largest_change(old, new):
    """(relative change, column, t) over the rows both have; equal values (NaN or infinite too) count as no
    change."""
    worst = (0.0, "", 0.0)
    if not old:
        return worst
    columns = [c for c in old[0] if c not in ("t", "dt")]
    scale = {c: max((abs(float(r[c])) for r in old if math.isfinite(float(r[c]))), default=0.0) for c in columns}
    for a, b in zip(old, new):
        for c in columns:
            x, y = float(a[c]), float(b.get(c, "nan"))
            if x == y or (math.isnan(x) and math.isnan(y)):  # equal, infinities included
                continue
            change = abs(x - y) / scale[c] if scale[c] > 0 else abs(x - y)
            if not change <= worst[0]:
                worst = (change, c, float(a["t"]))
    return worst


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--old", required=True, help="the old build's runner")
    p.add_argument("--new", required=True, help="the new build's runner")
    p.add_argument("--quick", action="store_true", help="every run to t_end = 0.05 of its own")
    p.add_argument("--only", default="", help="a regular expression the labels must match")
    a = p.parse_args()
    sets = ["time.t_end=0.05"] if a.quick else []
    print("| run | exit old/new | rows old/new | largest change (column, t) | wall new/old |")
    print("|---|---|---|---|---|")
    worst_overall = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for label, model, config in configs():
            if a.only and not re.search(a.only, label):
                continue
            c0, r0, w0, m0 = run(a.old, model, config, sets, os.path.join(tmp, "old"))
            c1, r1, w1, m1 = run(a.new, model, config, sets, os.path.join(tmp, "new"))
            change, column, t = largest_change(r0, r1)
            worst_overall = max(worst_overall, change)
            same_end = (c0, len(r0), r0[-1]["t"] if r0 else "") == (c1, len(r1), r1[-1]["t"] if r1 else "")
            stop = "" if same_end else f" (old: {m0!r}; new: {m1!r})"
            print(f"| {label} | {c0}/{c1} | {len(r0)}/{len(r1)}{stop} | {change:.2e} ({column}, t = {t:g}) | "
                  f"{w1 / w0 if w0 > 0 else float('nan'):.2f} |", flush=True)
    print(f"\nlargest change over all runs: {worst_overall:.2e}")


if __name__ == "__main__":
    sys.exit(main())
