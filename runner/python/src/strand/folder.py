"""Reading a strand output folder (what the runner, or Simulation(..., output=...), wrote).

    import strand
    run = strand.load("runs/fig06")          # the folder
    run.folder                               # the folder (str)
    run.source                               # "vtp", "csv" or "hdf5": what was read
    run.meta                                 # dict: model, N, scheme, dt, adaptive, strand_version,
                                             #   commit, and (with a run.json) status, t_reached,
                                             #   steps, ... as run.json has them
    run.diagnostics                          # dict name -> 1-D numpy array over the rows, in file
                                             #   order: t, the model's diagnostics, dt (as
                                             #   Simulation.diagnostics)
    run.diagnostics["L"]
    run.diagnostics_table()                  # the same as a pandas DataFrame, one column per name
                                             #   (needs pandas, Debian python3-pandas)
    len(run.snapshots)                       # the snapshots, in time order
    run.snapshots.times                      # their times (numpy array)
    s = run.snapshots[-1]                    # by index (negative counts from the end)
    s = run.snapshots.at(0.05)               # the snapshot nearest in time to 0.05
    s.t, s.index                             # its time and its number (snap_NNNNNN)
    s.meta                                   # dict: model, N, scheme, dt, t, strand_version, commit
    s.curves                                 # one Curve per curve, as Simulation.curves: name,
                                             #   closed, points (n x 3), point_data (name -> n
                                             #   values: kappa, ...), vectors (name -> n x 3)
    s.columns                                # dict column -> 1-D array over the points of every
                                             #   curve: curve (int id), x, y, z, each point-data
                                             #   array, each vector as <v>_x, <v>_y, <v>_z, t (the
                                             #   columns of a snapshot's .csv twin)
    for t, columns in run.snapshots: ...     # a snapshot unpacks as (t, columns)

load(folder, source=None): source "vtp" reads diagnostics.csv and the binary snapshots/*.vtp in
the order snapshots.pvd lists them; "csv" the .csv twins ([output] csv = true); "hdf5" run.h5
([output] format = "hdf5" or "both"); None takes run.h5 when the folder has one, else the .vtp
files, else the .csv files. All give the same numbers for the same run, to the last bit. A
snapshot is read from disk when it is accessed, so a run of thousands of snapshots loads at
once. The HDF5 source needs h5py (Debian python3-h5py); the others only numpy. Errors (no such
folder, no output in it, a file that is not strand output) raise ValueError naming the file.
"""
import json
import os
import re
import xml.etree.ElementTree as ET
import zlib

import numpy as np

try:  # the errors are the extension's strand.Error when the package has it
    from ._strand import Error as _Error
except ModuleNotFoundError as _e:
    if _e.name != __package__ + "._strand":
        raise
    _Error = RuntimeError

HDF5_NAME = "run.h5"
SOURCES = ("vtp", "csv", "hdf5")


def load(folder, source=None):
    """The run in output folder `folder` (see the module's docstring)."""
    folder = os.fspath(folder)
    if not os.path.isdir(folder):
        raise ValueError(f"{folder}: not a folder")
    if source is None:
        if os.path.exists(os.path.join(folder, HDF5_NAME)):
            source = "hdf5"
        else:
            source = "vtp" if any(p.endswith(".vtp") for _, _, p in _snapshot_files(folder, "vtp")) else "csv"
    if source in ("vtp", "csv"):
        return _load_files(folder, source)
    if source == "hdf5":
        return _load_hdf5(folder)
    raise ValueError(f"source = {source!r}: not one of {', '.join(map(repr, SOURCES))} or None")


class MissingDependency(_Error):
    """An optional Python package that a call needs is not installed."""


def diagnostics_table(diagnostics):
    """A dict of equally long 1-D arrays (Simulation.diagnostics, Run.diagnostics) as a pandas
    DataFrame: one column per name, in the dict's order (t first), one row per diagnostics row."""
    try:
        import pandas
    except ModuleNotFoundError as e:
        raise MissingDependency("diagnostics_table() needs pandas, which is not installed (Debian: "
                                "apt-get install python3-pandas); the diagnostics are a dict of "
                                "numpy arrays without it") from e
    return pandas.DataFrame(diagnostics)


class Run:
    """A loaded output folder: folder, source, meta, diagnostics, snapshots."""

    def __init__(self, folder, source, meta, diagnostics, snapshots):
        self.folder = folder
        self.source = source
        self.meta = meta
        self.diagnostics = diagnostics
        self.snapshots = snapshots

    def __repr__(self):
        return (f"<strand.Run {self.folder} ({self.source}): {self.meta.get('model', '?')}, "
                f"{len(self.snapshots)} snapshots, {len(next(iter(self.diagnostics.values()), []))} "
                f"diagnostics rows>")

    def diagnostics_table(self):
        """The diagnostics as a pandas DataFrame (see diagnostics_table)."""
        return diagnostics_table(self.diagnostics)


