#!/usr/bin/env bash
# The continuum's predictions of the DEM reference cases with one calibration (the a posteriori
# tables of docs/calibration.md §9-§10): self-induced R_rho = 2 (4 grain-noise seeds, 80 s),
# self-induced R_rho = 1.5 (4 seeds, 100 s) and the two-layer case, at 64 x 16, into OUT/<case>_s<seed>.
# Each run takes 10-60 s on one core. Compare with the DEM: scripts/summarise_runs.py OUT/* cases/reference/<name>.
#
#   scripts/predict_reference_cases.sh CALIBRATION.toml OUT [BIN]
set -euo pipefail
cal=${1:?CALIBRATION.toml}
out=${2:?OUT}
bin=${3:-build/app/granrt}
mkdir -p "$out"
grid=(--set continuum.nx=64 --set continuum.nz=16 --set "continuum.calibration=$cal")
for s in 1 2 3 4; do
  "$bin" continuum cases/reference/self_induced_H20_R2_W80/case.toml --out "$out/R2_s$s" --force --quiet "${grid[@]}" \
    --set initial.noise_kind=grains --set initial.seed=$s
  "$bin" continuum cases/reference/self_induced_H20_R1.5_W80/case.toml --out "$out/R15_s$s" --force --quiet "${grid[@]}" \
    --set initial.noise_kind=grains --set initial.seed=$s
done
"$bin" continuum cases/reference/two_layer_H20_R1.5_W80/case.toml --out "$out/TL" --force --quiet "${grid[@]}" \
  --set initial.noise=0.015
echo "predictions in $out"
