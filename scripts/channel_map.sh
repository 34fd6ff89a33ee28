#!/usr/bin/env bash
# Small depth/slope map of the steady channel (docs/channel.md, "A small map"): the three downstream
# positions (SI half-way to its plateau, onset of the lateral rms, bands established) for flow depths
# H = 9, 14, 19 d and slopes 22, 23, 24 deg, homogeneous inlet, R_rho = 1.5, study calibration.
# Cheap resolution: 32 x 10 cells over W = 4 H, channel length 200 H, 80 stations (a few minutes on one core).
# usage: scripts/channel_map.sh [OUT_DIR] [GRANRT_BINARY]     prints the markdown table of docs/channel.md
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-runs/channel-map}"
bin="${2:-$here/build/app/granrt}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
for H in 9 14 19; do
  for theta in 22 23 24; do
    run="$out/H${H}_theta${theta}"
    "$bin" channel "$here/cases/self_induced_H20_R1.5.toml" --quiet --force --out "$run" \
      --set geometry.H="$H" --set geometry.W=$((4 * H)) --set geometry.theta_deg="$theta" \
      --set continuum.nx=32 --set continuum.nz=10 --set channel.length=$((200 * H)) --set channel.stations=80 \
      --set run.progress_interval_s=0 2> "$run.stderr" || echo "failed: $run (see $run.stderr)" >&2
  done
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
rows = []
for s in sorted(glob.glob(os.path.join(sys.argv[1], "H*_theta*/summary.json"))):
    j = json.load(open(s))
    name = os.path.basename(os.path.dirname(s))
    H, theta = name[1:].split("_theta")
    f = lambda k: "—" if j.get(k) is None else f"{j[k]:.0f}"
    rows.append((int(H), int(theta), j["carrier"]["v_mean_m_s"], j["si"]["plateau"], f("segregation_y_over_d"),
                 f("onset_y_over_d"), f("bands_y_over_d"), j.get("wavelength_over_H"), j["wall_time_s"]))
print("| H (d) | theta (deg) | v_mean (m/s) | SI plateau | y_SI (d) | y_onset (d) | y_bands (d) | lambda/H at onset | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|")
for r in sorted(rows):
    wl = "—" if r[7] is None else f"{r[7]:.2f}"
    print(f"| {r[0]} | {r[1]} | {r[2]:.3f} | {r[3]:.2f} | {r[4]} | {r[5]} | {r[6]} | {wl} | {r[8]:.0f} |")
PY