class Curve:
    """One curve of a snapshot, with the attributes of strand.Curve (Simulation.curves)."""

    def __init__(self, name, closed, points, point_data, vectors):
        self.name = name
        self.closed = closed
        self.points = points
        self.point_data = point_data
        self.vectors = vectors

    def __repr__(self):
        return f"<strand.Curve {self.name} of {len(self.points)} points, point_data {list(self.point_data)}>"


class Snapshot:
    """One output time: t, index, meta, curves and columns (the .csv twin's columns)."""

    def __init__(self, t, index, meta, columns, names, closed):
        self.t = t
        self.index = index
        self.meta = meta
        self.columns = columns
        self.curves = _curves(columns, names, closed)

    def __iter__(self):
        return iter((self.t, self.columns))

    def __repr__(self):
        return f"<strand.Snapshot {self.index} t={self.t:g}: {len(self.curves)} curves>"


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


def _curves(columns, names, closed):
    keys = list(columns)
    vectors = _vector_names(keys)
    in_vector = {f"{v}_{a}" for v in vectors for a in "xyz"}
    scalars = [c for c in keys if c not in ("curve", "x", "y", "z", "t") and c not in in_vector]
    out = []
    ids = columns["curve"]
    for c in range(len(names)):
        rows = ids == c
        out.append(Curve(names[c], bool(closed[c]), np.column_stack([columns[a][rows] for a in "xyz"]),
                         {k: columns[k][rows] for k in scalars},
                         {v: np.column_stack([columns[f"{v}_{a}"][rows] for a in "xyz"]) for v in vectors}))
    return out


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


def _snapshot_files(folder, ext):
    """[(t or None, index, path)] of the snapshot files: in .pvd order, else every snap_*.<ext>."""
    pvd = os.path.join(folder, "snapshots.pvd")
    found = []
    if os.path.exists(pvd):
        with open(pvd) as f:
            for t, rel in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read()):
                path = os.path.join(folder, os.path.splitext(rel)[0] + "." + ext)
                if os.path.exists(path):
                    found.append((float(t), path))
    else:
        snaps = os.path.join(folder, "snapshots")
        pattern = r"snap_\d+\." + ext
        names = sorted(n for n in os.listdir(snaps) if re.fullmatch(pattern, n)) if os.path.isdir(snaps) else []
        found = [(None, os.path.join(snaps, n)) for n in names]
    return [(t, int(re.search(r"snap_(\d+)\.\w+$", p).group(1)), p) for t, p in found]


# --- the snapshot CSV twin -------------------------------------------------------------------

_META = re.compile(r"#\s*strand\s+(\S+)\s+commit\s+(\S+)\s*(.*)$")
_CURVE = re.compile(r"#\s*curve\s+(\d+)\s+(closed|open)\s+name=(.*)$")


def _csv_snapshot(path):
    """(meta, columns, names, closed) of a snapshot .csv."""
    comments, columns = _read_table(path)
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
    meta.pop("adaptive", None)  # as a .vtp's and run.h5's snapshots: the run's meta has it
    if not names:  # a CSV without curve lines (written before they existed): ids only
        n = int(columns["curve"].max()) + 1 if len(columns["curve"]) else 0
        names, closed = [f"curve {c}" for c in range(n)], [False] * n
    return meta, columns, names, closed


# --- the binary .vtp -------------------------------------------------------------------------

_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt8": "u1", "UInt64": "<u8"}
_MARK = b'<AppendedData encoding="raw">\n_'


def _inflate(block, offset):
    """The bytes of the zlib-compressed array at offset (UInt64 headers: block count, block size,
    last block size, compressed sizes; then the blocks)."""
    n = int(np.frombuffer(block, "<u8", 1, offset)[0])
    head = np.frombuffer(block, "<u8", 3 + n, offset)
    at = offset + 8 * (3 + n)
    out = []
    for size in head[3:]:
        out.append(zlib.decompress(block[at:at + int(size)]))
        at += int(size)
    return b"".join(out)


def _ascii_strings(text):
    """VTK's ASCII string array: character codes, each string ended by 0."""
    out, chars = [], []
    for code in text.split():
        if code == "0":
            out.append("".join(chars))
            chars = []
        else:
            chars.append(chr(int(code)))
    return out


