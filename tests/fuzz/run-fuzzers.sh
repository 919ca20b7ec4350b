#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60), one after the other, and prints the
# execution count of each. Build first: cmake --preset fuzz && cmake --build --preset fuzz
# New corpus entries go to build/fuzz/corpus/<target>; crashes and timeouts to
# build/fuzz/artifacts/. A target that fails is reported and the others still run; the exit
# status is then 1.
set -euo pipefail
seconds=${1:-60}
top=$(cd "$(dirname "$0")/../.." && pwd)
bin=$top/build/fuzz/tests/fuzz
mkdir -p "$top/build/fuzz/artifacts"
status=0
for exe in "$bin"/fuzz_*; do
  t=$(basename "$exe"); t=${t#fuzz_}
  work=$top/build/fuzz/corpus/$t
  mkdir -p "$work"
  log=$top/build/fuzz/$t.log
  "$exe" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$top/build/fuzz/artifacts/$t-" "$work" "$top/tests/fuzz/corpus/$t" > "$log" 2>&1 || {
    echo "$t: FAILED (see $log)"; tail -30 "$log"; status=1; continue; }
  printf '%-14s %s\n' "$t" "$(grep -E 'stat::number_of_executed_units' "$log" | awk '{print $2}') executions"
done
exit $status
