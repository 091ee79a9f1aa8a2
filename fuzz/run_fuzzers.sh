#!/usr/bin/env bash
# Runs libFuzzer targets one after the other.
#   run_fuzzers.sh BIN_DIR RUNS SECONDS [TARGET...]
# RUNS executions or SECONDS seconds per target, whichever ends first (0 = no
# limit). Each target keeps its growing corpus in BIN_DIR/corpus/TARGET
# (seeded from fuzz/seeds/TARGET) and writes crash inputs to
# BIN_DIR/artifacts/; the script exits 1 when any target found one.
# FUZZ_FLAGS adds libFuzzer flags (e.g. "-entropic=0" for throughput on long
# runs); ASAN_OPTIONS from the environment reaches the targets unchanged.
set -uo pipefail
bin=$1 runs=$2 seconds=$3
shift 3
here="$(cd "$(dirname "$0")" && pwd)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_oxts fuzz_kitti_timestamps fuzz_kitti_calib fuzz_euroc_csv fuzz_euroc_yaml
           fuzz_config fuzz_kitti_poses fuzz_tum_poses)
fi
[ "$runs" = 0 ] && runs=-1  # libFuzzer: -1 = no limit
mkdir -p "$bin/artifacts"
failed=()
for t in "${targets[@]}"; do
  corpus="$bin/corpus/$t"
  mkdir -p "$corpus"
  log="$bin/$t.log"
  echo "fuzz: $t (runs $runs, seconds $seconds) -> $log"
  # -timeout is generous: on a loaded machine a slow unit is more often starvation than a hang.
  "$bin/$t" -runs="$runs" -max_total_time="$seconds" -max_len=4096 -timeout=60 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$bin/artifacts/$t-" ${FUZZ_FLAGS:-} "$corpus" "$here/seeds/$t" > "$log" 2>&1
  status=$?
  grep -E "^stat::number_of_executed_units|^Done [0-9]+ runs" "$log" | sed "s/^/  /"
  if [ $status -ne 0 ]; then
    failed+=("$t")
    grep -E "ERROR|SUMMARY|contract|Test unit written" "$log" | head -5 | sed "s/^/  /"
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]} (inputs in $bin/artifacts/)" >&2
  exit 1
fi
echo "fuzz: no findings"
