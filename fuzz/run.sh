#!/usr/bin/env bash
# `make fuzz`: every fuzz target of BUILD (configured with AERIE_LIBFUZZER) under libFuzzer with
# ASan and UBSan for SECONDS each, JOBS at a time (TARGETS: the names to run, default every one). Each starts from its corpus in the repo
# (fuzz/corpus/NAME) and keeps what it finds new in BUILD/fuzz/corpus/NAME (merge it into the repo's
# corpus with `NAME_fuzz -merge=1 fuzz/corpus/NAME BUILD/fuzz/corpus/NAME`); crashes, leaks and
# time-outs go to BUILD/fuzz/artifacts/. Prints one row per target: executions, executions per
# second, corpus size, peak memory, result. Exits non-zero when any target failed.
set -euo pipefail
BUILD=${1:?usage: run.sh BUILD SECONDS [JOBS [TARGETS]]}
SECONDS_EACH=${2:?usage: run.sh BUILD SECONDS [JOBS [TARGETS]]}
JOBS=${3:-1}
TARGETS=${4:-}
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=$BUILD/fuzz
mkdir -p "$OUT/corpus" "$OUT/artifacts" "$OUT/logs"

run_one() {
  local name=$1 bin=$BUILD/bin/${1}_fuzz
  mkdir -p "$OUT/corpus/$name"
  local rc=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" -max_total_time="$SECONDS_EACH" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$OUT/artifacts/$name-" "$OUT/corpus/$name" "$HERE/corpus/$name" \
    >"$OUT/logs/$name.log" 2>&1 || rc=$?
  stat() { grep -m1 "^stat::$1:" "$OUT/logs/$name.log" | awk '{print $2}'; }
  printf '%-14s %12s %10s %8s %8s  %s\n' "$name" "$(stat number_of_executed_units)" \
    "$(stat average_exec_per_sec)" "$(find "$OUT/corpus/$name" -type f | wc -l)" \
    "$(stat peak_rss_mb)" "$([ $rc -eq 0 ] && echo clean || echo "FAILED (rc $rc, $OUT/logs/$name.log)")"
  return $rc
}
export -f run_one
export BUILD SECONDS_EACH OUT HERE

printf '%-14s %12s %10s %8s %8s  %s\n' target executions "exec/s" corpus "rss MB" result
targets=${TARGETS:-$(cd "$HERE/corpus" && ls)}
status=0
printf '%s\n' $targets | xargs -P "$JOBS" -I{} bash -c 'run_one {}' || status=$?
exit $status
