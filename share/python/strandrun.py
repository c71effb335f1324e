"""Load a strand output folder: run metadata, diagnostics and snapshots as numpy arrays.

    import sys; sys.path.insert(0, "share/python")
    import strandrun

    run = strandrun.load("runs/fig06")       # the folder a runner wrote
    run.folder                               # the folder (str)
    run.source                               # "csv" or "hdf5": what was read
    run.meta                                 # dict: model, N, scheme, dt, adaptive, strand_version,
                                             #   commit, and (with a run.json) status, t_reached,
                                             #   steps, ... as run.json has them
    run.diagnostics                          # dict column -> 1-D numpy array, in file order:
                                             #   t, the model's diagnostics, dt
    run.diagnostics["L"]
    len(run.snapshots)                       # the snapshots, in time order
    run.snapshots.times                      # their times (numpy array)
    s = run.snapshots[-1]                    # by index (negative counts from the end)
    s = run.snapshots.at(0.05)               # the snapshot nearest in time to 0.05
    s.t, s.index                             # its time and its number (snap_NNNNNN)
    s.meta                                   # dict: model, N, scheme, dt, t, strand_version, commit
    s.fields                                 # dict column -> 1-D array over the points of every
                                             #   curve: curve (int id), x, y, z, the model's point
                                             #   fields (kappa, ...), each vector as <v>_x, <v>_y,
                                             #   <v>_z, t: the columns of snap_NNNNNN.csv
    s.curves                                 # one dict per curve: "name", "closed" (bool),
                                             #   "points" (n x 3), "data" (dict: each point field
                                             #   as n values, each vector as n x 3)
    for t, fields in run.snapshots: ...      # a snapshot unpacks as (t, fields)

load(folder, source=None): source "csv" reads diagnostics.csv and snapshots/snap_NNNNNN.csv (in
the order snapshots.pvd lists them; without a .pvd, every snap_*.csv); "hdf5" reads run.h5
([output] format = "hdf5" or "both"); None takes run.h5 when the folder has one, else the CSV
files. Both give the same numbers for the same run (the files hold them to the last bit). A
snapshot is read from disk when it is accessed, so a run of thousands of snapshots loads at
once. The HDF5 source needs h5py (Debian python3-h5py); the CSV source needs only numpy.
Errors (no such folder, no output in it, a file that is not strand output) raise ValueError
naming the file.
"""
import json
import os
import re

import numpy as np

HDF5_NAME = "run.h5"


def load(folder, source=None):
    """The run in output folder `folder` (see the module's docstring)."""
    if not os.path.isdir(folder):
        raise ValueError(f"{folder}: not a folder")
    if source is None:
        source = "hdf5" if os.path.exists(os.path.join(folder, HDF5_NAME)) else "csv"
    if source == "csv":
        return _load_csv(folder)
    if source == "hdf5":
        return _load_hdf5(folder)
    raise ValueError(f"source = {source!r}: not 'csv', 'hdf5' or None")


class Run:
    """A loaded output folder: folder, source, meta, diagnostics, snapshots."""

    def __init__(self, folder, source, meta, diagnostics, snapshots):
        self.folder = folder
        self.source = source
        self.meta = meta
        self.diagnostics = diagnostics
        self.snapshots = snapshots

    def __repr__(self):
        return (f"<strandrun.Run {self.folder} ({self.source}): {self.meta.get('model', '?')}, "
                f"{len(self.snapshots)} snapshots>")


class Snapshot:
    """One output time: t, index, meta, fields (the CSV's columns) and curves."""

    def __init__(self, t, index, meta, fields, names, closed):
        self.t = t
        self.index = index
        self.meta = meta
        self.fields = fields
        self.curves = _curves(fields, names, closed)

    def __iter__(self):
        return iter((self.t, self.fields))

    def __repr__(self):
        return f"<strandrun.Snapshot {self.index} t={self.t:g}: {len(self.curves)} curves>"


