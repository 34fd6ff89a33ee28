#!/usr/bin/env bash
# ASan + UBSan (-fno-sanitize-recover=all) over the unit tests: builds the `asan`
# preset (build-asan/) and runs the test executables of the chosen areas; fails on
# any failing test and on any sanitizer report from any process (the tests spawn
# granrt itself: every process writes its reports to build-asan/sanitizer-logs/).
#
#   scripts/ci-sanitize.sh                 areas: common cli dem
#   SANITIZE_AREAS="common cli" scripts/ci-sanitize.sh
#   SANITIZE_AREAS="common cli dem continuum reliability" scripts/ci-sanitize.sh   (full)
#
# Leaks: OpenMPI, PMIx, hwloc and libevent keep allocations past exit (MPI_Init is
# reached through PETSc by granrt continuum/map and by the continuum tests). Known
# libraries are suppressed for LeakSanitizer (build-asan/lsan.supp, written below),
# but MPI's MCA components are dlclose()d at MPI_Finalize, so their leak stacks are
# "<unknown module>" and cannot be matched by name. Areas whose processes run
# MPI_Init (LEAKS_OFF_AREAS, default: continuum calibration reliability) therefore run
# with detect_leaks=0 (ASan and UBSan stay on); common, cli and dem run with leak
# checking on, and any leak there fails. SANITIZE_NO_LEAKS=1 switches it off everywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${SANITIZE_BUILD:-build-asan}
AREAS=${SANITIZE_AREAS:-common cli dem}
LEAKS_OFF_AREAS=${LEAKS_OFF_AREAS:-continuum calibration reliability}
JOBS=${JOBS:-$(nproc)}
export OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
start=$(date +%s)

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake --preset asan -B "$BUILD" > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
fi
# Long physics runs that exercise no code the shorter tests of their area do not (the chute
# ensembles: thick pile ~100 CPU-s in Release, thin pile ~40 CPU-s in Release and 293 CPU-s under
# ASan, through the preparation and flow that dem_test_determinism runs under ASan; the LAMMPS seed
# ensembles: ~110 CPU-s, the engine and the export that dem_test_lammps_crosscheck runs under ASan
# too) are left to the Release ctest.
SKIP="${SANITIZE_SKIP:-dem_test_chute_bagnold dem_test_chute_flow dem_test_lammps_ensemble}"
targets=(granrt)
for area in $AREAS; do
  for src in tests/"$area"/test_*.cpp; do
    [ -e "$src" ] || continue
    t="${area}_$(basename "$src" .cpp)"
    case " $SKIP " in *" $t "*) echo "[sanitize] skipping $t (SANITIZE_SKIP)"; continue ;; esac
    targets+=("$t")
  done
done
echo "[sanitize] building ${#targets[@]} targets in $BUILD (areas: $AREAS)"
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}"
built=$(date +%s)

LOGS="$PWD/$BUILD/sanitizer-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
cat > "$BUILD/lsan.supp" <<'SUPP'
# Allocations that MPI and its runtime keep until exit (not granrt's).
leak:libmpi.so
leak:libopen-pal.so
leak:libopen-rte.so
leak:libpmix.so
leak:libhwloc.so
leak:libevent
leak:mca_
leak:libpetsc
leak:libhdf5_openmpi
leak:libgomp.so
SUPP
detect_leaks=1
[ "${SANITIZE_NO_LEAKS:-0}" = 1 ] && detect_leaks=0
# max_allocation_size_mb: the reliability tests lift their RLIMIT_AS cap under ASan (its shadow
# memory needs the address space), so a runaway allocation is stopped here instead (a report, i.e. a failure).
asan_common="max_allocation_size_mb=8192:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:log_path=$LOGS/asan"
export LSAN_OPTIONS="suppressions=$PWD/$BUILD/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$LOGS/ubsan"
# The reliability tests cap the child's address space; ASan's shadow memory needs it uncapped.
export GRANRT_TEST_AS_LIMIT_GB=0

# The executables run JOBS at a time (each is single-threaded); results are reported in order.
run_one() {  # run_one TARGET LEAKS: its exit status goes to $LOGS/TARGET.rc
  local t=$1 leaks=$2
  local rc=0 t0=$SECONDS
  ( export ASAN_OPTIONS="detect_leaks=$leaks:$asan_common"
    cd "$BUILD" && "$PWD/tests/$t" --gtest_brief=1 > "$LOGS/$t.out" 2>&1 ) || rc=$?
  echo "$((SECONDS - t0))" > "$LOGS/$t.seconds"
  echo "$rc" > "$LOGS/$t.rc"
}
failed=()
n=0
declare -A leaks_of
for t in "${targets[@]:1}"; do
  n=$((n + 1))
  leaks=$detect_leaks
  for a in $LEAKS_OFF_AREAS; do [ "${t%%_test_*}" = "$a" ] && leaks=0; done
  leaks_of[$t]=$leaks
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  run_one "$t" "$leaks" &
done
wait
for t in "${targets[@]:1}"; do
  if [ "$(cat "$LOGS/$t.rc" 2>/dev/null)" = 0 ]; then
    echo "[sanitize] $t: ok (detect_leaks=${leaks_of[$t]}, $(cat "$LOGS/$t.seconds" 2>/dev/null || echo '?') s)"
  else
    echo "[sanitize] $t: FAILED (log $LOGS/$t.out)"
    tail -n 40 "$LOGS/$t.out" || true
    failed+=("$t")
  fi
done
reports=$(find "$LOGS" -name 'asan.*' -o -name 'ubsan.*' | sort)
if [ -n "$reports" ]; then
  echo "[sanitize] sanitizer reports:"
  for r in $reports; do echo "== $r"; head -n 60 "$r"; done
fi
end=$(date +%s)
echo "[sanitize] $n test executables, ${#failed[@]} failed, $(echo "$reports" | grep -c . || true) report file(s);" \
     "build $((built - start)) s, tests $((end - built)) s"
[ ${#failed[@]} -eq 0 ] && [ -z "$reports" ]
