#!/usr/bin/python3
"""3-D curve snapshots of strand run folders: three projections and a 3-D view of every
snapshot (one colour per curve, faint = early), and kappa, kappa1, kappa2, tau (those present)
against arclength at the last snapshot.

    /usr/bin/python3 share/plot/plot3d.py RUN_DIR [RUN_DIR ...]
        # writes RUN_DIR/curves3d.png and RUN_DIR/kappa.png for each run
    /usr/bin/python3 share/plot/plot3d.py RUN_DIR --gallery 0,1.6,2.1,2.6,4,12 --history twist,writhe,energy
        # also RUN_DIR/gallery.png (3-D panels at those times) and RUN_DIR/history.png
    /usr/bin/python3 share/plot/plot3d.py --overlay OUT.png FIELD RUN_DIR[=LABEL] ...
        # FIELD (e.g. kappa) of each run's last snapshot against arclength, on one axes (Fig. 13)

Reads RUN_DIR/snapshots.pvd (the snapshot times) and the snapshots/snap_NNNNNN.vtp it lists: one
polyline per curve (a closed curve repeats its first point; an open, periodic one does not), the
curve names (field data curve_name) and the point data. Panels are titled with the run's folder
name and the time. Needs numpy and matplotlib (Debian's /usr/bin/python3 has both; the pyenv
python3 on PATH may not).
"""
import argparse
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIELDS = ("kappa", "kappa1", "kappa2", "tau")
COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


def run_name(run):
    """The run's name: its folder's base name (never a path)."""
    return os.path.basename(os.path.normpath(os.path.abspath(run)))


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


def load_vtp(path):
    """The curves of one snapshot: [{"name", "closed", "points" (n x 3), "data" {name: n or n x 3}}]
    and the time stored in the file (None when it has none)."""
    root = ET.parse(path).getroot()
    poly = root.find("PolyData")
    piece = poly.find("Piece")
    field = {a.get("Name"): a for a in poly.findall("FieldData/DataArray")}
    names = _strings(field["curve_name"]) if "curve_name" in field else []
    t = float(_values(field["TimeValue"])[0]) if "TimeValue" in field else None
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
        repeats = len(ids) > 1 and ids[-1] == ids[0]
        closed = bool(cell["closed"][c]) if "closed" in cell else repeats
        if repeats:
            ids = ids[:-1]
        curves.append({
            "name": names[c] if c < len(names) else f"curve {c}",
            "closed": closed,
            "points": points[ids],
            "data": {k: v[ids] for k, v in point_data.items() if k != "curve"},
        })
    return curves, t


def snapshots(run):
    """[(t, vtp path)] of a run, in time order: from snapshots.pvd, else the .vtp files alone."""
    pvd = os.path.join(run, "snapshots.pvd")
    if os.path.exists(pvd):
        with open(pvd) as f:
            found = [(float(t), os.path.join(run, p))
                     for t, p in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read())]
        return sorted(s for s in found if os.path.exists(s[1]))
    found = []
    for path in sorted(glob.glob(os.path.join(run, "snapshots", "snap_*.vtp"))):
        t = load_vtp(path)[1]
        found.append((float("nan") if t is None else t, path))
    return found


def require_snapshots(run):
    """snapshots(run), or exit with a message naming the folder when it has none."""
    snaps = snapshots(run)
    if not snaps:
        sys.exit(f"plot3d: no snapshots in {run} (snapshots.pvd, snapshots/snap_*.vtp)")
    return snaps


def cube(loaded):
    """Centre and half side of a cube holding every curve of the loaded snapshots (equal 3-D axes)."""
    allp = np.vstack([curve["points"] for _, curves in loaded for curve in curves])
    return 0.5 * (allp.min(0) + allp.max(0)), 0.5 * max(np.ptp(allp, axis=0).max(), 1e-12)


