"""What every script in share/plot/ shares: the command line (a run's name, --out, --title), the
readers of a run folder and of scan-dt JSON, and the figure standards (the paper's symbols on
labelled axes, time as a colour map with a colour bar, conserved quantities as relative
deviations on log axes). Scripts import it from their own folder; it needs numpy and matplotlib
(Debian's /usr/bin/python3 has both) and draws with the Agg backend.
"""
import argparse
import csv
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 120
CMAP = "viridis"
# No offset axes: an offset (1e-5 + 1.0087) hid a jump in fig07's area.
plt.rcParams["axes.formatter.useoffset"] = False
COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"]

# Column and field names as the paper writes them (mathtext); anything else is shown as named.
SYMBOLS = {
    "t": r"$t$", "alpha": r"$\alpha$", "s": r"$s$", "s/L": r"$s/L$", "x": r"$x$", "y": r"$y$", "z": r"$z$",
    "L": r"$L$", "kappa": r"$\kappa$", "kappa1": r"$\kappa_1$", "kappa2": r"$\kappa_2$", "tau": r"$\tau$",
    "omega": r"$\omega$", "gamma": r"$\gamma$", "theta": r"$\theta$", "area": r"$A$",
    "kappa_max": r"$\kappa_{\max}$", "kappa_min": r"$\kappa_{\min}$", "isoperimetric": r"$4\pi A/L^2$",
    "closure": "closure residual", "twist": "twist Tw", "writhe": "writhe Wr", "link": "link Lk",
    "energy": "energy E", "min_neck": "narrowest neck", "y_amplitude": r"$y$ amplitude",
    "contact_distance": "contact distance", "min_distance": "minimum separation", "circulation": "circulation",
    "normal_velocity": r"$U$",
}


def symbol(name):
    return SYMBOLS.get(name, name.replace("_", " "))


# ---- the command line -----------------------------------------------------------------------