class Snapshots:
    """The snapshots of a run: a sequence read lazily, with times and at(t)."""

    def __init__(self, times, indices, read):
        self.times = np.asarray(times, dtype=float)
        self._indices = list(indices)
        self._read = read

    def __len__(self):
        return len(self._indices)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if not -len(self) <= i < len(self):
            raise IndexError(f"snapshot {i}: the run has {len(self)}")
        return self._read(i % len(self))

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def at(self, t):
        """The snapshot nearest in time to t."""
        if not len(self):
            raise IndexError("the run has no snapshots")
        return self[int(np.argmin(np.abs(self.times - t)))]


# --- shared ----------------------------------------------------------------------------------

def _typed(key, value):
    """A metadata value from its text: N and index as int, adaptive as bool, numbers as float."""
    if key in ("N", "index"):
        return int(value)
    if key == "adaptive":
        return value in ("true", "1", True, 1)
    if key in ("dt", "t"):
        return float(value)
    return value


def _run_json(folder):
    path = os.path.join(folder, "run.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def _vector_names(columns):
    """The vectors among the columns: <v>_x, <v>_y, <v>_z side by side."""
    out = []
    for i in range(len(columns) - 2):
        c = columns[i]
        if c.endswith("_x") and columns[i + 1] == c[:-2] + "_y" and columns[i + 2] == c[:-2] + "_z":
            out.append(c[:-2])
    return out


def _curves(fields, names, closed):
    columns = list(fields)
    vectors = _vector_names(columns)
    in_vector = {f"{v}_{a}" for v in vectors for a in "xyz"}
    scalars = [c for c in columns if c not in ("curve", "x", "y", "z", "t") and c not in in_vector]
    out = []
    ids = fields["curve"]
    for c in range(len(names)):
        rows = ids == c
        data = {k: fields[k][rows] for k in scalars}
        data.update({v: np.column_stack([fields[f"{v}_{a}"][rows] for a in "xyz"]) for v in vectors})
        out.append({"name": names[c], "closed": bool(closed[c]),
                    "points": np.column_stack([fields[a][rows] for a in "xyz"]), "data": data})
    return out


# --- CSV -------------------------------------------------------------------------------------

_META = re.compile(r"#\s*strand\s+(\S+)\s+commit\s+(\S+)\s*(.*)$")
_CURVE = re.compile(r"#\s*curve\s+(\d+)\s+(closed|open)\s+name=(.*)$")


def _read_table(path):
    """A numeric CSV with a header row after any '#' lines: (comment lines, {column: array})."""
    comments, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            if header is None and line.startswith("#"):
                comments.append(line)
            elif header is None:
                header = line.split(",")
            else:
                rows.append(line.split(","))
    if header is None:
        raise ValueError(f"{path}: no header row")
    try:
        data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    except ValueError as e:
        raise ValueError(f"{path}: not a numeric table with {len(header)} columns ({e})") from None
    table = {name: data[:, i] for i, name in enumerate(header)}
    if "curve" in table:
        table["curve"] = table["curve"].astype(int)
    return comments, table


def _csv_meta(comments, path):
    """The metadata and the curves' names and closed flags of a snapshot CSV's '#' lines."""
    meta, names, closed = {}, [], []
    for line in comments:
        m = _META.match(line)
        if m:
            meta["strand_version"], meta["commit"] = m.group(1), m.group(2)
            for item in m.group(3).split():
                key, _, value = item.partition("=")
                meta[key] = _typed(key, value)
            continue
        m = _CURVE.match(line)
        if m:
            if int(m.group(1)) != len(names):
                raise ValueError(f"{path}: curve lines out of order")
            names.append(m.group(3))
            closed.append(m.group(2) == "closed")
    return meta, names, closed


def _csv_snapshot_files(folder):
    """[(t or None, index, path)] of the snapshot CSVs: in .pvd order, else every snap_*.csv."""
    pvd = os.path.join(folder, "snapshots.pvd")
    found = []
    if os.path.exists(pvd):
        with open(pvd) as f:
            for t, rel in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read()):
                path = os.path.join(folder, os.path.splitext(rel)[0] + ".csv")
                if os.path.exists(path):
                    found.append((float(t), path))
    else:
        snaps = os.path.join(folder, "snapshots")
        names = sorted(n for n in os.listdir(snaps) if re.fullmatch(r"snap_\d+\.csv", n)) if os.path.isdir(snaps) else []
        found = [(None, os.path.join(snaps, n)) for n in names]
    return [(t, int(re.search(r"snap_(\d+)\.csv$", p).group(1)), p) for t, p in found]


