#!/usr/bin/python3
"""3-D curve snapshots of strand run folders: three projections and a 3-D view of a few
snapshots (the first, the last and up to --times - 2 evenly between; coloured by t, one line
style per curve), and kappa, kappa1, kappa2, tau (those present) against s/L at the last snapshot.

    /usr/bin/python3 share/plot/plot3d.py RUN_DIR [RUN_DIR ...] [--out DIR] [--title NAME] [--times 6]
        # writes DIR/curves3d.png and DIR/kappa.png for each run (DIR: RUN_DIR/figures)
    /usr/bin/python3 share/plot/plot3d.py RUN_DIR --gallery 0,1.6,2.1,2.6,4,12 --history twist,writhe,energy
        # also DIR/gallery.png (3-D panels at those times) and DIR/history.png (the columns against
        # t; the run's invariants, run.json's invariant_drift, as relative deviations on log axes)
    /usr/bin/python3 share/plot/plot3d.py --overlay OUT.png FIELD RUN_DIR[=LABEL] ...
        # FIELD (e.g. kappa) of each run's last snapshot against s/L, on one axes (Fig. 13)

Reads RUN_DIR with strand.load (the installed strand package: run.h5, else snapshots.pvd and
the .vtp files it lists): each snapshot's curves, with their names, closed or open (a closed curve is drawn joined
back to its first point; an open, periodic one is not), and their point fields. Panels are titled
with the run's name (its folder's, or --title) and the time.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figstyle as fs  # noqa: E402
from figstyle import matplotlib, plt  # noqa: E402

FIELDS = ("kappa", "kappa1", "kappa2", "tau")
STYLES = ("-", "--", "-.", ":")


def load(run):
    """The run in folder `run` (strand.load), or exit 2 naming the run when it has no snapshots."""
    loaded = fs.load("plot3d", run)
    if not len(loaded.snapshots):
        fs.fail("plot3d", f"no snapshots in {fs.run_name(run)} (snapshots.pvd and its .vtp files, or run.h5)")
    return loaded


def cube(loaded):
    """Centre and half side of a cube holding every curve of the loaded snapshots (equal 3-D axes)."""
    allp = np.vstack([curve.points for _, curves in loaded for curve in curves])
    return 0.5 * (allp.min(0) + allp.max(0)), 0.5 * max(np.ptp(allp, axis=0).max(), 1e-12)


def arclength(points):
    """Arclength at each point from the first (the closing segment of a closed curve is not
    counted: s stays in [0, L))."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def polyline(curve):
    """The points to draw: a closed curve is joined back to its first point, an open one is not."""
    p = curve.points
    return np.vstack([p, p[:1]]) if curve.closed and len(p) > 1 else p


def time_span(times):
    return f"t = {times[0]:.4g}" if len(times) == 1 or times[0] == times[-1] else \
        f"t = {times[0]:.4g} to {times[-1]:.4g}"


def chosen(n, k):
    """Indices of k of n snapshots: the first, the last and the rest evenly between (all when n <= k)."""
    return sorted(set(np.linspace(0, n - 1, max(2, min(n, k))).round().astype(int).tolist()))


