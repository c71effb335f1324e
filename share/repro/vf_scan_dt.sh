#!/bin/sh
# vortex_filament: Delta t_max (runner scan-dt, tolerance 1e-3 against a dt/8 reference, to
# t = 0.2) on the trefoil of share/configs/vf_trefoil.toml at N = 128, 256, 512 for the intrinsic
# formulation (cnlf) and the Cartesian RK4 reference; the numbers in plugins/vortex_filament/README.md.
#   sh share/repro/vf_scan_dt.sh [build] [outdir]
build=${1:-build}
out=${2:-runs/vf_scan_dt}
mkdir -p "$out"
for n in 128 256 512; do
  "$build/bin/runner" scan-dt -q -m vortex_filament -c share/configs/vf_trefoil.toml --set grid.N=$n \
    --set time.t_end=0.2 --json "$out/intrinsic_$n.json" | sed "s/^/intrinsic N = $n: /"
  "$build/bin/runner" scan-dt -q -m vortex_filament -c share/configs/vf_trefoil.toml --set grid.N=$n \
    --set time.t_end=0.2 --set model.formulation=cartesian-rk4 --set time.scheme=rk4 \
    --json "$out/cartesian_$n.json" | sed "s/^/cartesian-rk4 N = $n: /"
done
