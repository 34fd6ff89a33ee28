#!/usr/bin/env bash
# `make demo`: the flagship case — self-induced Rayleigh–Taylor instability of a
# homogeneous mixture (H = 20 d, R_d = 2, R_rho = 1.5, the columns_si calibration measured in the DEM columns) —
# run by the continuum solver into runs/demo/, figures included.
set -euo pipefail
build="${1:-build}"
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$build/app/granrt" continuum cases/self_induced_H20_R1.5.toml --out runs/demo --force
echo
echo "demo: results in $here/runs/demo  (summary.json, timeseries.csv, data.h5 + data.xdmf for ParaView)"
echo "demo: figures in $here/runs/demo/figures:"
ls -1 runs/demo/figures/*.png 2>/dev/null | sed 's/^/  /' || echo "  (no figures: see the message above)"