def _load_csv(folder):
    diag_path = os.path.join(folder, "diagnostics.csv")
    files = _csv_snapshot_files(folder)
    if not os.path.exists(diag_path) and not files:
        raise ValueError(f"{folder}: no diagnostics.csv and no snapshots: not a strand output folder")
    diagnostics = _read_table(diag_path)[1] if os.path.exists(diag_path) else {}

    def read(i):
        t, index, path = files[i]
        comments, fields = _read_table(path)
        meta, names, closed = _csv_meta(comments, path)
        if not names:  # a CSV without curve lines (written before they existed): ids only
            n = int(fields["curve"].max()) + 1 if len(fields["curve"]) else 0
            names, closed = [f"curve {c}" for c in range(n)], [False] * n
        if "t" in fields and len(fields["t"]):
            t = float(fields["t"][0])
        meta.setdefault("t", t)
        return Snapshot(t, index, meta, fields, names, closed)

    times = [t for t, _, _ in files]
    if any(t is None for t in times):
        times = [float(_read_table(p)[1]["t"][0]) for _, _, p in files]
    meta = _run_json(folder)
    if files:
        first = read(0).meta
        meta.update({k: v for k, v in first.items() if k != "t"})
    return Run(folder, "csv", meta, diagnostics, Snapshots(times, [i for _, i, _ in files], read))


# --- HDF5 ------------------------------------------------------------------------------------

def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def _load_hdf5(folder):
    import h5py  # only the HDF5 source needs it

    path = os.path.join(folder, HDF5_NAME)
    if not os.path.exists(path):
        raise ValueError(f"{path}: no such file (the run's [output] format is not hdf5 or both)")
    with h5py.File(path, "r") as f:
        meta = _run_json(folder)
        meta.update({k: _typed(k, _text(v) if isinstance(v, (bytes, str)) else v.item())
                     for k, v in f.attrs.items()})
        if "diagnostics" not in f or "snapshots" not in f:
            raise ValueError(f"{path}: no /diagnostics or /snapshots group: not a strand run file")
        g = f["diagnostics"]
        # A row or snapshot counts once its t is written (the writer writes t last).
        rows = len(g["t"])
        diagnostics = {_text(c): g[_text(c)][:rows] for c in g.attrs["columns"]}
        s = f["snapshots"]
        times = s["t"][()]
        indices = s["index"][:len(times)]
        # The layout comes with the first snapshot: a run stopped before it has none.
        layout = "columns" in s.attrs
        columns = [_text(c) for c in s.attrs["columns"]] if layout else []
        names = [_text(n) for n in s.attrs["curve_names"]] if layout else []
        closed = list(s.attrs["curve_closed"]) if layout else []
    file_meta = {k: v for k, v in meta.items() if k in ("strand_version", "commit", "model", "N", "scheme", "dt", "adaptive")}

    def read(i):
        with h5py.File(path, "r") as f:
            s = f["snapshots"]
            fields = {c: s[c][i] for c in columns}
        fields["curve"] = fields["curve"].astype(int)
        fields["t"] = np.full(len(fields["curve"]), times[i])
        return Snapshot(float(times[i]), int(indices[i]), dict(file_meta, t=float(times[i])), fields, names, closed)

    return Run(folder, "hdf5", meta, diagnostics, Snapshots(times, indices, read))
