#!/usr/bin/python3
"""run.h5 and the loader share/python/strandrun.py on tiny runner runs (registered with CTest by
tests/CMakeLists.txt, label python):

    /usr/bin/python3 share/python/test_strandrun.py RUNNER SCRATCH_DIR [CHECK ...]

hdf5_every_step    a format = "both" run's run.h5, read with h5py alone, holds every snapshot
                   time of snapshots.pvd and every row of diagnostics.csv, with the same numbers
                   as the snapshot CSVs, and the run's metadata;
same_numbers       strandrun.load gives the same metadata, diagnostics, fields and curves from
                   run.h5 as from the CSV files (two curves with vectors: curvature3d);
restart_appends    a format = "hdf5" run stopped and restarted (--restart), also from an older
                   checkpoint than the file's last row, ends with a run.h5 equal to that of a
                   run never stopped, and writes no snapshot files.
"""
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import strandrun  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(runner, out, *args):
    subprocess.run([runner, "-q", "--output", out, *args], check=True)


def csv_table(path):
    """A CSV written by the runner, read with numpy alone: (header, rows)."""
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return lines[0].strip().split(","), np.loadtxt(lines[1:], delimiter=",", ndmin=2)


def hdf5_every_step(runner, scratch):
    out = os.path.join(scratch, "both")
    run(runner, out, "--model", "curvature2d", "--set", "output.format=both", "--set", "time.t_end=0.05",
        "--set", "output.every=0.01", "--set", "output.diagnostics_every=0.005", "--set", "grid.N=64",
        "--set", "time.dt=0.0005")
    with open(os.path.join(out, "snapshots.pvd")) as f:
        entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read())
    assert len(entries) == 6, entries
    header, rows = csv_table(os.path.join(out, "diagnostics.csv"))
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        assert f.attrs["model"] == "curvature2d" and f.attrs["N"] == 64 and f.attrs["scheme"] == "sbdf4"
        assert f.attrs["dt"] == 0.0005 and f.attrs["commit"] and f.attrs["strand_version"]
        times = f["snapshots/t"][()]
        assert np.array_equal(times, [float(t) for t, _ in entries]), (times, entries)
        assert list(f["snapshots/index"][()]) == list(range(len(entries)))
        for i, (t, vtp) in enumerate(entries):
            columns, values = csv_table(os.path.join(out, os.path.splitext(vtp)[0] + ".csv"))
            for c, name in enumerate(columns):
                if name != "t":
                    assert np.array_equal(f["snapshots"][name][i], values[:, c]), (i, name)
        assert [c for c in f["diagnostics"].attrs["columns"]] == header
        for c, name in enumerate(header):
            assert np.array_equal(f["diagnostics"][name][()], rows[:, c]), name
    assert len(rows) == 11  # t = 0, 0.005, ..., 0.05


def same_numbers(runner, scratch):
    out = os.path.join(scratch, "two")
    run(runner, out, "--model", "curvature3d", "--config", os.path.join(REPO, "share/configs/two_circles.toml"),
        "--set", "output.format=both", "--set", "time.t_end=0.004", "--set", "output.every=0.002",
        "--set", "grid.N=32", "--set", "time.dt=0.0005")
    csv, h5 = strandrun.load(out, source="csv"), strandrun.load(out, source="hdf5")
    assert strandrun.load(out).source == "hdf5"
    assert (csv.source, h5.source) == ("csv", "hdf5")
    for key in ("model", "N", "scheme", "dt", "adaptive", "strand_version", "commit", "status"):
        assert csv.meta[key] == h5.meta[key], (key, csv.meta[key], h5.meta[key])
    assert list(csv.diagnostics) == list(h5.diagnostics)
    assert "t" in csv.diagnostics and "dt" in csv.diagnostics
    for name, values in csv.diagnostics.items():
        assert np.array_equal(values, h5.diagnostics[name]), name
    assert len(csv.snapshots) == len(h5.snapshots) == 3
    assert np.array_equal(csv.snapshots.times, h5.snapshots.times)
    for a, b in zip(csv.snapshots, h5.snapshots):
        assert (a.t, a.index) == (b.t, b.index) and a.meta == b.meta
        assert list(a.fields) == list(b.fields)
        for name in a.fields:
            assert np.array_equal(a.fields[name], b.fields[name]), name
        assert len(a.curves) == len(b.curves) == 2
        for ca, cb in zip(a.curves, b.curves):
            assert (ca["name"], ca["closed"]) == (cb["name"], cb["closed"])
            assert np.array_equal(ca["points"], cb["points"]) and ca["points"].shape == (32, 3)
            assert list(ca["data"]) == list(cb["data"])
            for name in ca["data"]:
                assert np.array_equal(ca["data"][name], cb["data"][name]), name
    t, fields = h5.snapshots.at(0.0021)
    assert t == h5.snapshots.times[1] and np.array_equal(fields["x"], h5.snapshots[1].fields["x"])


def restart_appends(runner, scratch):
    whole, parts = os.path.join(scratch, "whole"), os.path.join(scratch, "parts")
    sets = ["--set", "output.format=hdf5", "--set", "output.every=0.01", "--set", "grid.N=64"]
    run(runner, whole, "--model", "curvature2d", *sets, "--set", "time.t_end=0.05")
    run(runner, parts, "--model", "curvature2d", *sets, "--set", "time.t_end=0.02")
    # The checkpoint at t = 0.02 put back after the run went on to 0.05 (as a kill after the
    # writes but before the next checkpoint leaves it): the restart must cut run.h5 back to 0.02.
    shutil.copy(os.path.join(parts, "checkpoint.bin"), os.path.join(scratch, "checkpoint-0.02.bin"))
    subprocess.run([runner, "-q", "--restart", parts, "--set", "time.t_end=0.05"], check=True)
    shutil.copy(os.path.join(scratch, "checkpoint-0.02.bin"), os.path.join(parts, "checkpoint.bin"))
    subprocess.run([runner, "-q", "--restart", parts, "--set", "time.t_end=0.05"], check=True)
    assert not os.path.exists(os.path.join(parts, "snapshots.pvd"))
    assert not os.path.exists(os.path.join(parts, "snapshots")) or not os.listdir(os.path.join(parts, "snapshots"))
    a, b = strandrun.load(whole), strandrun.load(parts)
    assert a.source == b.source == "hdf5"
    assert list(a.diagnostics) == list(b.diagnostics)
    for name in a.diagnostics:
        assert np.array_equal(a.diagnostics[name], b.diagnostics[name]), name
    assert np.array_equal(a.snapshots.times, b.snapshots.times) and len(a.snapshots) == 6
    for sa, sb in zip(a.snapshots, b.snapshots):
        assert sa.index == sb.index
        for name in sa.fields:
            assert np.array_equal(sa.fields[name], sb.fields[name]), name


CHECKS = {"hdf5_every_step": hdf5_every_step, "same_numbers": same_numbers, "restart_appends": restart_appends}


def main():
    runner, scratch, names = sys.argv[1], sys.argv[2], sys.argv[3:] or list(CHECKS)
    for name in names:
        folder = os.path.join(scratch, name)
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
        CHECKS[name](runner, folder)
        print(f"{name}: ok")


if __name__ == "__main__":
    main()
