#!/usr/bin/python3
"""Extract the DEM side of the closure test (docs/calibration.md) from a `granrt dem` run directory.

    scripts/closure_reference.py DEM_RUN_DIR OUT_DIR [--window T0 T1]

Writes (small CSVs, committed under cases/closure/reference/ as the test's reference data):
  OUT_DIR/si.csv       t (s), si, mean_downslope_speed (m/s): the run's time series
  OUT_DIR/profile.csv  z_over_d, c, phi, samples: the horizontally averaged coarse-grained
                       concentration c(z) = <phi c>_x / <phi>_x and solid fraction, averaged
                       over the fields whose time lies in [T0, T1] (default: last 20 % of the run)
  OUT_DIR/meta.json    run directory, case name, seed, contact time, window, particle counts

c and phi come from the run's coarse-grained fields (fields/NNNNNN.h5, the shared diagnostics'
Gaussian coarse-graining), so the profile is the one `granrt dem` reports.
"""
import argparse
import csv
import glob
import json
import os
import sys

import h5py


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--window", nargs=2, type=float, metavar=("T0", "T1"))
    a = ap.parse_args()
    ts = os.path.join(a.run, "timeseries.csv")
    if not os.path.exists(ts):
        sys.exit("closure_reference: %s has no timeseries.csv" % a.run)
    rows = list(csv.DictReader(open(ts)))
    if not rows:
        sys.exit("closure_reference: %s: empty time series" % ts)
    t_end = float(rows[-1]["t"])
    t0, t1 = a.window if a.window else (0.8 * t_end, t_end)
    os.makedirs(a.out, exist_ok=True)

    with open(os.path.join(a.out, "si.csv.tmp"), "w") as f:
        f.write("t,si,mean_downslope_speed\n")
        for r in rows:
            f.write("%s,%s,%s\n" % (r["t"], r["si"], r["mean_downslope_speed"]))
    os.replace(os.path.join(a.out, "si.csv.tmp"), os.path.join(a.out, "si.csv"))

    with h5py.File(os.path.join(a.run, "data.h5"), "r") as d:
        z = d["grid/z"][...]
        h_flow = float(d["grid"].attrs["H_flow"])
    case = open(os.path.join(a.run, "case.resolved.toml")).read()
    d_small = float([l for l in case.splitlines() if l.strip().startswith("d_small")][0].split("=")[1].split("#")[0])
    sum_pc = [0.0] * len(z)
    sum_p = [0.0] * len(z)
    used = []
    for fp in sorted(glob.glob(os.path.join(a.run, "fields", "*.h5"))):
        with h5py.File(fp, "r") as f:
            t = float(f.attrs["time"])
            if not (t0 - 1e-9 <= t <= t1 + 1e-9):
                continue
            c, phi = f["c"][...], f["phi"][...]  # (nz, nx)
            for k in range(len(z)):
                sum_pc[k] += float((phi[k] * c[k]).sum())
                sum_p[k] += float(phi[k].sum())
            used.append(t)
    if not used:
        sys.exit("closure_reference: no field snapshot in the window [%g, %g] s" % (t0, t1))
    nx = 1
    with h5py.File(sorted(glob.glob(os.path.join(a.run, "fields", "*.h5")))[0], "r") as f:
        nx = f["c"].shape[1]
    with open(os.path.join(a.out, "profile.csv.tmp"), "w") as f:
        f.write("z_over_d,c,phi,samples\n")
        for k in range(len(z)):
            phi_m = sum_p[k] / (nx * len(used))
            c_m = sum_pc[k] / sum_p[k] if sum_p[k] > 0 else 0.0
            f.write("%.6g,%.6g,%.6g,%d\n" % (z[k] / d_small, c_m, phi_m, len(used)))
    os.replace(os.path.join(a.out, "profile.csv.tmp"), os.path.join(a.out, "profile.csv"))

    s = {}
    if os.path.exists(os.path.join(a.run, "summary.json")):
        s = json.load(open(os.path.join(a.run, "summary.json")))
    meta = {"run_dir": os.path.abspath(a.run), "case": s.get("case"), "seed": s.get("seed"),
            "window_s": [t0, t1], "field_times_s": used, "H_flow_m": h_flow, "d_small_m": d_small,
            "t_end_s": t_end, "summary": {k: s[k] for k in ("particles", "dem", "si", "wall_time_s") if k in s}}
    with open(os.path.join(a.out, "meta.json.tmp"), "w") as f:
        json.dump(meta, f, indent=1)
    os.replace(os.path.join(a.out, "meta.json.tmp"), os.path.join(a.out, "meta.json"))
    print("closure_reference: %d rows, profile from %d fields in [%g, %g] s -> %s" % (len(rows), len(used), t0, t1, a.out))


if __name__ == "__main__":
    main()
