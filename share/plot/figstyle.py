"""What every script in share/plot/ shares: the command line (a run's name, --out, --title), run
folders read through the installed strand package (strand.load: run.h5, else the .vtp files), the reader of
scan-dt JSON, and the figure standards (the paper's symbols on labelled axes, time as a colour
map with a colour bar, conserved quantities as relative deviations on log axes). Scripts import it
from their own folder; it needs numpy and matplotlib (Debian's /usr/bin/python3 has both; h5py,
python3-h5py, for a run.h5) and draws with the Agg backend.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:  # installed (share/strand/plot beside it), on PYTHONPATH, or by share/setup.sh's .pth
    import strand
except ImportError:  # a source checkout's own build
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                    "build", "python"))
    import strand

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

def parser(doc, out_help="folder for the figures (default: RUN_DIR/figures)"):
    """An ArgumentParser whose --help prints the script's docstring, with --out DIR and --title."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", metavar="DIR", help=out_help)
    p.add_argument("--title", help="the name in the figures' titles (default: the run folder's name)")
    return p


def run_name(folder):
    """A run's name: its folder's base name, never a path."""
    return os.path.basename(os.path.normpath(os.path.abspath(folder)))


# What a run (or sweep) folder holds of its own: a figure never takes one of these names. A rerun
# of the run (runner, or Simulation(..., output=...)) removes the folder's figures/.
RUN_FILES = ("config.toml", "run.json", "diagnostics.csv", "snapshots.pvd", "run.h5", "checkpoint.bin",
             "sweep.csv", "sweep.json")


def out_dir(args, folder, figures=True):
    """args.out, else folder/figures (folder: a run or sweep folder), or folder itself for a script
    whose input is a file (figures=False: scan-dt JSON, a benchmark's CSV); created."""
    out = args.out or (os.path.join(folder, "figures") if figures else folder)
    os.makedirs(out, exist_ok=True)
    return out


def fail(script, message):
    """Bad input: one line naming the script, exit 2."""
    print(f"{script}: {message}", file=sys.stderr)
    sys.exit(2)


# ---- reading ---------------------------------------------------------------------------------

def load(script, folder):
    """The run in output folder `folder` (strand.load: run.h5, else the .vtp files), or exit 2
    naming the script and the run when it is not strand output."""
    try:
        return strand.load(folder)
    except ValueError as e:
        fail(script, str(e).replace(folder, run_name(folder)))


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
    """Writes the figure (tight layout unless it has a colour bar laid out already) and closes it;
    refuses a path that is one of a run folder's own files or its snapshots."""
    name = os.path.basename(path)
    if name in RUN_FILES or os.path.basename(os.path.dirname(os.path.abspath(path))) == "snapshots":
        fail(os.path.basename(sys.argv[0]), f"{path}: a run folder's own file, not a figure's place")
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    print(path)
    return path
