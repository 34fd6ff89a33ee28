#!/usr/bin/env bash
# Each switch of the columns_si segregation law off in turn (docs/calibration.md §16): refit to the
# three mixed 20 d columns with --law, run the continuum columns (4 x 40, H30: 4 x 60, to 240 s), and
# print per law its AICc and, per column, SI at 10 s / at 240 s.
#
#   scripts/closure_law_switches.sh [OUT_DIR]      (default runs/closure_law_switches; ~6 min)
cd "$(dirname "$0")/.."
R="cases/closure/reference/column_H20_R1/run cases/closure/reference/column_H20_R1.5/run cases/closure/reference/column_H20_R2/run"
out=${1:-runs/closure_law_switches}; mkdir -p "$out"
for law in asymmetric/d_small/pressure/inertial/column_si asymmetric/d_small/pressure/inertial asymmetric/d_small/pressure/column_si asymmetric/d_small/inertial/column_si fan/d_small/pressure/inertial/column_si asymmetric/d_bar/pressure/inertial/column_si; do
  tag=$(echo $law | tr '/' '_')
  build/app/granrt calibrate $R --fit segregation --base calibration/columns.toml --column-si --law $law --out $out/$tag.toml --force --quiet > $out/$tag.cal.log 2>&1 || { echo "$law: calibrate failed"; continue; }
  aicc=$(grep -o "\"segregation.$law\" = \"AICc = [0-9.e+-]*" $out/$tag.toml | sed 's/.*AICc = //')
  line="$law | AICc $aicc"
  for c in column_H20_R1 column_H20_R1.25 column_H20_R1.5 column_H20_R2 column_H20_R1.5_two_layer column_H30_R1.5; do
    nz=40; [ $c = column_H30_R1.5 ] && nz=60
    build/app/granrt continuum cases/closure/$c.toml --set continuum.calibration=$out/$tag.toml --set continuum.nx=4 --set continuum.nz=$nz --set run.t_end=240 --out $out/${tag}_$c --force --quiet > /dev/null 2>&1 || { line="$line | $c failed"; continue; }
    v=$(/usr/bin/python3 -c "
import csv,sys
R=list(csv.DictReader(open(sys.argv[1])))
def at(T): return float(min(R,key=lambda r:abs(float(r['t'])-T))['si'])
print(f'{at(10):.3f} / {at(240):.3f}')" $out/${tag}_$c/timeseries.csv)
    line="$line | $v"
  done
  echo "$line"
done
