#!/usr/bin/env bash
# Continuum performance figures (docs/performance-continuum.md). Run from the repository root:
#   bench/continuum.sh [BUILD_DIR]
# 1. the demo case (cases/self_induced_H20_R1.5.toml, default resolution, to t_end) -> demo_wall_s
# 2. the demo case at 3 resolutions to t = T_SHORT s (default 10 s; full runs at 256x64 take too long
#    for a bench): wall, steps, Stokes solves, mean Stokes solve time and iterations, time per unknown
#    per Stokes solve (3 nx nz unknowns)
# 3. iterative Stokes solve cost per unknown at 64x32 and 512x256 (bench_continuum_stokes, median of
#    21 resp. REPEAT (default 5) fresh solves: the machine is shared, medians tame the noise) -> stokes_scaling
# Last line: demo_wall_s=<s> stokes_scaling=<cost per unknown at 512x256 / at 64x32>
set -euo pipefail
build="${1:-build}"
T_SHORT="${T_SHORT:-10}"
REPEAT="${REPEAT:-5}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=PASSIVE
if [ ! -x "$build/app/granrt" ] || [ ! -x "$build/bench/bench_continuum_stokes" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
  cmake --build "$build" -j 2 --target granrt bench_continuum_stokes
fi
out="$(mktemp -d /tmp/granrt_bench_continuum.XXXXXX)"
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores; $(uptime)"
summ() {  # summary.json -> one table row
  python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
nx, nz = s["grid"]["nx"], s["grid"]["nz"]
st = s["stokes"]; n = 3 * nx * nz
print("%-8s %5dx%-4d %8.1f %7d %7d %10.4f %6.2f %12.3e %8s %s" % (sys.argv[2], nx, nz, s["wall_time_s"],
      s["integrator"]["steps"], st["solves"], st["mean_solve_s"], st["mean_iterations"], st["mean_solve_s"] / n,
      str(s.get("onset_time_s") and round(s["onset_time_s"], 2)), st["solver"]))
PY
}
echo
echo "demo case (default resolution, to t_end) and 3 resolutions to t = ${T_SHORT} s:"
printf "%-8s %10s %8s %7s %7s %10s %6s %12s %8s %s\n" run grid wall_s steps solves solve_s its s/unk/solve onset_s stokes
GRANRT_PLOT_SCRIPT="${GRANRT_PLOT_SCRIPT:-scripts/plot_run.py}" "$build/app/granrt" continuum cases/self_induced_H20_R1.5.toml \
  --out "$out/demo" --force --quiet
summ "$out/demo" demo
demo_wall=$(python3 -c "import json; print('%.1f' % json.load(open('$out/demo/summary.json'))['wall_time_s'])")
for g in "64 16" "128 32" "256 64"; do
  set -- $g
  GRANRT_PLOT_SCRIPT=/nonexistent "$build/app/granrt" continuum cases/self_induced_H20_R1.5.toml --out "$out/r$1" --force \
    --quiet --set continuum.nx=$1 --set continuum.nz=$2 --set run.t_end=$T_SHORT
  summ "$out/r$1" "t<=${T_SHORT}"
done
echo
echo "iterative Stokes solve (fieldsplit Schur + BoomerAMG), fresh set-up each solve, median of 21 (64x32) / $REPEAT (512x256):"
{ "$build/bench/bench_continuum_stokes" iterative 21 64 32; "$build/bench/bench_continuum_stokes" iterative "$REPEAT" 512 256 | tail -n +2; } | tee "$out/stokes.txt"
scaling=$(awk '$1 ~ /^ *64x32/ {a=$6} $1 ~ /^ *512x256/ {b=$6} END {printf "%.2f", b/a}' "$out/stokes.txt")
echo "machine after: $(uptime)"
echo "demo_wall_s=${demo_wall} stokes_scaling=${scaling}"