def _vtp_snapshot(path):
    """(meta, columns, names, closed) of a snap_NNNNNN.vtp (kernel/include/strand/run/output.hpp)."""
    with open(path, "rb") as f:
        data = f.read()
    cut = data.find(_MARK)
    if cut < 0:
        raise ValueError(f"{path}: no raw <AppendedData> block: not a snapshot strand wrote")
    try:
        root = ET.fromstring(data[:cut] + b"</VTKFile>")
    except ET.ParseError as e:
        raise ValueError(f"{path}: not VTK XML ({e})") from None
    block = data[cut + len(_MARK):]
    if root.get("header_type") != "UInt64" or root.get("compressor") != "vtkZLibDataCompressor":
        raise ValueError(f"{path}: not zlib-compressed with UInt64 headers")

    def values(e):
        if e.get("format") == "appended":
            a = np.frombuffer(_inflate(block, int(e.get("offset"))), _TYPES[e.get("type")])
            if e.get("type") == "Float32":  # the vectors: as doubles, as the .csv and run.h5 hold them
                a = a.astype(np.float64)
        else:
            a = np.array((e.text or "").split(), dtype=_TYPES.get(e.get("type"), "<f8"))
        comps = int(e.get("NumberOfComponents", "1"))
        return a.reshape(-1, comps) if comps > 1 else a

    field = {e.get("Name"): e for e in root.find("PolyData").find("FieldData")}
    meta = {}
    for key in ("strand_version", "commit", "model", "scheme"):
        if key in field:
            meta[key] = _ascii_strings(field[key].text)[0]
    meta["N"] = int(values(field["N"])[0])
    meta["dt"] = float(values(field["dt"])[0])
    t = float(values(field["TimeValue"])[0])
    names = _ascii_strings(field["curve_name"].text)
    piece = root.find("PolyData").find("Piece")
    closed = [bool(c) for c in values(piece.find("CellData").find("DataArray[@Name='closed']"))]
    points = values(piece.find("Points").find("DataArray"))
    columns = {}
    for e in piece.find("PointData"):
        a = values(e)
        if a.ndim == 2:
            for i, axis in enumerate("xyz"):
                columns[f"{e.get('Name')}_{axis}"] = np.ascontiguousarray(a[:, i])
        else:
            columns[e.get("Name")] = a.astype(int) if e.get("Name") == "curve" else a
        if e.get("Name") == "curve":
            columns.update({axis: np.ascontiguousarray(points[:, i]) for i, axis in enumerate("xyz")})
    columns["t"] = np.full(len(points), t)
    meta["t"] = t
    return meta, columns, names, closed


def _load_files(folder, source):
    diag_path = os.path.join(folder, "diagnostics.csv")
    files = _snapshot_files(folder, source)
    if not os.path.exists(diag_path) and not files:
        raise ValueError(f"{folder}: no diagnostics.csv and no snapshots: not a strand output folder")
    diagnostics = _read_table(diag_path)[1] if os.path.exists(diag_path) else {}
    parse = _vtp_snapshot if source == "vtp" else _csv_snapshot

    def read(i):
        t, index, path = files[i]
        meta, columns, names, closed = parse(path)
        if "t" in columns and len(columns["t"]):
            t = float(columns["t"][0])
        meta.setdefault("t", t)
        return Snapshot(t, index, meta, columns, names, closed)

    times = [t for t, _, _ in files]
    if any(t is None for t in times):
        times = [read(i).t for i in range(len(files))]
    meta = _run_json(folder)
    if files:
        first = read(0).meta
        meta.update({k: v for k, v in first.items() if k != "t"})
    return Run(folder, source, meta, diagnostics, Snapshots(times, [i for _, i, _ in files], read))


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
        for key in ("strand_version", "commit", "model", "scheme", "N", "dt", "adaptive"):
            if key in f.attrs:
                v = f.attrs[key]
                meta[key] = _typed(key, _text(v) if isinstance(v, (bytes, str)) else v.item())
        if "diagnostics" not in f or "time" not in f:
            raise ValueError(f"{path}: no /diagnostics group or /time: not a strand run file")
        g = f["diagnostics"]
        # A row or snapshot counts once its time is written (the writer writes it last).
        rows = len(g["time"])
        diagnostics = {_text(c): g["time" if _text(c) == "t" else _text(c)][:rows] for c in g.attrs["columns"]}
        times = f["time"][()]
        indices = f["index"][:len(times)]
        # The layout comes with the first snapshot: a run stopped before it has none.
        layout = "columns" in f.attrs
        columns = [_text(c) for c in f.attrs["columns"]] if layout else []
        names = [_text(n) for n in f.attrs["curve_names"]] if layout else []
        closed = list(f.attrs["curve_closed"]) if layout else []
    file_meta = {k: v for k, v in meta.items() if k in ("strand_version", "commit", "model", "N", "scheme", "dt")}

    def read(i):
        with h5py.File(path, "r") as f:
            table = {"curve": f["curve"][()].astype(int)}
            position = f["position"][i]
            table.update({axis: np.ascontiguousarray(position[:, k]) for k, axis in enumerate("xyz")})
            for c in columns[2:]:
                a = f[c][i]
                if a.ndim == 2:
                    table.update({f"{c}_{axis}": np.ascontiguousarray(a[:, k]) for k, axis in enumerate("xyz")})
                else:
                    table[c] = a
        table["t"] = np.full(len(table["curve"]), times[i])
        return Snapshot(float(times[i]), int(indices[i]), dict(file_meta, t=float(times[i])), table, names, closed)

    return Run(folder, "hdf5", meta, diagnostics, Snapshots(times, indices, read))
