#!/usr/bin/env pvbatch
"""The rod of a kirchhoff run folder rendered by ParaView, off-screen: its snapshots.pvd read by
ParaView's own reader, a Tube of the rod's radius (half of [contact] diameter grid spacings,
L/N each; 3 when the run has no contact) coloured by the twist density omega, and a thin dark
stripe along the material normal N1 (the ribbon that shows the twist), at a few chosen times.

    xvfb-run -a pvbatch share/plot/paraview_rod.py RUN_DIR [--times 0,1.6,4,12] [--out DIR] [--label TEXT]
        # writes DIR/rod_paraview_<i>.png, one per time (nearest snapshot), and
        # DIR/rod_paraview.txt naming each file's time; DIR defaults to RUN_DIR/figures

Without --times: the first and last snapshots and two between. Exit 2 with one line when the
folder has no snapshots.pvd or no N1 point data (not a kirchhoff run).
"""
import argparse
import csv
import os
import sys
import tomllib


def fail(message):
    print(f"paraview_rod: {message}", file=sys.stderr)
    sys.exit(2)


def rod_radius(run):
    """Half the rod's diameter: [contact] diameter (grid spacings; 6 by default) times L / N."""
    with open(os.path.join(run, "config.toml"), "rb") as f:
        config = tomllib.load(f)
    diameter = config.get("contact", {}).get("diameter", 6.0)
    with open(os.path.join(run, "diagnostics.csv"), newline="") as f:
        first = next(csv.DictReader(row for row in f if not row.startswith("#")))
    return 0.5 * diameter * float(first["L"]) / config["grid"]["N"]


def chosen(times, wanted):
    """The snapshot times nearest to each wanted time (default: first, last and two between)."""
    if not wanted:
        picks = [times[round(i * (len(times) - 1) / 3)] for i in range(4)]
    else:
        picks = [min(times, key=lambda t: abs(t - w)) for w in wanted]
    return list(dict.fromkeys(picks))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--times", help="comma-separated times (the nearest snapshot of each)")
    ap.add_argument("--out", help="folder for the PNGs (default RUN/figures)")
    ap.add_argument("--label", help="the text before each panel's t (default: the run folder's name)")
    args = ap.parse_args(argv)
    pvd = os.path.join(args.run, "snapshots.pvd")
    if not os.path.exists(pvd):
        fail(f"{args.run}: no snapshots.pvd (a run with output.format = \"vtp\" or \"both\")")
    out = args.out or os.path.join(args.run, "figures")
    os.makedirs(out, exist_ok=True)
    radius = rod_radius(args.run)

    from paraview import simple as pv  # pvbatch's module; imported late so --help works anywhere

    reader = pv.PVDReader(FileName=pvd)
    times = list(reader.TimestepValues) if len(reader.TimestepValues) else [0.0]
    if "N1" not in reader.PointData.keys():
        fail(f"{args.run}: the snapshots have no N1 point data (not a kirchhoff run)")
    tube = pv.Tube(Input=reader, Radius=radius, NumberofSides=24, Capping=0)
    offset = pv.Calculator(Input=reader, ResultArrayName="stripe", Function=f"coords + {0.9 * radius:.17g}*N1",
                           CoordinateResults=1)
    stripe = pv.Tube(Input=offset, Radius=0.2 * radius, NumberofSides=8, Capping=0)

    view = pv.CreateRenderView()
    view.ViewSize = [900, 700]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    rod = pv.Show(tube, view)
    pv.ColorBy(rod, ("POINTS", "omega"))
    rod.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(pv.GetColorTransferFunction("omega"), view)
    bar.Title = "twist density omega"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.RangeLabelFormat = "%-#.4g"
    ribbon = pv.Show(stripe, view)
    ribbon.ColorArrayName = ["POINTS", ""]
    ribbon.AmbientColor = ribbon.DiffuseColor = [0.15, 0.15, 0.15]
    label = pv.Text(Text="")
    shown = pv.Show(label, view)
    shown.Color = [0.0, 0.0, 0.0]
    shown.WindowLocation = "Upper Left Corner"

    name = args.label or os.path.basename(os.path.normpath(args.run))
    wanted = [float(t) for t in args.times.split(",")] if args.times else []
    listing = []
    for i, t in enumerate(chosen(times, wanted)):
        view.ViewTime = t
        label.Text = f"{name}, t = {t:g}"
        tube.UpdatePipeline(t)
        rod.RescaleTransferFunctionToDataRange(False, True)
        view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, -1, 0.8], [0, 0, 0], [0, 0, 1]
        view.ResetCamera()  # looking down at 40 degrees: the writhe shows as well as the stripe's turns
        path = os.path.join(out, f"rod_paraview_{i}.png")
        pv.SaveScreenshot(path, view, ImageResolution=[900, 700])
        listing.append(f"{os.path.basename(path)} t = {t:.17g}")
    with open(os.path.join(out, "rod_paraview.txt"), "w") as f:
        f.write("\n".join(listing) + "\n")
    print(f"{len(listing)} renderings of {len(times)} snapshots in {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
