#!/usr/bin/env bash
# LAMMPS at the study's full size (docs/scaling.md): does its cost per particle-step stay the
# same from the reduced box (~1e4 grains) to the full flagship box (~2.6e5 grains)?
#
#   bench/lammps_size.sh          # from the repository root, after `make build`
#
# Decks: `granrt dem CASE --engine lammps --prepare-only` of the reduced reference box
# (cases/reference/self_induced_H20_R1.5_W80: H = 20 d, W = 80 d, L = 10 d) and of the
# flagship (cases/self_induced_H20_R1.5: W = 200 d, L = 100 d), the same material and
# contacts (paper stiffness, dt = 2e-6 s). Timed: STEPS steps of the deck's first stage (the
# placement settling under gravity), on 1 and 2 MPI ranks, interleaved reduced/full and
# repeated REPEATS times so that a drifting load biases neither size. The settling bed is looser
# than the flowing one (fewer contacts per grain), so the absolute rate is an upper bound for the
# flow; the full/reduced RATIO at the same stage is the size scaling. Figure: particle-steps/s
# = atoms x steps / LAMMPS "Loop time", median of the repeats. The full deck also dumps at
# steps 0, STEPS/2 and STEPS, and `granrt analyze` reads them (time and peak memory printed):
# the import at 2.6e5 grains.
# Environment: BUILD (default build), REPEATS (default 3), STEPS (default 2000), KEEP=1 keeps
# the work directory. The LAST line is ratio_full_over_reduced_np1=<median rate ratio>.
set -euo pipefail
[[ -d dem && -d bench && -f CMakeLists.txt ]] || { echo "bench/lammps_size.sh: run from the repository root" >&2; exit 2; }
command -v lmp >/dev/null || { echo "bench/lammps_size.sh: lmp not on PATH (Debian package lammps)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "bench/lammps_size.sh: mpirun not on PATH (Debian package openmpi-bin)" >&2; exit 2; }
BUILD=${BUILD:-build}
REPEATS=${REPEATS:-3}
STEPS=${STEPS:-2000}
GRANRT="$BUILD/app/granrt"
[[ -x "$GRANRT" ]] || { echo "bench/lammps_size.sh: $GRANRT not built (make build)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

work=$(mktemp -d "${TMPDIR:-/tmp}/granrt-bench-lammps-size.XXXXXX")
[[ "${KEEP:-0}" == 1 ]] || trap 'rm -rf "$work"' EXIT
echo "# machine: $(nproc) cores; load before: $(uptime | sed 's/.*load average: //')"

# The timed deck: the exported deck up to its settling stage, with a fixed number of steps.
throughput_deck() {  # DIR DUMPS(0/1)
  local dir=$1 dumps=$2
  sed -n '1,/^compute settle_ker/p' "$dir/in.granrt" | grep -v '^compute settle_' > "$dir/in.throughput"
  if [[ $dumps == 1 ]]; then
    echo "dump granrt all custom $((STEPS / 2)) dump.granrt.* id type radius x y z vx vy vz" >> "$dir/in.throughput"
    echo "dump_modify granrt format float %.17g sort id" >> "$dir/in.throughput"
  fi
  echo "run $STEPS" >> "$dir/in.throughput"
}
prepare() {  # NAME CASE
  local out="$work/$1"
  "$GRANRT" dem "$2" --engine lammps --prepare-only --quiet --set run.t_end=$(awk "BEGIN{print $STEPS * 2e-6}") \
    --set run.output_interval=$(awk "BEGIN{print $STEPS * 1e-6}") --out "$out" >/dev/null
  echo "$out"
}
reduced=$(prepare reduced cases/reference/self_induced_H20_R1.5_W80/case.toml)
full=$(prepare full cases/self_induced_H20_R1.5.toml)
throughput_deck "$reduced" 0
throughput_deck "$full" 1

rate() {  # DIR NP -> particle-steps/s from the log's "Loop time of T on P procs for N steps with M atoms"
  local dir=$1 np=$2
  (cd "$dir" && rm -f dump.granrt.* && mpirun -np "$np" lmp -in in.throughput -log log.np$np -screen none >/dev/null 2>&1) ||
    { echo "bench/lammps_size.sh: LAMMPS failed in $dir (np $np):" >&2; tail -5 "$dir/log.np$np" >&2; exit 1; }
  awk '/^Loop time of/ { printf "%.6e\n", $12 * $9 / $4 }' "$dir/log.np$np"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1]) }'; }

n_red=$(awk '/ atoms$/ { print $1; exit }' "$reduced/data.granrt")
n_full=$(awk '/ atoms$/ { print $1; exit }' "$full/data.granrt")
echo "# atoms (with the base): reduced $n_red, full $n_full; $STEPS steps of settling, $REPEATS repeats"
for np in 1 2; do
  : > "$work/red.$np"; : > "$work/full.$np"; : > "$work/ratio.$np"
done
for r in $(seq "$REPEATS"); do
  for np in 1 2; do
    a=$(rate "$reduced" "$np"); b=$(rate "$full" "$np")
    echo "$a" >> "$work/red.$np"; echo "$b" >> "$work/full.$np"
    awk "BEGIN{print $b / $a}" >> "$work/ratio.$np"
    echo "repeat $r np $np: reduced $a, full $b particle-steps/s"
  done
done
printf '%-28s %14s %14s\n' "# particle-steps/s, median" "np 1" "np 2"
printf '%-28s %14s %14s\n' "reduced (W 80 d, L 10 d)" "$(median < "$work/red.1")" "$(median < "$work/red.2")"
printf '%-28s %14s %14s\n' "full (W 200 d, L 100 d)" "$(median < "$work/full.1")" "$(median < "$work/full.2")"
printf '%-28s %14s %14s\n' "full / reduced (per repeat)" "$(median < "$work/ratio.1")" "$(median < "$work/ratio.2")"

# The import at full size: the three dumps of the last full run.
if command -v /usr/bin/time >/dev/null; then
  /usr/bin/time -f "analyze: %e s wall, peak RSS %M kB" "$GRANRT" analyze "$full" --quiet 2>&1 | grep -v 'figures skipped' | tail -2
else
  "$GRANRT" analyze "$full" --quiet
fi
echo "ratio_full_over_reduced_np1=$(median < "$work/ratio.1")"