def plot_run(run, out, name, count=6):
    loaded = [(run.snapshots[i].t, run.snapshots[i].curves) for i in chosen(len(run.snapshots), count)]
    times = [t for t, _ in loaded]
    span = time_span(times)
    norm, colour = fs.time_colours(times)
    fig = plt.figure(figsize=(17, 4.6), constrained_layout=True)
    axes = [fig.add_subplot(1, 4, i + 1) for i in range(3)] + [fig.add_subplot(1, 4, 4, projection="3d")]
    planes = [(0, 1), (0, 2), (1, 2)]
    for k, (t, curves) in enumerate(loaded):
        last = k == len(loaded) - 1
        for c, curve in enumerate(curves):
            p = polyline(curve)
            style = {"color": colour(t), "ls": STYLES[c % len(STYLES)], "lw": 1.3 if last else 0.7}
            for ax, (i, j) in zip(axes[:3], planes):
                ax.plot(p[:, i], p[:, j], **style)
            axes[3].plot(p[:, 0], p[:, 1], p[:, 2], **style)
    for ax, (i, j) in zip(axes[:3], planes):
        fs.label_axes(ax, "xyz"[i], "xyz"[j])
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"{'xyz'[i]}-{'xyz'[j]} projection", fontsize=9)
    centre, half = cube(loaded)
    for setter, c in zip((axes[3].set_xlim, axes[3].set_ylim, axes[3].set_zlim), centre):
        setter(c - half, c + half)
    axes[3].set_box_aspect((1, 1, 1))
    axes[3].set_xlabel(fs.symbol("x"))
    axes[3].set_ylabel(fs.symbol("y"))
    axes[3].set_zlabel(fs.symbol("z"))
    axes[3].set_title("3-D view", fontsize=9)
    curves = loaded[-1][1]
    if len(curves) > 1:  # line style names the curve
        axes[3].legend([matplotlib.lines.Line2D([], [], color="k", ls=STYLES[c % len(STYLES)]) for c in range(len(curves))],
                       [curve.name for curve in curves], fontsize=8, loc="upper left")
    fs.time_colourbar(fig, axes, norm)
    fig.suptitle(f"{name}: {len(loaded)} of {len(run.snapshots)} snapshots, {span}", fontsize=10)
    curves_png = fs.save(fig, os.path.join(out, "curves3d.png"))

    t, curves = loaded[-1]
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    shown = []
    for c, curve in enumerate(curves):
        s = arclength(curve.points)
        s = s / arclength(polyline(curve))[-1]
        for f, field in enumerate(FIELDS):
            if field in curve.point_data and curve.point_data[field].ndim == 1:
                label = fs.symbol(field) if len(curves) == 1 else f"{curve.name}: {fs.symbol(field)}"
                ax.plot(s, curve.point_data[field], STYLES[f % len(STYLES)] if len(curves) > 1 else "-",
                        color=fs.COLOURS[(f if len(curves) == 1 else c) % len(fs.COLOURS)], label=label)
                shown.append(field)
    fs.label_axes(ax, "s/L", shown[0] if len(set(shown)) == 1 else "")
    if len(set(shown)) > 1:
        ax.set_ylabel(", ".join(fs.symbol(f) for f in dict.fromkeys(shown)))
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set_title(f"{name}: curvature at t = {t:.4g}", fontsize=10)
    return [curves_png, fs.save(fig, os.path.join(out, "kappa.png"))]


def overlay(out, field, runs, at=None):
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    times = []
    for spec in runs:
        run, label = fs.split_label(spec)
        snapshots = load(run).snapshots
        last = snapshots[-1] if at is None else snapshots.at(at)
        t, curves = last.t, last.curves
        times.append(t)
        for curve in curves:
            if field not in curve.point_data:
                fs.fail("plot3d", f"{fs.run_name(run)} has no point field {field!r} "
                                  f"(it has {', '.join(sorted(curve.point_data))})")
            text = label if len(curves) == 1 else f"{label}: {curve.name}"
            s = arclength(curve.points) / arclength(polyline(curve))[-1]
            ax.plot(s, curve.point_data[field], label=f"{text} (t = {t:.4g})")
    fs.label_axes(ax, "s/L", field)
    ax.legend(fontsize=8)
    when = "the last snapshot" if at is None else "the snapshot nearest t = " + f"{at:.4g}"
    ax.set_title(f"{fs.symbol(field)} at {when}, {time_span(sorted(times))}", fontsize=10)
    return fs.save(fig, out)


