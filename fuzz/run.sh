#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ on its committed seed corpus (docs/reliability.md).
#   fuzz/run.sh BUILD_DIR [libFuzzer options]      e.g.  fuzz/run.sh build-asan -max_total_time=5
#                                                         fuzz/run.sh build-asan -runs=1000000
# BUILD_DIR was configured with -DHCA_FUZZ=ON (clang). New inputs go to a scratch corpus (the
# committed one is only read); a crash, a hang (-timeout), an out-of-memory input (-rss_limit_mb)
# or a sanitizer report is saved as BUILD_DIR/fuzz/findings/<harness>-crash-... and ends the script
# with a non-zero status. Set HCA_FUZZ_ONLY=name to run one harness.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: fuzz/run.sh BUILD_DIR [libFuzzer options]}
shift
findings="$build/fuzz/findings"
mkdir -p "$findings"
status=0
for h in scene_fuzz study_fuzz expr_fuzz fit_csv_fuzz; do
  [ -n "${HCA_FUZZ_ONLY:-}" ] && [ "$HCA_FUZZ_ONLY" != "$h" ] && continue
  bin="$build/fuzz/$h"
  [ -x "$bin" ] || { echo "fuzz/run.sh: $bin not built (cmake --build $build --target fuzzers)" >&2; exit 2; }
  scratch="$build/fuzz/corpus-$h"
  mkdir -p "$scratch"
  log="$build/fuzz/$h.log"
  start=$(date +%s.%N)
  if ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
     "$bin" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
       -artifact_prefix="$findings/$h-" "$@" "$scratch" "fuzz/corpus/$h" > "$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log and $findings/)"
    status=1
  fi
  end=$(date +%s.%N)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 || true)
  printf '%-13s %s: %s executions, %s exec/s, %s, %.1f s\n' "$h" "$result" "${runs:-?}" "${speed:-?}" \
    "${cov:-cov ?}" "$(awk -v a="$start" -v b="$end" 'BEGIN{print b-a}')"
done
exit $status
