"""What the examples share: where their figures go (--output, default runs/examples)."""
import argparse
from pathlib import Path


def output_dir(description):
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--output", default="runs/examples", help="folder for the figures")
    out = Path(parser.parse_args().output)
    out.mkdir(parents=True, exist_ok=True)
    return out
