#!/usr/bin/env bash
# Sets up (packages, build), runs the default experiment (fig01 of the paper, curvature2d)
# into runs/default and plots it into runs/default/figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash share/setup.sh
./"${STRAND_BUILD_DIR:-build}"/bin/runner --model curvature2d --output runs/default --overwrite "$@"
if [ -f share/plot/plot2d.py ]; then
  mkdir -p runs/default/figures
  /usr/bin/python3 share/plot/plot2d.py runs/default --out runs/default/figures --prefix fig01 && echo "figures: runs/default/figures/"
fi
echo "output: runs/default (diagnostics.csv, snapshots/, snapshots.pvd for ParaView)"
