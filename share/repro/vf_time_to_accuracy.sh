#!/bin/sh
# vortex_filament: wall time to t = 0.2 on the trefoil (share/configs/vf_trefoil.toml) at each
# formulation's scan-dt Delta t_max (share/repro/vf_scan_dt.sh: both reach the 1e-3 accuracy
# there), and the right-hand-side evaluations; plugins/vortex_filament/README.md quotes them.
#   sh share/repro/vf_time_to_accuracy.sh [build] [outdir]
build=${1:-build}
out=${2:-runs/vf_time_to_accuracy}
mkdir -p "$out"
run() {  # name N dt sets...
  name=$1 n=$2 dt=$3; shift 3
  rm -rf "$out/$name"
  OMP_NUM_THREADS=1 "$build/bin/runner" -q -m vortex_filament -c share/configs/vf_trefoil.toml --set grid.N=$n \
    --set time.dt=$dt --set time.t_end=0.2 "$@" -o "$out/$name"
  /usr/bin/python3 -c "import json; d = json.load(open('$out/$name/run.json')); print('$name', d['status'], 'rhs', d['rhs_evaluations'], 'wall', round(d['wall_seconds'], 2))"
}
run intrinsic_256 256 0.00161
run cartesian_256 256 0.00113 --set model.formulation=cartesian-rk4 --set time.scheme=rk4
run intrinsic_512 512 0.00161
run cartesian_512 512 0.000382 --set model.formulation=cartesian-rk4 --set time.scheme=rk4