def arclength(points):
    """Arclength at each point from the first (the closing segment of a closed curve is not
    counted: s stays in [0, L))."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def polyline(curve):
    """The points to draw: a closed curve is joined back to its first point, an open one is not."""
    p = curve["points"]
    return np.vstack([p, p[:1]]) if curve["closed"] and len(p) > 1 else p


def time_span(times):
    return f"t = {times[0]:.4g}" if len(times) == 1 or times[0] == times[-1] else \
        f"t = {times[0]:.4g} to {times[-1]:.4g}"


def plot_run(run):
    snaps = require_snapshots(run)
    name = run_name(run)
    loaded = [(t, load_vtp(path)[0]) for t, path in snaps]
    times = [t for t, _ in loaded]
    span = time_span(times)
    fig = plt.figure(figsize=(16, 4.6))
    axes = [fig.add_subplot(1, 4, i + 1) for i in range(3)] + [fig.add_subplot(1, 4, 4, projection="3d")]
    planes = [(0, 1), (0, 2), (1, 2)]
    shade = np.linspace(0.25, 1.0, len(loaded)) if len(loaded) > 1 else [1.0]
    for k, ((t, curves), alpha) in enumerate(zip(loaded, shade)):
        last = k == len(loaded) - 1
        for c, curve in enumerate(curves):
            p = polyline(curve)
            colour = COLOURS[c % len(COLOURS)]
            label = curve["name"] if last else None
            for ax, (i, j) in zip(axes[:3], planes):
                ax.plot(p[:, i], p[:, j], color=colour, alpha=alpha, lw=1.2 if last else 0.7, label=label)
            axes[3].plot(p[:, 0], p[:, 1], p[:, 2], color=colour, alpha=alpha, lw=1.2 if last else 0.7, label=label)
    for ax, (i, j) in zip(axes[:3], planes):
        ax.set_xlabel("xyz"[i])
        ax.set_ylabel("xyz"[j])
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"{name}: {'xyz'[i]}-{'xyz'[j]}, {span}", fontsize=9)
    centre, half = cube(loaded)
    for setter, c in zip((axes[3].set_xlim, axes[3].set_ylim, axes[3].set_zlim), centre):
        setter(c - half, c + half)
    axes[3].set_xlabel("x")
    axes[3].set_ylabel("y")
    axes[3].set_zlabel("z")
    axes[3].set_title(f"{name}: 3-D, {span}", fontsize=9)
    axes[3].legend(fontsize=8, loc="upper left")
    fig.suptitle(f"{name}: {len(loaded)} snapshots, {span} (faint = early)", fontsize=10)
    fig.tight_layout()
    curves_png = os.path.join(run, "curves3d.png")
    fig.savefig(curves_png, dpi=120)
    plt.close(fig)

    t, curves = loaded[-1]
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    styles = ["-", "--", "-.", ":"]
    for c, curve in enumerate(curves):
        s = arclength(curve["points"])
        for f, field in enumerate(FIELDS):
            if field in curve["data"] and curve["data"][field].ndim == 1:
                label = field if len(curves) == 1 else f"{curve['name']}: {field}"
                colour = COLOURS[f % len(COLOURS)] if len(curves) == 1 else COLOURS[c % len(COLOURS)]
                ax.plot(s, curve["data"][field], styles[f % len(styles)] if len(curves) > 1 else "-",
                        color=colour, label=label)
    ax.set_xlabel("arclength s")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set_title(f"{name}, t = {t:.4g}", fontsize=10)
    fig.tight_layout()
    kappa_png = os.path.join(run, "kappa.png")
    fig.savefig(kappa_png, dpi=120)
    plt.close(fig)
    print(f"wrote {curves_png}, {kappa_png}")


def overlay(out, field, runs):
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    times = []
    for spec in runs:
        run, _, label = spec.partition("=")
        snaps = require_snapshots(run)
        t, path = snaps[-1]
        times.append(t)
        curves = load_vtp(path)[0]
        for curve in curves:
            if field not in curve["data"]:
                sys.exit(f"plot3d: {run_name(run)} has no point field {field!r} "
                         f"(it has {', '.join(sorted(curve['data']))})")
            text = label or run_name(run)
            if len(curves) > 1:
                text += f": {curve['name']}"
            ax.plot(arclength(curve["points"]), curve["data"][field], label=f"{text} (t = {t:.4g})")
    ax.set_xlabel("arclength s")
    ax.set_ylabel(field)
    ax.legend(fontsize=8)
    ax.set_title(f"{field} at the last snapshot, {time_span(sorted(times))}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")


def tube(ax, curve, radius, colour, sides=12):
    """Draws a closed rod as a tube of the given radius around its centreline. With the material
    normal N1 in the point data (the kirchhoff model writes it) a dark stripe runs along N1, so
    the tube shows the rod's twist; without it, the tube is plain."""
    p = curve["points"]
    data = curve["data"]
    if "N1" in data and "N2" in data:
        n1, n2 = data["N1"], data["N2"]
    else:  # any smooth normal pair: the tangent's rotation of a fixed axis
        t = np.gradient(p, axis=0)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        ref = np.where(np.abs(t[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
        n1 = np.cross(t, ref)
        n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
        n2 = np.cross(t, n1)
    close = (lambda a: np.vstack([a, a[:1]])) if curve["closed"] else (lambda a: a)
    p, n1, n2 = close(p), close(n1), close(n2)
    theta = np.linspace(0.0, 2.0 * np.pi, sides + 1)
    ring = np.cos(theta)[None, :, None] * n1[:, None, :] + np.sin(theta)[None, :, None] * n2[:, None, :]
    surface = p[:, None, :] + radius * ring
    base = np.array(matplotlib.colors.to_rgb(colour))
    stripe = np.cos(0.5 * (theta[:-1] + theta[1:])) > np.cos(np.pi / sides + 1e-9)  # the face on N1
    faces = np.where(stripe[None, :, None], 0.35 * base, base)
    faces = np.broadcast_to(faces, (len(p) - 1, sides, 3))
    ax.plot_surface(surface[..., 0], surface[..., 1], surface[..., 2], facecolors=faces, shade=True,
                    linewidth=0, antialiased=False, rstride=1, cstride=1)


def gallery(run, times):
    """RUN/gallery.png: one 3-D panel per requested time (the nearest snapshot), each curve drawn
    as a tube of radius 3 grid spacings (the paper's rod radius, Sec. 7.5) with a stripe along the
    material normal N1 where the snapshot has it, on common axes (the paper's Figs. 15, 16)."""
    snaps = require_snapshots(run)
    picked = [min(snaps, key=lambda s: abs(s[0] - t)) for t in times]
    loaded = [(t, load_vtp(path)[0]) for t, path in picked]
    centre, half = cube(loaded)
    cols = min(len(loaded), 4)
    rows = (len(loaded) + cols - 1) // cols
    fig = plt.figure(figsize=(4.2 * cols, 4.6 * rows))
    for k, (t, curves) in enumerate(loaded):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        for c, curve in enumerate(curves):
            radius = 3.0 * arclength(polyline(curve))[-1] / len(curve["points"])
            tube(ax, curve, radius, COLOURS[c % len(COLOURS)])
        for setter, mid in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
            setter(mid - half, mid + half)
        ax.set_box_aspect((1, 1, 1), zoom=0.88)  # room for the z label
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
        ax.set_title(f"{run_name(run)}, t = {t:.4g}", fontsize=10)
    fig.tight_layout()
    out = os.path.join(run, "gallery.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"wrote {out}")


def history(run, columns):
    """RUN/history.png: the named diagnostics.csv columns against t, one axes each."""
    with open(os.path.join(run, "diagnostics.csv")) as f:
        header = f.readline().strip().split(",")
        rows = np.array([[float(v) for v in line.split(",")] for line in f if line.strip()])
    missing = [c for c in columns if c not in header]
    if missing:
        sys.exit(f"plot3d: {run_name(run)} has no diagnostics {', '.join(missing)} (it has {', '.join(header[1:])})")
    fig, axes = plt.subplots(1, len(columns), figsize=(4 * len(columns), 3.4), squeeze=False)
    for ax, column in zip(axes[0], columns):
        ax.plot(rows[:, 0], rows[:, header.index(column)])
        ax.set_xlabel("t")
        ax.set_ylabel(column)
        ax.set_title(f"{run_name(run)}: {column}", fontsize=10)
    fig.tight_layout()
    out = os.path.join(run, "history.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"wrote {out}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR",
                    help="run folders (with --overlay: RUN_DIR[=LABEL], the legend label)")
    ap.add_argument("--overlay", nargs=2, metavar=("OUT.png", "FIELD"),
                    help="plot FIELD of each run's last snapshot against arclength into OUT.png")
    ap.add_argument("--gallery", metavar="T1,T2,...",
                    help="also write RUN_DIR/gallery.png: a 3-D panel at each of these times (nearest snapshot)")
    ap.add_argument("--history", metavar="COLUMN,...",
                    help="also write RUN_DIR/history.png: these diagnostics against t (e.g. twist,writhe,energy)")
    a = ap.parse_args(argv)
    if a.overlay:
        overlay(a.overlay[0], a.overlay[1], a.runs)
        return
    for run in a.runs:
        plot_run(run)
        if a.gallery:
            gallery(run, [float(t) for t in a.gallery.split(",")])
        if a.history:
            history(run, a.history.split(","))


if __name__ == "__main__":
    main()
