#!/usr/bin/env python3
"""Overlay figures for `granrt compare`: SI(t) and lateral rms A(t) of several runs.

usage: plot_compare.py COMPARE_DIR   (reads COMPARE_DIR/runs.txt: one run directory per line)
Writes COMPARE_DIR/figures/compare_si.png.
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402


def main(out):
    with open(os.path.join(out, "runs.txt")) as f:
        runs = [l.strip() for l in f if l.strip()]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for r in runs:
        with h5py.File(os.path.join(r, "data.h5"), "r") as h:
            solver = h.attrs.get("solver", "?")
            solver = solver.decode() if isinstance(solver, bytes) else solver
            t = h["timeseries/t"][()]
            a1.plot(t, h["timeseries/si"][()], label=f"{os.path.basename(r)} ({solver})")
            a2.plot(t, h["timeseries/lateral_rms"][()])
    a1.set_ylabel("SI (-)")
    a2.set_ylabel("lateral rms A (-)")
    a2.set_xlabel("t (s)")
    a1.legend(fontsize=8)
    a1.set_title("Comparison of runs")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    p = os.path.join(out, "figures", "compare_si.png")
    fig.savefig(p + ".tmp.png", dpi=120, bbox_inches="tight")
    os.replace(p + ".tmp.png", p)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
