#!/usr/bin/env bash
# Strong and weak scaling of `mpirun -n P granrt continuum` (docs/performance-continuum.md, "Under MPI").
# Run from the repository root:
#   bench/continuum_mpi.sh [BUILD_DIR]        (NX, NZ, T, RANKS, REPEAT, WEAK from the environment)
# WEAK=1: weak scaling instead: the P-rank runs have P times the width (geometry.W = 200 P d) and
# P times the columns (NX P), so each rank's share of the Stokes grid is the serial run's.
# The self-induced case at NX x NZ (default 512 x 128) to T s (default 1) with the iterative Stokes
# solve, REPEAT (default 3) times on 1 rank and on RANKS (default 2) ranks, interleaved (1, P, 1, P,
# ...) so that a change of the machine's load hits both alike. Prints every run's wall time, mean
# Stokes solve time and iterations, then the medians and their ratio.
# MPI_TRANSPORT=replicated: the P-rank runs integrate the whole transport on every rank (run.mpi_transport),
# the Stokes solve alone distributed: the design before the distributed transport, for an A/B comparison.
# BASELINE=<granrt binary>: a paired before/after comparison instead: the baseline (e.g. a build of
# the commit before a change) and this build, both on RANKS ranks, interleaved.
# CALIBRATION=<name>: continuum.calibration for every run (default: the case's, columns_si).
# Last line: serial_wall_s=<median> parallel_wall_s=<median> speedup=<ratio>
#   (BASELINE: baseline_wall_s=<median> wall_s=<median> ratio=<this build / baseline>)
set -euo pipefail
build="${1:-build}"
NX="${NX:-512}" NZ="${NZ:-128}" T="${T:-1}" RANKS="${RANKS:-2}" REPEAT="${REPEAT:-3}" WEAK="${WEAK:-0}"
MPI_TRANSPORT="${MPI_TRANSPORT:-distributed}" BASELINE="${BASELINE:-}" CALIBRATION="${CALIBRATION:-}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=PASSIVE GRANRT_PLOT_SCRIPT=/nonexistent
[ -x "$build/app/granrt" ] || { echo "bench/continuum_mpi.sh: no $build/app/granrt (make build)" >&2; exit 2; }
command -v mpirun > /dev/null || { echo "bench/continuum_mpi.sh: mpirun not found (Debian package openmpi-bin)" >&2; exit 2; }
out="$(mktemp -d /tmp/granrt_bench_mpi.XXXXXX)"
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores; $(uptime)"
echo "case: cases/self_induced_H20_R1.5.toml${CALIBRATION:+ (calibration $CALIBRATION)}, ${NX} x ${NZ}, t_end ${T} s, iterative Stokes solve, transport $MPI_TRANSPORT on $RANKS ranks"
args=(continuum cases/self_induced_H20_R1.5.toml --set "continuum.nx=$NX" --set "continuum.nz=$NZ" --set "run.t_end=$T"
      --set "run.output_interval=$T" --set continuum.stokes_solver=iterative --quiet --force)
[ -n "$CALIBRATION" ] && args+=(--set "continuum.calibration=$CALIBRATION")
printf "%-6s %8s %10s %8s %10s %8s\n" rep run wall_s solves solve_s its
variants=(p1 "p$RANKS")
[ -n "$BASELINE" ] && variants=(baseline build)
for rep in $(seq 1 "$REPEAT"); do
  for v in "${variants[@]}"; do
    bin="$build/app/granrt" p="${v#p}"
    [ -n "$BASELINE" ] && p="$RANKS"
    [ "$v" = baseline ] && bin="$BASELINE"
    launcher=()
    [ "$p" -gt 1 ] && launcher=(mpirun -np "$p")
    size=()
    [ "$WEAK" = 1 ] && [ "$p" -gt 1 ] && size=(--set "continuum.nx=$((NX * p))" --set "geometry.W=$((200 * p))")
    [ "$p" -gt 1 ] && size+=(--set "run.mpi_transport=$MPI_TRANSPORT")
    "${launcher[@]}" "$bin" "${args[@]}" "${size[@]}" --out "$out/r${rep}_$v" 2> "$out/r${rep}_$v.log" ||
      { cat "$out/r${rep}_$v.log" >&2; exit 1; }
    python3 - "$out/r${rep}_$v" "$rep" "$v" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
st = s["stokes"]
print("%-6s %8s %10.2f %8d %10.3f %8.1f" % (sys.argv[2], sys.argv[3], s["wall_time_s"], st["solves"], st["mean_solve_s"],
                                            st["mean_iterations"]))
PY
  done
done
python3 - "$out" "$REPEAT" "$RANKS" "$WEAK" "$BASELINE" <<'PY'
import json, statistics, sys
out, n, p, weak, baseline = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4] == "1", sys.argv[5]
w = lambda v: statistics.median(json.load(open(f"{out}/r{r}_{v}/summary.json"))["wall_time_s"] for r in range(1, n + 1))
if baseline:
    b, a = w("baseline"), w("build")
    print(f"median wall on {p} ranks: baseline {b:.2f} s, this build {a:.2f} s; ratio {a / b:.3f}")
    print(f"baseline_wall_s={b:.2f} wall_s={a:.2f} ratio={a / b:.3f}")
    sys.exit(0)
s1, sp = w("p1"), w("p" + p)
if weak:  # P times the problem on P ranks: the ideal is equal times
    print(f"median wall: 1 rank {s1:.2f} s, {p} ranks on {p}x the grid {sp:.2f} s; weak efficiency {s1 / sp:.2f}")
    print(f"serial_wall_s={s1:.2f} parallel_wall_s={sp:.2f} weak_efficiency={s1 / sp:.2f}")
else:
    print(f"median wall: 1 rank {s1:.2f} s, {p} ranks {sp:.2f} s; speed-up {s1 / sp:.2f}")
    print(f"serial_wall_s={s1:.2f} parallel_wall_s={sp:.2f} speedup={s1 / sp:.2f}")
PY
