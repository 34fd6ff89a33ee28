#!/usr/bin/env bash
# DEM performance benchmark (docs/performance-dem.md): granrt vs LAMMPS on the same particles.
#
#   bench/dem.sh            # from the repository root; builds bench_dem_engine if needed
#   bench/dem.sh --scan     # also scan LAMMPS neighbour settings (skin x bin/multi, np 2, once)
#
# Case: homogeneous, H = 20 d, W = 40 d, L = 10 d, R_d = 2, R_rho = 1.5, theta = 23 deg,
# paper contacts (t_c = 1e-4 s, dt = 2e-6 s). bench_dem_engine prepares the bed, spins the
# flow up (0.02 s), exports that state as a LAMMPS deck (no dumps) and times granrt on 1
# and 2 OpenMP threads; this script then runs the same deck with `mpirun -np 1` and
# `-np 2 lmp`. Figure: flowing-particle-steps per second (moving particles x steps / loop
# time; LAMMPS: its "Loop time"), median of REPEATS runs (default 3). The timed runs of
# both engines start from the exported data file (so from identical particles, springs
# at zero) and are interleaved (granrt 1 and 2 threads, LAMMPS np 1 and 2, repeated), so
# that a drifting machine load biases neither engine. Per-CPU-second figures (process CPU
# time) are printed as well: on a shared machine they are the load-independent comparison.
# Environment: BUILD (build dir, default build), REPEATS, GRANRT_STEPS (default 5000),
# LAMMPS_STEPS (default 2000), KEEP=1 keeps the work directory.
# The LAST line is ratio_2cores=<granrt 2 threads over LAMMPS np 2, particle-steps/s>.
set -euo pipefail

scan=0
[[ "${1:-}" == "--scan" ]] && scan=1
[[ -d dem && -d bench && -f CMakeLists.txt ]] || { echo "bench/dem.sh: run from the repository root" >&2; exit 2; }
command -v lmp >/dev/null || { echo "bench/dem.sh: lmp (LAMMPS) not on PATH" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "bench/dem.sh: mpirun not on PATH" >&2; exit 2; }

BUILD=${BUILD:-build}
REPEATS=${REPEATS:-3}
GRANRT_STEPS=${GRANRT_STEPS:-5000}
LAMMPS_STEPS=${LAMMPS_STEPS:-2000}
# OpenMP waiting: the library default (what `granrt dem` runs with; libgomp spins a while,
# then sleeps), unless OMP_WAIT_POLICY is set: PASSIVE (sleep at once) suits a loaded
# machine, ACTIVE (spin) an idle one.
omp_policy=${OMP_WAIT_POLICY:-default}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

if [[ ! -f "$BUILD/CMakeCache.txt" ]]; then
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$BUILD" -j2 --target bench_dem_engine >/dev/null
BENCH="$BUILD/bench/bench_dem_engine"

work=$(mktemp -d "${TMPDIR:-/tmp}/granrt-bench-dem.XXXXXX")
[[ "${KEEP:-0}" == 1 ]] || trap 'rm -rf "$work"' EXIT
deck="$work/deck"

echo "# machine: $(nproc) cores; load before: $(uptime | sed 's/.*load average: //'); OMP_WAIT_POLICY=$omp_policy"
"$BENCH" --repeats 0 --export "$deck" --lammps-steps "$LAMMPS_STEPS" | tee "$work/prep.txt"
moving=$(sed -n 's/^export moving=\([0-9]*\).*/\1/p' "$work/prep.txt")

# One LAMMPS run: prints "<particle-steps/s> <loop> <pair> <neigh> <comm> <modify> <output> <other> <cpu>"
# (seconds; cpu = loop x "% CPU use" x np, the CPU time LAMMPS got, busy-waiting included).
lammps_run() {  # np log
  (cd "$deck" && OMP_NUM_THREADS=1 mpirun -np "$1" --bind-to none --mca mpi_yield_when_idle 1 lmp -in in.granrt -log "$2" -screen none)
  awk -v n="$moving" '
    /^Loop time of/ { t = $4; steps = $9; np = $6 }
    /% CPU use/ { pct = $1; sub("%", "", pct) }
    /^(Pair|Neigh|Comm|Modify|Output|Other) +\|/ { split($0, f, "|"); a[$1] = f[3] + 0 }
    END { if (t <= 0) exit 1; printf "%.4e %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f\n", steps * n / t, t,
          a["Pair"], a["Neigh"], a["Comm"], a["Modify"], a["Output"], a["Other"], t * pct / 100 * np }' "$deck/$2"
}

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

if [[ $scan == 1 ]]; then
  echo "# LAMMPS neighbour scan (one run each, $LAMMPS_STEPS steps): particle-steps/s (wall) and per CPU-second"
  cp "$deck/in.granrt" "$work/in.granrt.orig"
  for np in 1 2; do
    for style in bin multi; do
      for skin_d in 0.05 0.1 0.2 0.3 0.5; do
        skin=$(awk -v s="$skin_d" 'BEGIN { printf "%.17g", s * 6e-3 }')
        sed "s/^neighbor .*/neighbor $skin $style/" "$work/in.granrt.orig" >"$deck/in.granrt"
        lammps_run "$np" "log.scan.$np.$style.$skin_d" | awk -v np="$np" -v st="$style" -v sk="$skin_d" -v n="$moving" \
          -v steps="$LAMMPS_STEPS" '{ printf "scan np=%s skin_d=%-5s %-5s wall_rate=%.4e cpu_rate=%.4e pair=%.3f neigh=%.3f\n", np, sk, st, $1, steps * n / $9, $3, $4 }'
      done
    done
  done
  cp "$work/in.granrt.orig" "$deck/in.granrt"
