#!/usr/bin/env bash
# Installs strand from the build tree into a scratch prefix and imports the installed module
# (from outside the build tree, without STRAND_PLUGIN_PATH): it must come from the prefix, find
# the installed plugins beside the installed kernel, and run one.
#   check_install.sh <build dir> <module folder relative to the prefix> <python3>
set -euo pipefail
build="$1" module_dir="$2" python="$3"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cd /
env -u STRAND_PLUGIN_PATH PYTHONPATH="$scratch/prefix/$module_dir" "$python" - "$scratch/prefix" <<'PY'
import sys
import strand
prefix = sys.argv[1]
assert strand.__file__.startswith(prefix), strand.__file__
print(strand.__file__, strand.models())
assert "curvature2d" in strand.models()
sim = strand.Simulation("curvature2d", set={"time.t_end": 0.001})
sim.run()
assert sim.t > 0
PY
