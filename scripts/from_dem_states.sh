#!/usr/bin/env bash
# The continuum started from a DEM run's own states (initial.kind = "fields"): one continuum run
# per start time t0, each from the DEM's field snapshot nearest t0, on the DEM run's case.
#
#   scripts/from_dem_states.sh DEM_RUN_DIR OUT_ROOT "T0 T0 ..." [--set key=value ...]
#
# writes OUT_ROOT/from_<t0>/ (a continuum run directory each) and prints, per start, the
# snapshot used and the continuum's onset time; compare them with the DEM run by
#   granrt compare DEM_RUN_DIR OUT_ROOT/from_<t0> ...
# Extra --set arguments go to every continuum run (grid, calibration, run.t_end).
set -euo pipefail
dem=${1:?DEM run directory}; out=${2:?output root}; starts=${3:?start times}; shift 3
bin=${GRANRT_BIN:-build/app/granrt}
[ -f "$dem/case.resolved.toml" ] || { echo "from_dem_states: $dem is not a run directory" >&2; exit 2; }
mkdir -p "$out"
for t0 in $starts; do
  # The snapshot nearest t0 (its time attribute), read with the HDF5 Python bindings.
  snap=$(/usr/bin/python3 - "$dem/fields" "$t0" <<'PY'
import glob, sys, h5py
best = None
for p in sorted(glob.glob(sys.argv[1] + "/*.h5")):
    with h5py.File(p, "r") as f:
        t = float(f.attrs["time"])
    if best is None or abs(t - float(sys.argv[2])) < abs(best[0] - float(sys.argv[2])):
        best = (t, p)
if best is None:
    sys.exit("no field snapshots in " + sys.argv[1])
print(best[1])
PY
)
  "$bin" continuum "$dem/case.resolved.toml" --set initial.kind=fields --set initial.fields_file="$snap" "$@" \
    --out "$out/from_$t0" --force --quiet > "$out/from_$t0.log" 2>&1 || { echo "from_dem_states: t0 = $t0 failed, see $out/from_$t0.log" >&2; continue; }
  onset=$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(s.get('onset_time_s'))" "$out/from_$t0/summary.json")
  echo "t0 = $t0 s: $snap -> onset $onset s"
done
