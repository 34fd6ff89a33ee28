#!/usr/bin/env python3
"""Figures of one `granrt apriori` run directory (docs/a-priori.md).

usage: plot_apriori.py RUN_DIR

Reads RUN_DIR/timeseries.csv (one row per test interval), summary.json and the interval-mean
fields fields/NNNNNN.h5 (psi_run, psi_continuum, c on the tested run's grid), and writes
RUN_DIR/figures/:
  mobility.png     the mobility ratio a (run's psi / continuum's psi for the same density field)
                   with its standard error and the correlation r, against time
  tendency.png     dSI/dt and dA/dt of the run, of the continuum from the run's states, and of the
                   continuum without segregation, against time
  psi.png          the run's and the continuum's interval-mean streamfunction over c, for the
                   interval with the strongest run flow
  drift.png        (runs with the per-cell species drift) the run's segregation drift w_s against
                   the continuum's for the same state: per interval, and pooled by c and by solid
                   height (drift_by_c.csv, drift_by_height.csv)
Needs Debian's python3-matplotlib and python3-h5py.
"""
import csv
import glob
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from granrt_plot import figures_dir, plt, read_summary, save  # noqa: E402


def main(run):
    figs = figures_dir(run)
    summary = read_summary(run)
    with open(os.path.join(run, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    col = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    tm = 0.5 * (col["t"] + col["t_end"])

    fig, ax = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
    ax[0].errorbar(tm, col["mobility_ratio"], yerr=col["mobility_ratio_standard_error"], fmt="o-", capsize=3)
    ax[0].axhline(1.0, color="0.5", lw=1, ls="--")
    mean = summary.get("mobility_ratio_pooled")
    if mean is not None:
        ax[0].axhline(mean, color="tab:red", lw=1, label=f"pooled {mean:.2f}")
        ax[0].legend(loc="best", fontsize=8)
    ax[0].set_ylabel("mobility ratio a = psi_run / psi_continuum")
    ax[1].plot(tm, col["correlation"], "o-")
    ax[1].set_ylabel("correlation r")
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylim(-1.05, 1.05)
    fig.suptitle(f"Stokes response a priori ({summary.get('calibration', '?')})", fontsize=10)
    save(fig, os.path.join(figs, "mobility.png"))

    fig, ax = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
    for a, key, label in ((ax[0], "si", "dSI/dt (1/s)"), (ax[1], "lateral_rms", "dA/dt (1/s)")):
        a.plot(tm, col[f"{key}_rate_run"], "ko-", label="run")
        a.plot(tm, col[f"{key}_rate_continuum"], "s-", color="tab:blue", label="continuum from the run's state")
        a.plot(tm, col[f"{key}_rate_no_segregation"], "^--", color="tab:orange", label="the same without segregation")
        a.axhline(0, color="0.6", lw=0.8)
        a.set_ylabel(label)
    ax[0].legend(loc="best", fontsize=8)
    ax[1].set_xlabel("t (s)")
    save(fig, os.path.join(figs, "tendency.png"))

    snaps = sorted(glob.glob(os.path.join(run, "fields", "*.h5")))
    if snaps:
        best = int(np.argmax(col["psi_max_run_m2_s"])) if len(snaps) == len(rows) else 0
        with h5py.File(os.path.join(run, "data.h5"), "r") as h:
            x = h["grid/x"][()]
            z = h["grid/z"][()]
        with h5py.File(snaps[best], "r") as s:
            c = s["c"][()]
            pr = s["psi_run"][()]
            pc = s["psi_continuum"][()]
            t = float(s.attrs["time"])
        lim = max(np.abs(pr).max(), np.abs(pc).max(), 1e-30)
        fig, ax = plt.subplots(2, 1, figsize=(7.5, 5.0), sharex=True)
        for a, p, label in ((ax[0], pr, "run"), (ax[1], pc, "continuum (same density field)")):
            a.pcolormesh(x, z, c, cmap="coolwarm", vmin=0, vmax=1, shading="auto")
            levels = np.linspace(-lim, lim, 13)
            a.contour(x, z, p, levels=levels[levels != 0], colors="k", linewidths=0.8)
            a.set_ylabel("z (m)")
            a.set_title(f"{label}: psi over c, t = {t:.1f} s (max |psi| {np.abs(p).max():.2e} m^2/s)", fontsize=9)
        ax[1].set_xlabel("x (m)")
        save(fig, os.path.join(figs, "psi.png"))

    tables = [os.path.join(run, f) for f in ("drift_by_c.csv", "drift_by_height.csv")]
    if "drift_run_m_s" in col and all(os.path.exists(f) for f in tables):
        fig, ax = plt.subplots(1, 3, figsize=(11.0, 3.6))
        ok = col["drift_continuum_m_s"] != 0
        ax[0].errorbar(tm[ok], 1e3 * col["drift_run_m_s"][ok], yerr=1e3 * col["drift_run_standard_error_m_s"][ok],
                       fmt="ko-", capsize=3, label="run (grains)")
        ax[0].plot(tm[ok], 1e3 * col["drift_continuum_m_s"][ok], "s-", color="tab:blue", label="continuum law")
        ax[0].set_xlabel("t (s)")
        ax[0].set_ylabel("weighted mean w_s (mm/s)")
        ax[0].legend(loc="best", fontsize=8)
        b = summary.get("drift_ratio_pooled")
        ax[0].set_title(f"pooled ratio {b:.2f}" if b is not None else "drift", fontsize=9)
        for a, f, key, label in ((ax[1], tables[0], "c", "c of the cell"),
                                 (ax[2], tables[1], "zeta", "solid height fraction zeta")):
            with open(f) as fh:
                r = [x for x in csv.DictReader(fh) if int(x["cells"]) >= 8]  # a few cells: no error bar
            mid = np.array([0.5 * (float(x[f"{key}_lo"]) + float(x[f"{key}_hi"])) for x in r])
            run_m = np.array([float(x["drift_run_m_s"]) for x in r])
            run_se = np.array([float(x["drift_run_standard_error_m_s"]) for x in r])
            cont = np.array([float(x["drift_continuum_m_s"]) for x in r])
            a.errorbar(mid, 1e3 * run_m, yerr=1e3 * run_se, fmt="ko-", capsize=3, label="run")
            a.plot(mid, 1e3 * cont, "s-", color="tab:blue", label="continuum law")
            a.axhline(0, color="0.6", lw=0.8)
            a.set_xlabel(label)
        ax[1].set_ylabel("w_s (mm/s)")
        save(fig, os.path.join(figs, "drift.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
