#!/usr/bin/env bash
# Keep the compact results of a finished closure column in the repository:
#   scripts/closure_keep.sh RUN_DIR NAME
# -> cases/closure/reference/NAME/: run/ (case.resolved.toml, summary.json, timeseries.csv and
#    data.h5: time series, space-time diagram and the per-species layer history, ~1 MB; what
#    `granrt calibrate` and `granrt analyze` read; no particle or field snapshots), si.csv,
#    profile.csv, meta.json (scripts/closure_reference.py) and layers_steady.csv
#    (scripts/closure_layers.py).
set -euo pipefail
run=${1:?RUN_DIR}
name=${2:?NAME}
here=$(cd "$(dirname "$0")/.." && pwd)
out=$here/cases/closure/reference/$name
mkdir -p "$out/run"
for f in case.resolved.toml summary.json timeseries.csv data.h5; do
  cp -f "$run/$f" "$out/run/$f.tmp" && mv -f "$out/run/$f.tmp" "$out/run/$f"
done
/usr/bin/python3 "$here/scripts/closure_reference.py" "$run" "$out"
/usr/bin/python3 "$here/scripts/closure_layers.py" "$run" "$out"
du -sh "$out"
