#!/usr/bin/env bash
# Sets up (packages, build), runs the default demo into runs/default and plots it into
# runs/default/figures. The demo is a resolved run: doubling its N changes its diagnostics by
# less than 1e-6 (share/check_demo.py, a test, checks the two lines below).
set -euo pipefail
cd "$(dirname "$0")/.."
demo_model=area_preserving2d
demo_config=share/configs/fig07.toml
bash share/setup.sh
./"${STRAND_BUILD_DIR:-build}"/bin/runner -q --model "$demo_model" --config "$demo_config" --output runs/default \
  --overwrite "$@"
mkdir -p runs/default/figures
/usr/bin/python3 share/plot/plot2d.py runs/default --out runs/default/figures --prefix fig07 >/dev/null
echo "ran the paper's Fig. 7 ($demo_config: an ellipse becoming the circle of its area under" \
  "X_t = (kappa - <kappa>) n, N = 256, resolved); figures in runs/default/figures/, data in runs/default/"
