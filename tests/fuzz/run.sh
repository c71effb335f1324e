#!/usr/bin/env bash
# Runs every libFuzzer target of a STRAND_FUZZ build, one after the other, one job each (the
# machine's cores are shared), on its committed seed corpus (tests/fuzz/corpus/<target>, plus
# the repository's own TOML files for config). New inputs go to a scratch folder, never into
# the repository. Stops at the first finding (exit 1; libFuzzer saves the input as crash-*,
# leak-*, timeout-* in the scratch folder).
#
#   bash tests/fuzz/run.sh BUILD_DIR --seconds 15         # CI: each target for 15 s
#   bash tests/fuzz/run.sh BUILD_DIR --runs 1000000 --record tests/fuzz/CAMPAIGN.md
#                                                       # the recorded campaign
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="$(cd "$1" && pwd)"
shift
limit=() record=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --record) record="$2"; shift 2 ;;
    *) echo "usage: $0 BUILD_DIR (--seconds S | --runs N) [--record FILE.md]" >&2; exit 2 ;;
  esac
done
[ ${#limit[@]} -gt 0 ] || { echo "$0: give --seconds or --runs" >&2; exit 2; }
# The commit the campaign starts from (HEAD may move while it runs).
commit="$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo '?')"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
rows=""
for target in config formula set checkpoint plugin; do
  seeds=("$here/corpus/$target")
  [ "$target" = config ] && seeds+=("$repo/share/configs" "$repo/tests/bad_inputs")
  mkdir -p "$scratch/$target"
  log="$scratch/$target.log"
  start=$(date +%s)
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a 2 GB allocation is a finding.
  if ! (cd "$scratch/$target" && "$build/bin/fuzz_$target" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$scratch/$target" "${seeds[@]}") >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    cp -r "$scratch/$target" "$repo/fuzz-finding-$target"
    echo "fuzz_$target: FINDING (inputs copied to fuzz-finding-$target/)" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  units=$(sed -n 's/^stat::new_units_added: *//p' "$log")
  seconds=$(($(date +%s) - start))
  echo "fuzz_$target: $runs executions in $seconds s, no finding"
  rows+="| fuzz_$target | $runs | $seconds | $units | none |"$'\n'
done
if [ -n "$record" ]; then
  {
    echo "# Fuzz campaign"
    echo
    echo "Written by \`bash tests/fuzz/run.sh BUILD_DIR ${limit[*]} --record $record\` (do not edit by hand)"
    echo "at commit $commit on $(date -u +%Y-%m-%d),"
    echo "$(clang++ --version | head -n 1),"
    echo "-fsanitize=fuzzer,address,undefined with every UBSan report fatal, one job per target, in turn."
    echo
    echo "| target | executions | seconds | new corpus units | findings |"
    echo "|---|---|---|---|---|"
    printf '%s' "$rows"
  } >"$record"
  echo "wrote $record"
fi