def parser(doc, out_help="folder for the figures (default: the run folder)"):
    """An ArgumentParser whose --help prints the script's docstring, with --out DIR and --title."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", metavar="DIR", help=out_help)
    p.add_argument("--title", help="the name in the figures' titles (default: the run folder's name)")
    return p


def run_name(folder):
    """A run's name: its folder's base name, never a path."""
    return os.path.basename(os.path.normpath(os.path.abspath(folder)))


def out_dir(args, default):
    """args.out, else default; created."""
    out = args.out or default
    os.makedirs(out, exist_ok=True)
    return out


def fail(script, message):
    """Bad input: one line naming the script, exit 2."""
    print(f"{script}: {message}", file=sys.stderr)
    sys.exit(2)


# ---- reading ---------------------------------------------------------------------------------

def read_table(path):
    """A numeric CSV with a header row (diagnostics.csv, a snapshot's CSV) as {column: array};
    lines starting with '#' (a metadata header) are skipped."""
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#")) if r]
    header, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body]) if body else np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def run_info(folder):
    """run.json of a run folder ({} when it has none)."""
    path = os.path.join(folder, "run.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def diagnostics(folder):
    return read_table(os.path.join(folder, "diagnostics.csv"))


def snapshot_files(folder):
    """[(t, path of the .vtp without its extension)] of a run, in time order: from snapshots.pvd,
    else the snapshots/snap_*.vtp files with the time each stores."""
    pvd = os.path.join(folder, "snapshots.pvd")
    if os.path.exists(pvd):
        with open(pvd) as f:
            found = [(float(t), os.path.join(folder, os.path.splitext(p)[0]))
                     for t, p in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read())]
        return sorted(s for s in found if os.path.exists(s[1] + ".vtp") or os.path.exists(s[1] + ".csv"))
    snaps = os.path.join(folder, "snapshots")
    stems = sorted(os.path.join(snaps, f[:-4]) for f in os.listdir(snaps) if f.endswith(".vtp")) \
        if os.path.isdir(snaps) else []
    return sorted((read_curves(s)[1], s) for s in stems)


def snapshot_tables(folder):
    """[(t, {column: array})] of a run's snapshot CSVs (columns curve, x, y, z, alpha and the point
    fields, kappa, ...), in time order."""
    return [(t, read_table(stem + ".csv")) for t, stem in snapshot_files(folder) if os.path.exists(stem + ".csv")]


def nearest(snaps, t):
    """The (t, ...) entry of a time-ordered list nearest to t."""
    return min(snaps, key=lambda s: abs(s[0] - t))


def _values(array, dtype=float):
    return np.array((array.text or "").split(), dtype=dtype)


def _strings(array):
    """A VTK ASCII string array: character codes, each string ended by 0."""
    out, chars = [], []
    for code in _values(array, int):
        if code == 0:
            out.append("".join(chars))
            chars = []
        else:
            chars.append(chr(code))
    return out


def read_curves(stem):
    """The curves of one snapshot (stem + ".vtp"): [{"name", "closed", "points" (n x 3), "data"
    {name: n or n x 3}}], and the time the file stores (nan when it has none)."""
    poly = ET.parse(stem + ".vtp").getroot().find("PolyData")
    piece = poly.find("Piece")
    field = {a.get("Name"): a for a in poly.findall("FieldData/DataArray")}
    names = _strings(field["curve_name"]) if "curve_name" in field else []
    t = float(_values(field["TimeValue"])[0]) if "TimeValue" in field else float("nan")
    points = _values(piece.find("Points/DataArray")).reshape(-1, 3)
    point_data = {}
    for a in piece.findall("PointData/DataArray"):
        v = _values(a)
        k = int(a.get("NumberOfComponents", "1"))
        point_data[a.get("Name")] = v.reshape(-1, k) if k > 1 else v
    cell = {a.get("Name"): _values(a, int) for a in piece.findall("CellData/DataArray")}
    lines = {a.get("Name"): _values(a, int) for a in piece.findall("Lines/DataArray")}
    curves, start = [], 0
    for c, end in enumerate(lines.get("offsets", [])):
        ids = lines["connectivity"][start:end]
        start = end
        repeats = len(ids) > 1 and ids[-1] == ids[0]  # a closed curve repeats its first point
        closed = bool(cell["closed"][c]) if "closed" in cell else repeats
        if repeats:
            ids = ids[:-1]
        curves.append({"name": names[c] if c < len(names) else f"curve {c}", "closed": closed, "points": points[ids],
                       "data": {k: v[ids] for k, v in point_data.items() if k != "curve"}})
    return curves, t


def read_scan(path):
    """A `runner scan-dt --json` file."""
    with open(path) as f:
        return json.load(f)


def split_label(spec):
    """PATH[=LABEL] -> (PATH, LABEL or the run's name)."""
    path, _, label = spec.partition("=")
    return path, label or run_name(path)


# ---- drawing ---------------------------------------------------------------------------------

def time_colours(times):
    """(norm, colour of t): time as a colour map, the same for every panel of a figure."""
    lo, hi = min(times), max(times)
    norm = matplotlib.colors.Normalize(lo, hi if hi > lo else lo + 1.0)
    cmap = plt.get_cmap(CMAP)
    return norm, lambda t: cmap(norm(t))


def time_colourbar(fig, axes, norm):
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=CMAP), ax=axes, pad=0.02, fraction=0.04)
    bar.set_label(symbol("t"))
    return bar


def label_axes(ax, x, y):
    """Axis labels from column names (the paper's symbols); an empty y leaves the y label alone."""
    ax.set_xlabel(symbol(x))
    if y:
        ax.set_ylabel(symbol(y))


def relative_deviation(ax, t, values, reference=None, **style):
    """A conserved quantity q on a log axis as |q - q_ref| / |q_ref(0)|, q_ref = q(0) unless given
    (an exact law, e.g. A(0) - 2 pi t); exact zeros (t = 0) are left out. Returns the largest."""
    ref = np.full_like(values, values[0]) if reference is None else reference
    dev = np.abs(values - ref) / max(abs(ref[0]), 1e-300)
    keep = dev > 0
    ax.semilogy(t[keep], dev[keep], **({"marker": ".", "ms": 3, "lw": 0.9} | style))
    ax.set_xlabel(symbol("t"))
    return float(dev.max()) if len(dev) else 0.0


def log_positive(ax, t, values, **style):
    """A positive quantity (a residual, a distance) on a log axis; non-positive values left out."""
    keep = values > 0
    ax.semilogy(t[keep], values[keep], **({"marker": ".", "ms": 3, "lw": 0.9} | style))


def slope_guide(ax, x, y, order, label=None, **style):
    """A dashed line of slope `order` on log-log axes from (x, y) a decade to the right, labelled at
    its right end."""
    xs = np.array([x, 10.0 * x])
    ax.loglog(xs, y * (xs / x) ** order, **({"color": "0.4", "ls": "--", "lw": 0.8} | style))
    if label:
        ax.annotate(label, (xs[1], y * 10.0 ** order), fontsize=7, color="0.3", textcoords="offset points",
                    xytext=(3, 0), ha="left", va="center")


def save(fig, path):
    """Writes the figure (tight layout unless it has a colour bar laid out already) and closes it."""
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    print(path)
    return path
