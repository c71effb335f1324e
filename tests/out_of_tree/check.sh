#!/usr/bin/env bash
# Installs strand from the build tree into a scratch prefix, builds the plugin in this folder
# against it, and runs it with the installed runner through STRAND_PLUGIN_PATH.
set -euo pipefail
build="$1"
here="$(cd "$(dirname "$0")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$here" -B "$scratch/build" -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/build" >/dev/null
STRAND_PLUGIN_PATH="$scratch/build/lib/strand/plugins" "$scratch/prefix/bin/runner" -q --model cubic_flow \
  --output "$scratch/run"
# r^4 = 1 - 4t: L(0.1) = 2 pi (0.6)^(1/4).
/usr/bin/python3 - "$scratch/run/diagnostics.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
L = float(rows[-1]["L"])
exact = 2 * math.pi * 0.6 ** 0.25
print(f"L(0.1) = {L:.12g}, exact {exact:.12g}")
sys.exit(0 if abs(L - exact) < 1e-6 * exact else 1)
PY
