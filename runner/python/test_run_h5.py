#!/usr/bin/python3
"""run.h5 and the loader strand.load on tiny runner runs (registered with CTest by
tests/CMakeLists.txt, label python; the strand package on PYTHONPATH):

    /usr/bin/python3 runner/python/test_run_h5.py RUNNER SCRATCH_DIR [CHECK ...]

hdf5_every_step    a format = "both" run's run.h5, read with h5py alone, holds every snapshot
                   time of snapshots.pvd and every row of diagnostics.csv, with the numbers of
                   the .vtp files (read by VTK's own reader when it is there: Debian's
                   python3-paraview ships it, as vtkmodules; else by
                   strand.load) to the bit, the run's metadata, the resolved config and its
                   numbers as attributes;
xarray_labels      xarray (engine h5netcdf) opens run.h5 as labelled arrays: dimensions time,
                   point, component; vectors (time, point, component); coordinates time, point,
                   component, curve; units and long_name from the model's diagnostics; the
                   diagnostics group over its own time; the same numbers as h5py;
same_numbers       strand.load gives the same metadata, diagnostics, columns and curves from
                   run.h5, from the .vtp files and from the .csv twins (two curves with vectors:
                   curvature3d);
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

import strand

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(runner, out, *args):
    subprocess.run([runner, "-q", "--output", out, *args], check=True)


def csv_table(path):
    """A CSV written by the runner, read with numpy alone: (header, rows)."""
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return lines[0].strip().split(","), np.loadtxt(lines[1:], delimiter=",", ndmin=2)


def vtp_arrays(path):
    """{name: array} of a .vtp's points and point data, by VTK's own reader when it is installed."""
    try:
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    except ImportError:
        s = strand.folder._vtp_snapshot(path)[1]
        vectors = strand.folder._vector_names(list(s))
        out = {"position": np.column_stack([s[a] for a in "xyz"]), "curve": s["curve"]}
        out.update({k: v for k, v in s.items() if k not in ("x", "y", "z", "t", "curve")
                    and not any(k.startswith(v + "_") for v in vectors)})
        out.update({v: np.column_stack([s[f"{v}_{a}"] for a in "xyz"]) for v in vectors})
        return out
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    poly = reader.GetOutput()
    data = poly.GetPointData()
    out = {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}
    out["position"] = vtk_to_numpy(poly.GetPoints().GetData())
    return out


def hdf5_every_step(runner, scratch):
    out = os.path.join(scratch, "both")
    run(runner, out, "--model", "curvature2d", "--set", "output.format=both", "--set", "time.t_end=0.05",
        "--set", "output.every=0.01", "--set", "output.diagnostics_every=0.005", "--set", "grid.N=64",
        "--set", "time.dt=0.0005")
    with open(os.path.join(out, "snapshots.pvd")) as f:
        entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read())
    assert len(entries) == 6, entries
    header, rows = csv_table(os.path.join(out, "diagnostics.csv"))
    with open(os.path.join(out, "config.toml")) as f:
        config = f.read()
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        assert f.attrs["model"] == "curvature2d" and f.attrs["N"] == 64 and f.attrs["scheme"] == "sbdf4"
        assert f.attrs["dt"] == 0.0005 and f.attrs["commit"] and f.attrs["strand_version"]
        assert f.attrs["config"] == config
        assert f.attrs["grid.N"] == 64 and f.attrs["time.dt"] == 0.0005 and f.attrs["output.every"] == 0.01
        times = f["time"][()]
        assert np.array_equal(times, [float(t) for t, _ in entries]), (times, entries)
        assert list(f["index"][()]) == list(range(len(entries)))
        for i, (t, vtp) in enumerate(entries):
            arrays = vtp_arrays(os.path.join(out, vtp))
            assert np.array_equal(f["curve"][()], arrays["curve"])
            for name in ["position"] + [c for c in f.attrs["columns"][2:]]:
                assert f[name][i].dtype == np.float64 and np.array_equal(f[name][i], arrays[name]), (i, name)
        assert list(f["diagnostics"].attrs["columns"]) == header
        for c, name in enumerate(header):
            assert np.array_equal(f["diagnostics"]["time" if name == "t" else name][()], rows[:, c]), name
    assert len(rows) == 11  # t = 0, 0.005, ..., 0.05


def xarray_labels(runner, scratch):
    import xarray as xr

    out = os.path.join(scratch, "rod")
    run(runner, out, "--model", "kirchhoff", "--config", os.path.join(REPO, "share/configs/rod.toml"),
        "--set", "output.format=both", "--set", "time.t_end=0.02", "--set", "output.every=0.01",
        "--set", "grid.N=64")
    path = os.path.join(out, "run.h5")
    with xr.open_dataset(path, engine="h5netcdf") as ds, h5py.File(path, "r") as f:
        print(ds)
        assert dict(ds.sizes) == {"time": 3, "point": 64, "component": 3}, dict(ds.sizes)
        assert ds["position"].dims == ("time", "point", "component")
        assert ds["N1"].dims == ("time", "point", "component") and ds["kappa"].dims == ("time", "point")
        assert list(ds["component"].values) == ["x", "y", "z"]
        assert {"time", "point", "component", "curve"} <= set(ds.coords)
        assert np.array_equal(ds["time"].values, f["time"][()]) and ds["time"].attrs["units"] == "time"
        assert np.array_equal(ds["position"].values, f["position"][()])
        assert np.array_equal(ds["N1"].sel(component="z").values, f["N1"][()][:, :, 2])
        assert ds["position"].attrs["units"] == "length"
        assert ds.attrs["model"] == "kirchhoff" and ds.attrs["model.gamma"] == f.attrs["model.gamma"]
        assert isinstance(ds.attrs["model.gamma"], (float, np.floating)) and "[model]" in ds.attrs["config"]
    with xr.open_dataset(path, engine="h5netcdf", group="diagnostics") as d:
        print(d)
        assert d["L"].dims == ("time",) and d["L"].attrs == {"long_name": "length of the rod", "units": "length"}
        assert d["kappa_max"].attrs["units"] == "1/length"
        header, rows = csv_table(os.path.join(out, "diagnostics.csv"))
        assert np.array_equal(d["time"].values, rows[:, 0])
        for c, name in enumerate(header[1:], 1):
            assert np.array_equal(d[name].values, rows[:, c]), name


def same_numbers(runner, scratch):
    out = os.path.join(scratch, "two")
    run(runner, out, "--model", "curvature3d", "--config", os.path.join(REPO, "share/configs/two_circles.toml"),
        "--set", "output.format=both", "--set", "output.csv=true", "--set", "time.t_end=0.004",
        "--set", "output.every=0.002", "--set", "grid.N=32", "--set", "time.dt=0.0005")
    loads = [strand.load(out, source=s) for s in ("vtp", "csv", "hdf5")]
    assert strand.load(out).source == "hdf5"
    assert [r.source for r in loads] == ["vtp", "csv", "hdf5"]
    ref = loads[0]
    for other in loads[1:]:
        for key in ("model", "N", "scheme", "dt", "adaptive", "strand_version", "commit", "status"):
            assert ref.meta[key] == other.meta[key], (key, ref.meta[key], other.meta[key])
        assert list(ref.diagnostics) == list(other.diagnostics)
        assert "t" in ref.diagnostics and "dt" in ref.diagnostics
        for name, values in ref.diagnostics.items():
            assert np.array_equal(values, other.diagnostics[name]), name
        assert len(ref.snapshots) == len(other.snapshots) == 3
        assert np.array_equal(ref.snapshots.times, other.snapshots.times)
        for a, b in zip(ref.snapshots, other.snapshots):
            assert (a.t, a.index) == (b.t, b.index) and a.meta == b.meta, (a.meta, b.meta)
            assert list(a.columns) == list(b.columns)
            for name in a.columns:
                assert np.array_equal(a.columns[name], b.columns[name]), name
            assert len(a.curves) == len(b.curves) == 2
            for ca, cb in zip(a.curves, b.curves):
                assert (ca.name, ca.closed) == (cb.name, cb.closed)
                assert np.array_equal(ca.points, cb.points) and ca.points.shape == (32, 3)
                assert list(ca.point_data) == list(cb.point_data) and list(ca.vectors) == list(cb.vectors)
                for name in ca.point_data:
                    assert np.array_equal(ca.point_data[name], cb.point_data[name]), name
                for name in ca.vectors:
                    assert np.array_equal(ca.vectors[name], cb.vectors[name]), name
    h5 = loads[2]
    t, columns = h5.snapshots.at(0.0021)
    assert t == h5.snapshots.times[1] and np.array_equal(columns["x"], h5.snapshots[1].columns["x"])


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
    a, b = strand.load(whole), strand.load(parts)
    assert a.source == b.source == "hdf5"
    assert list(a.diagnostics) == list(b.diagnostics)
    for name in a.diagnostics:
        assert np.array_equal(a.diagnostics[name], b.diagnostics[name]), name
    assert np.array_equal(a.snapshots.times, b.snapshots.times) and len(a.snapshots) == 6
    for sa, sb in zip(a.snapshots, b.snapshots):
        assert sa.index == sb.index
        for name in sa.columns:
            assert np.array_equal(sa.columns[name], sb.columns[name]), name


CHECKS = {"hdf5_every_step": hdf5_every_step, "xarray_labels": xarray_labels, "same_numbers": same_numbers,
          "restart_appends": restart_appends}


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