def tube(ax, curve, radius, colour, sides=12):
    """Draws a closed rod as a tube of the given radius around its centreline. With the material
    normal N1 in the point data (the kirchhoff model writes it) a dark stripe runs along N1, so
    the tube shows the rod's twist; without it, the tube is plain."""
    p = curve.points
    data = curve.vectors
    if "N1" in data and "N2" in data:
        n1, n2 = data["N1"], data["N2"]
    else:  # any smooth normal pair: the tangent's rotation of a fixed axis
        t = np.gradient(p, axis=0)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        ref = np.where(np.abs(t[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
        n1 = np.cross(t, ref)
        n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
        n2 = np.cross(t, n1)
    close = (lambda a: np.vstack([a, a[:1]])) if curve.closed else (lambda a: a)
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


def gallery(run, out, name, times):
    """DIR/gallery.png: one 3-D panel per requested time (the nearest snapshot), each curve drawn
    as a tube of radius 3 grid spacings (the paper's rod radius, Sec. 7.5) with a stripe along the
    material normal N1 where the snapshot has it, on common axes (the paper's Figs. 15, 16)."""
    loaded = [(s.t, s.curves) for s in (run.snapshots.at(t) for t in times)]
    centre, half = cube(loaded)
    cols = min(len(loaded), 4)
    rows = (len(loaded) + cols - 1) // cols
    fig = plt.figure(figsize=(4.2 * cols, 4.6 * rows))
    for k, (t, curves) in enumerate(loaded):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        for c, curve in enumerate(curves):
            radius = 3.0 * arclength(polyline(curve))[-1] / len(curve.points)
            tube(ax, curve, radius, fs.COLOURS[c % len(fs.COLOURS)])
        for setter, mid in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
            setter(mid - half, mid + half)
        ax.set_box_aspect((1, 1, 1), zoom=0.88)  # room for the z label
        ax.locator_params(nbins=4)  # fewer, smaller ticks: the default ones overlap at this panel size
        ax.tick_params(labelsize=7)
        ax.set_xlabel(fs.symbol("x"))
        ax.set_ylabel(fs.symbol("y"))
        ax.set_zlabel(fs.symbol("z"))
        ax.set_title(f"{name}, t = {t:.4g}", fontsize=10)
    fig.tight_layout()
    return fs.save(fig, os.path.join(out, "gallery.png"))


def history(run, out, name, columns):
    """DIR/history.png: the named diagnostics.csv columns against t, one axes each; the run's
    invariants (run.json invariant_drift) as |q - q(0)| / |q(0)| on a log axis."""
    d = run.diagnostics
    missing = [c for c in columns if c not in d]
    if missing:
        fs.fail("plot3d", f"{name} has no diagnostics {', '.join(missing)} (it has {', '.join(list(d)[1:])})")
    invariants = run.meta.get("invariant_drift", {})
    fig, axes = plt.subplots(1, len(columns), figsize=(4 * len(columns), 3.4), squeeze=False, constrained_layout=True)
    for ax, column in zip(axes[0], columns):
        if column in invariants:
            fs.relative_deviation(ax, d["t"], d[column])
            ax.set_ylabel("relative deviation")
            ax.set_title(f"{fs.symbol(column)}: |q - q(0)| / |q(0)|", fontsize=10)
        else:
            ax.plot(d["t"], d[column])
            fs.label_axes(ax, "t", column)
            ax.set_title(fs.symbol(column), fontsize=10)
    fig.suptitle(f"{name}: diagnostics against t", fontsize=10)
    return fs.save(fig, os.path.join(out, "history.png"))


def main(argv=None):
    ap = fs.parser(__doc__, "folder for the figures (default: each RUN_DIR/figures)")
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR",
                    help="run folders (with --overlay: RUN_DIR[=LABEL], the legend label)")
    ap.add_argument("--at", type=float, metavar="T",
                    help="with --overlay: each run's snapshot nearest t = T instead of its last")
    ap.add_argument("--overlay", nargs=2, metavar=("OUT.png", "FIELD"),
                    help="plot FIELD of each run's last snapshot against s/L into OUT.png")
    ap.add_argument("--gallery", metavar="T1,T2,...",
                    help="also write DIR/gallery.png: a 3-D panel at each of these times (nearest snapshot)")
    ap.add_argument("--times", type=int, default=6, metavar="K",
                    help="snapshots in curves3d.png: the first, the last and K - 2 between (default 6)")
    ap.add_argument("--history", metavar="COLUMN,...",
                    help="also write DIR/history.png: these diagnostics against t (e.g. twist,writhe,energy)")
    a = ap.parse_args(argv)
    if a.overlay:
        return [overlay(a.overlay[0], a.overlay[1], a.runs, a.at)]
    written = []
    for folder in a.runs:
        out = fs.out_dir(a, folder)
        name = a.title or fs.run_name(folder)
        run = load(folder)
        written += plot_run(run, out, name, a.times)
        if a.gallery:
            written.append(gallery(run, out, name, [float(t) for t in a.gallery.split(",")]))
        if a.history:
            written.append(history(run, out, name, a.history.split(",")))
    return written


if __name__ == "__main__":
    main()
