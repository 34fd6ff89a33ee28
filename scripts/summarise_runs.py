#!/usr/bin/env python3
"""One line per run directory (DEM, LAMMPS or continuum): onset, SI peak and its time, SI at
30/40/50/60/80/100 s and the final wavelength (docs/calibration.md §10).

usage: summarise_runs.py RUN_DIR [RUN_DIR ...]
"""
import csv
import json
import os
import sys


def row(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "timeseries.csv"))))
    t = [float(r["t"]) for r in rows]
    si = [float(r["si"]) for r in rows]

    def at(x):
        j = min(range(len(t)), key=lambda k: abs(t[k] - x))
        return si[j] if abs(t[j] - x) < 1 else float("nan")

    k = max(range(len(si)), key=lambda j: si[j])
    onset = s.get("onset_time_s")
    return "%-44s %7s %6.3f %6.1f   %s   %s" % (
        d[-44:], "%.2f" % onset if onset else "-", si[k], t[k],
        " ".join("%5.2f" % at(x) for x in (30, 40, 50, 60, 80, 100)), s.get("final_wavelength_over_H"))


def main(dirs):
    print("%-44s %7s %6s %6s   SI at 30/40/50/60/80/100 s   lambda/H" % ("run", "onset", "SImax", "t"))
    for d in dirs:
        print(row(d))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
