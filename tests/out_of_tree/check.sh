#!/usr/bin/env bash
# Installs strand from the build tree into a scratch prefix and does what the plugin tutorial (share/docs/plugins.md)
# tells an author to do with an example of share/examples/plugins (power_flow,
# binormal_flow): configure and build it against the install (find_package(strand)), run its
# doctest suite, run it with the installed runner (STRAND_PLUGIN_PATH) at N = 64 and 256 with
# dt = 1e-3, compare the runs with the example's exact solution, and check that scan-dt's dt_max
# does not depend on N (64, 128, 256 within 20 %: the stiffness is removed), on the example's
# default experiment or on the config given as the third argument.
set -euo pipefail
build="$1"
example="$2"
scan_config="${3:-}"
model="$(basename "$example")"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$example" -B "$scratch/build" -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/build" -j2 >/dev/null
ctest --test-dir "$scratch/build" --output-on-failure
export STRAND_PLUGIN_PATH="$scratch/build/lib/strand/plugins"
runner="$scratch/prefix/bin/runner"
for n in 64 256; do
  "$runner" -q --model "$model" --set grid.N=$n --set time.dt=1e-3 --output "$scratch/run$n"
done
for n in 64 128 256; do
  "$runner" scan-dt -q --model "$model" ${scan_config:+--config "$scan_config"} --set grid.N=$n --json "$scratch/scan$n.json" >/dev/null
done
/usr/bin/python3 - "$scratch" "$model" <<'PY'
import csv, json, math, sys
d, model = sys.argv[1], sys.argv[2]
ok = True
for n in (64, 256):
    last = list(csv.DictReader(open(f"{d}/run{n}/diagnostics.csv")))[-1]
    if model == "power_flow":  # R^4 = 1 - 4t: L(0.2) = 2 pi 0.2^(1/4)
        exact = {"L": 2 * math.pi * 0.2 ** 0.25}
        tol = 1e-6  # SBDF4 at dt = 1e-3: 1.8e-7
    elif model == "binormal_flow":  # the helix R = 1, h = 0.5 moves rigidly: L = 2 pi s, kappa = R / s^2, s^2 = 1.25
        exact = {"L": 2 * math.pi * math.sqrt(1.25), "kappa_max": 1 / 1.25}
        tol = 1e-10
    else:
        sys.exit(f"check.sh: no exact solution known for {model}")
    for name, value in exact.items():
        got = float(last[name])
        print(f"N = {n}, dt = 1e-3: {name}(t_end) = {got:.12g}, exact {value:.12g}")
        ok &= abs(got - value) < tol * value
dt = {n: json.load(open(f"{d}/scan{n}.json"))["dt_max"] for n in (64, 128, 256)}
print("scan-dt dt_max:", ", ".join(f"N = {n}: {v:.4g}" for n, v in dt.items()))
ok &= max(dt.values()) <= 1.2 * min(dt.values())
sys.exit(0 if ok else 1)
PY
