#!/usr/bin/env python3
"""Keep a long DEM run's field snapshots in the repository, compactly (docs/reference-runs.md).

usage: keep_fields.py OUT_DIR SEGMENT_DIR [SEGMENT_DIR ...] [--from T0] [--every N] [--fields c,phi,u,w]
                     [--optional w_large,w_small,n_large,n_small,Dz_large,Dz_small,Dx_large,Dx_small,v,szz]

A reference run lives in restartable segments (scripts/long_run.sh: ROOT/seg01, seg02, ...), each
with the field snapshots it wrote (fields/NNNNNN.h5, every run.output_interval) and a data.h5 that
holds the whole run's time series, space-time diagram and layer history (a restart carries them).
The snapshots are what `granrt apriori` and `granrt compare` read for the flow (u, w) and the
composition (c, phi); they are lost with the machine. This writes OUT_DIR as a run directory
those commands read:
  case.resolved.toml, summary.json, timeseries.csv, data.h5   from the last segment
  fields/NNNNNN.h5   the snapshots of all segments at t >= T0, in time order (a snapshot time
                     written by two segments is kept once; --every N keeps every N-th), with only the datasets --fields, those
                     of --optional the snapshot holds (the per-cell species drift and the shear and
                     pressure fields `granrt calibrate --cells` reads) and the /surface_height
                     profile, gzip-compressed (the values are unchanged)
Two 80 x 25 fields of doubles per snapshot compress to ~25 kB each: ~0.1 MB per second of flow
at 0.5 s output interval for c, phi, u and w.
Needs Debian's python3-h5py.
"""
import argparse
import glob
import os
import shutil
import sys

import h5py


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("segments", nargs="+")
    ap.add_argument("--from", dest="t0", type=float, default=0.0)
    ap.add_argument("--every", type=int, default=1, help="keep every N-th snapshot (each is an independent sample)")
    ap.add_argument("--fields", default="c,phi,u,w")
    ap.add_argument("--optional", default="w_large,w_small,n_large,n_small,Dz_large,Dz_small,Dx_large,Dx_small,v,szz")
    a = ap.parse_args()
    names = [n for n in a.fields.split(",") if n]
    optional = [n for n in a.optional.split(",") if n]
    last = a.segments[-1]
    for f in ("case.resolved.toml", "data.h5", "timeseries.csv"):
        if not os.path.isfile(os.path.join(last, f)):
            sys.exit(f"keep_fields: {last} has no {f} (not a run directory)")
    snaps = {}
    for seg in a.segments:
        for p in sorted(glob.glob(os.path.join(seg, "fields", "*.h5"))):
            with h5py.File(p, "r") as h:
                t = float(h.attrs["time"])
            if t >= a.t0 - 1e-9:
                snaps[round(t, 9)] = p  # a later segment's snapshot of the same time wins
    if a.every < 1:
        sys.exit("keep_fields: --every must be >= 1")
    snaps = {t: snaps[t] for n, t in enumerate(sorted(snaps)) if n % a.every == 0}
    if not snaps:
        sys.exit("keep_fields: no snapshots at t >= %g" % a.t0)
    tmp = a.out.rstrip("/") + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(os.path.join(tmp, "fields"))
    for f in ("case.resolved.toml", "summary.json", "timeseries.csv", "data.h5"):
        if os.path.isfile(os.path.join(last, f)):
            shutil.copy2(os.path.join(last, f), os.path.join(tmp, f))
    for n, t in enumerate(sorted(snaps)):
        with h5py.File(snaps[t], "r") as src, h5py.File(os.path.join(tmp, "fields", "%06d.h5" % n), "w") as dst:
            for name in names + optional + ["surface_height"]:
                if name in src:
                    dst.create_dataset(name, data=src[name][()], compression="gzip", compression_opts=6, shuffle=True)
                elif name in names:
                    sys.exit(f"keep_fields: {snaps[t]} has no dataset {name}")
            dst.attrs["time"] = src.attrs["time"]
    shutil.rmtree(a.out, ignore_errors=True)
    os.rename(tmp, a.out)
    size = sum(os.path.getsize(p) for p in glob.glob(os.path.join(a.out, "**"), recursive=True) if os.path.isfile(p))
    print(f"keep_fields: {len(snaps)} snapshots {min(snaps):g}-{max(snaps):g} s in {a.out} ({size / 1e6:.1f} MB)")


if __name__ == "__main__":
    main()
