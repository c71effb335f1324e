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
# The installed plot scripts import the installed package: plot3d.py of a run written from Python
# (Simulation(..., output=...)) draws into the run's figures/; no test script is installed.
prefix="$scratch/prefix"
if find "$prefix" -name 'test_*.py' | grep -q .; then
  echo "error: the install ships test scripts: $(find "$prefix" -name 'test_*.py')" >&2
  exit 1
fi
env -u STRAND_PLUGIN_PATH PYTHONPATH="$prefix/$module_dir" MPLBACKEND=Agg "$python" - "$scratch/run" <<'PY'
import sys
import strand
sim = strand.Simulation("curvature3d", set={"time.t_end": 0.004, "output.every": 0.002, "grid.N": 32,
                                             "time.dt": 0.0005}, output=sys.argv[1])
sim.run()
run = strand.load(sys.argv[1])
assert run.source == "vtp" and len(run.snapshots) == 3, run
PY
env -u STRAND_PLUGIN_PATH PYTHONPATH="$prefix/$module_dir" "$python" "$prefix/share/strand/plot/plot3d.py" "$scratch/run" >/dev/null
for f in curves3d.png kappa.png; do
  [ -s "$scratch/run/figures/$f" ] || { echo "error: the installed plot3d.py wrote no figures/$f" >&2; exit 1; }
done
echo "ok: the installed package, loader and plot3d.py work from the prefix"
