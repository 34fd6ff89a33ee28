#!/usr/bin/env bash
# Bounded libFuzzer runs of the parsers (docs/reliability.md, Fuzzing): builds the `fuzz` preset
# (clang, ASan + UBSan + libFuzzer, build-fuzz/) and runs each harness from its
# seed corpus for FUZZ_SECONDS (default 60) with -rss_limit_mb=2048 -timeout=10.
# Fails on any crash, sanitizer report, leak, out-of-memory or hang (libFuzzer
# exits non-zero and writes the input to build-fuzz/artifacts/).
#
#   scripts/ci-fuzz.sh                    60 s per harness
#   FUZZ_SECONDS=30 scripts/ci-fuzz.sh
#
# The seed corpora (fuzz/corpus/<harness>) stay read-only: new inputs found by a run
# go to build-fuzz/corpus-work/<harness> (copy interesting ones into the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${FUZZ_BUILD:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-60}
JOBS=${JOBS:-$(nproc)}
declare -A CORPUS=([fuzz_case_parser]=fuzz/corpus/case [fuzz_calibration_parser]=fuzz/corpus/calibration)
HARNESSES=(fuzz_case_parser fuzz_calibration_parser)
start=$(date +%s)

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake --preset fuzz -B "$BUILD" > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
fi
cmake --build "$BUILD" -j "$JOBS" --target "${HARNESSES[@]}"
built=$(date +%s)

mkdir -p "$BUILD/artifacts"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# The harnesses are single-threaded: up to JOBS of them run side by side (the same fuzzing time
# each, in less wall time); their results are reported in order.
fuzz_one() {  # fuzz_one HARNESS: libFuzzer's exit status goes to $BUILD/HARNESS.rc
  local h=$1 work="$BUILD/corpus-work/$1" rc=0
  mkdir -p "$work"
  "$BUILD/fuzz/$h" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$h-" "$work" "${CORPUS[$h]}" > "$BUILD/$h.log" 2>&1 || rc=$?
  echo "$rc" > "$BUILD/$h.rc"
}
running=0
for h in "${HARNESSES[@]}"; do
  echo "[fuzz] $h: ${SECONDS_EACH} s from ${CORPUS[$h]} ($(ls "${CORPUS[$h]}" | wc -l) seeds)"
  rm -f "$BUILD/$h.rc"
  fuzz_one "$h" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n || true; running=$((running - 1)); fi
done
wait
status=0
summary=""
for h in "${HARNESSES[@]}"; do
  log="$BUILD/$h.log"
  if [ "$(cat "$BUILD/$h.rc" 2>/dev/null || echo 1)" = 0 ]; then
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*' || echo '?')
    echo "[fuzz] $h: ok, $execs executions, coverage $cov edges"
    summary+=" $h=$execs"
  else
    echo "[fuzz] $h: FAILED (log $log)"
    grep -n -A 30 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|deadly signal|Test unit written' "$log" | head -n 80 || tail -n 60 "$log"
    status=1
  fi
done
end=$(date +%s)
echo "[fuzz] executions:${summary:- none}; build $((built - start)) s, fuzzing $((end - built)) s"
exit $status