fi

declare -A lrate lcpu
: >"$work/granrt.txt"
: >"$work/probe.txt"
: >"$work/lammps.1"
: >"$work/lammps.2"
for r in $(seq 1 "$REPEATS"); do
  "$BENCH" --from-data "$deck/data.granrt" --steps "$GRANRT_STEPS" --repeats 1 | tee "$work/run.txt" | grep '^granrt threads=' | tee -a "$work/granrt.txt"
  sed -n 's/^core_to_core_round_trip_us=\([0-9.]*\).*/\1/p' "$work/run.txt" >>"$work/probe.txt"
  for np in 1 2; do
    lammps_run "$np" "log.np$np.$r" | tee -a "$work/lammps.$np" | awk -v np="$np" '{ printf "lammps np=%s rate=%s loop=%s cpu=%s\n", np, $1, $2, $9 }'
  done
done
for np in 1 2; do
  lrate[$np]=$(awk '{ print $1 }' "$work/lammps.$np" | median)
  lcpu[$np]=$(awk -v n="$moving" -v s="$LAMMPS_STEPS" '{ print s * n / $9 }' "$work/lammps.$np" | median)
  echo "lammps np=$np median_rate=${lrate[$np]} runs=$(awk '{ print $1 }' "$work/lammps.$np" | paste -sd,)"
  # Breakdown of the median run (LAMMPS timer, seconds of the loop).
  awk -v m="${lrate[$np]}" '$1 == m { printf "  lammps np=%s loop %.2f s: pair %.2f, neigh %.2f, comm %.2f, modify (fixes) %.2f, output %.2f, other %.2f\n", np, $2, $3, $4, $5, $6, $7, $8; exit }' np="$np" "$work/lammps.$np"
done
for t in 1 2; do
  grep "^granrt threads=$t " "$work/granrt.txt" | sed 's/.*median_rate=\([^ ]*\) .*/\1/' | median >"$work/g$t"
  m=$(cat "$work/g$t")
  echo "granrt threads=$t median_rate=$m runs=$(grep "^granrt threads=$t " "$work/granrt.txt" | sed 's/.*median_rate=\([^ ]*\) .*/\1/' | paste -sd,)"
  grep "^granrt threads=$t median_rate=$m " "$work/granrt.txt" | head -1 |
    sed 's/.* wall=\([^ ]*\) cpu=\([^ ]*\) force=\([^ ]*\) neighbor=\([^ ]*\) integrate=\([^ ]*\) other=\([^ ]*\) output=\([^ ]*\).*/  granrt threads='"$t"' wall \1 s (cpu \2 s): force \3, neighbour \4, integrate \5, other \6, output \7/'
done

g1=$(cat "$work/g1")
g2=$(cat "$work/g2")
# granrt per CPU-second: steps x moving / cpu, median over the runs.
gc() { sed -n "s/^granrt threads=$1 .* steps=\([0-9]*\) moving=\([0-9]*\) wall=[^ ]* cpu=\([^ ]*\).*/\1 \2 \3/p" "$work/granrt.txt" | awk '{ print $1 * $2 / $3 }' | median; }
gc1=$(gc 1)
gc2=$(gc 2)
echo
echo "# flowing-particle-steps/s, median of $REPEATS ($moving moving particles; load after: $(uptime | sed 's/.*load average: //'))"
printf "%-22s %14s %14s\n" "engine" "1 core" "2 cores"
printf "%-22s %14.4e %14.4e\n" "granrt (OpenMP)" "$g1" "$g2"
printf "%-22s %14.4e %14.4e\n" "LAMMPS (MPI)" "${lrate[1]}" "${lrate[2]}"
printf "%-22s %14.4e %14.4e\n" "granrt per CPU-s" "$gc1" "$gc2"
printf "%-22s %14.4e %14.4e\n" "LAMMPS per CPU-s" "${lcpu[1]}" "${lcpu[2]}"
printf "%-22s %14.2f %14.2f\n" "granrt / LAMMPS (wall)" "$(awk -v a="$g1" -v b="${lrate[1]}" 'BEGIN { print a / b }')" \
  "$(awk -v a="$g2" -v b="${lrate[2]}" 'BEGIN { print a / b }')"
# The 2-thread figures follow how fast the two cores exchange a cache line (see
# bench/dem_engine.cpp); print it so that runs on different days can be compared.
echo "core-to-core round trip (us), $(wc -l <"$work/probe.txt") probes: median $(median <"$work/probe.txt"), range $(sort -g "$work/probe.txt" | head -1)-$(sort -g "$work/probe.txt" | tail -1)"
echo "ratio_2cores=$(awk -v a="$g2" -v b="${lrate[2]}" 'BEGIN { printf "%.3f", a / b }')"
