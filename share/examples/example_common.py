"""What the examples share: where each one's run and figures go. With --output OUT (default
runs/examples) the example's run folder is OUT/<example>/ (written by Simulation(output=...),
the runner's files) and its figures are in OUT/<example>/figures/, emptied by each rerun."""
import argparse
import shutil
from pathlib import Path


def run_folder(script, description):
    """OUT/<example>/ from the command line's --output OUT."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--output", default="runs/examples",
                        help="folder of the examples' runs (this one's: OUTPUT/<example>/, figures in its figures/)")
    return Path(parser.parse_args().output) / Path(script).stem


def save_figure(fig, run):
    """fig as run/figures/<example>.png, in a figures/ emptied first (an earlier run's figures go);
    returns the file's path."""
    figures = run / "figures"
    shutil.rmtree(figures, ignore_errors=True)
    figures.mkdir(parents=True)
    figure = figures / f"{run.name}.png"
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    return figure
