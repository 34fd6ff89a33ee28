#!/usr/bin/env bash
# The closure columns of docs/calibration.md §7, one after another on one thread (niced), each in
# restartable segments under ROOT/<column> (scripts/long_run.sh). Run again to continue: finished
# columns (ROOT/<column>/done) are skipped, an interrupted one restarts from its newest checkpoint.
#
#   scripts/closure_columns.sh [ROOT]      (default /work/data/closure)
set -uo pipefail
cd "$(dirname "$0")/.."
root=${1:-/work/data/closure}
mkdir -p "$root"
cp -f build/app/granrt "$root/granrt.new" && mv -f "$root/granrt.new" "$root/granrt"
for c in column_H20_R1.5 column_H20_R2 column_H20_R1 column_H12_R1.5 column_H20_R1.25 column_H20_R1.5_seed2 \
         column_H30_R1.5 column_H20_R1.5_W16; do
  dir=$root/$c
  [ -f "$dir/done" ] && continue
  FOREGROUND=1 scripts/long_run.sh start "cases/closure/$c.toml" "$dir" "$root/granrt"
  last=$(find "$dir" -maxdepth 1 -type d -name 'seg*' | sort | tail -1)
  if [ ! -f "$last/summary.json" ] || grep -q '"failed"\|"interrupted": true' "$last/summary.json"; then
    echo "$(date -Is) $c stopped in $last" >> "$root/queue.log"
    exit 1
  fi
  touch "$dir/done"
  echo "$(date -Is) $c done ($last)" >> "$root/queue.log"
done
