#!/usr/bin/env python3
"""Figures of one granrt run directory (DEM, continuum or LAMMPS import alike).

usage: plot_run.py RUN_DIR

Reads RUN_DIR/data.h5 (time series, space-time diagram, grid), fields/NNNNNN.h5
snapshots and summary.json, and writes RUN_DIR/figures/:
  si.png           SI(t) and lateral rms A(t) with the onset threshold
  spacetime.png    depth-averaged concentration c_bar(x, t), with the band tracks of bands.csv
                   (large-rich band centres from the onset; merges marked)
  c_onset.png, c_final.png   c(x, z) with streamlines of the transverse flow (u, w)
  rho_profiles.png reduced density rho*(z) at several times (if stored)
  velocity.png     transverse speed statistics over time (if stored)
Needs Debian's python3-matplotlib and python3-h5py.
"""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from granrt_plot import plt, read_summary, save  # noqa: E402


def main(run):
    figs = os.path.join(run, "figures")
    os.makedirs(figs, exist_ok=True)
    summary = read_summary(run)
    with h5py.File(os.path.join(run, "data.h5"), "r") as h:
        name = h.attrs.get("case_name", "?")
        if isinstance(name, bytes):
            name = name.decode()
        solver = h.attrs.get("solver", "?")
        if isinstance(solver, bytes):
            solver = solver.decode()
        W = float(h["grid"].attrs["W"])
        H_grid = float(h["grid"].attrs["H"])
        # Lengths are in units of the flow depth; DEM grids extend above it (H_grid > H).
        H = float(h["grid"].attrs["H_flow"]) if "H_flow" in h["grid"].attrs else H_grid
        ts = {k: h["timeseries"][k][()] for k in h["timeseries"]} if "timeseries" in h else {}
        st_t = h["spacetime/t"][()] if "spacetime/t" in h else None
        st_c = h["spacetime/c_bar"][()] if "spacetime/c_bar" in h else None
        snap_t = h["snapshots/t"][()] if "snapshots/t" in h else np.array([])
        xg = h["grid/x"][()]
        zg = h["grid/z"][()]
    title = f"{name} ({solver})"
    thr = summary.get("onset_threshold", 0.1)
    onset = summary.get("onset_time_s")

    if "t" in ts and "si" in ts:
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(ts["t"], ts["si"], label="SI")
        if "lateral_rms" in ts:
            ax.plot(ts["t"], ts["lateral_rms"], label="lateral rms A of $\\bar c$")
            ax.axhline(thr, color="grey", ls=":", lw=1, label=f"onset threshold {thr:g}")
        if onset is not None:
            ax.axvline(onset, color="k", ls="--", lw=1, label=f"onset t = {onset:.3g} s")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("SI, A (-)")
        ax.set_title(f"Segregation index — {title}")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, os.path.join(figs, "si.png"))

    if st_c is not None and len(st_t) > 0:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        nx = st_c.shape[1]
        xe = np.linspace(0, W / H, nx + 1)
        te = np.concatenate([[st_t[0]], 0.5 * (st_t[1:] + st_t[:-1]), [st_t[-1]]]) if len(st_t) > 1 else np.array([st_t[0], st_t[0] + 1])
        m = ax.pcolormesh(xe, te, st_c, cmap="viridis", vmin=0, vmax=1, shading="flat")
        fig.colorbar(m, ax=ax, label="depth-averaged concentration $\\bar c$ (-)")
        # The band tracks (bands.csv, diagnostics/band_history.hpp): each band's centre in time,
        # broken where it crosses the periodic seam; merges marked.
        bands_csv = os.path.join(run, "bands.csv")
        if os.path.exists(bands_csv):
            b = np.genfromtxt(bands_csv, delimiter=",", names=True)
            b = np.atleast_1d(b)
            if b.size > 0:
                for bid in np.unique(b["id"]):
                    sel = b["id"] == bid
                    x, t = b["centre_m"][sel] / H, b["t_s"][sel]
                    jumps = np.where(np.abs(np.diff(x)) > 0.5 * W / H)[0] + 1
                    for xs, tt in zip(np.split(x, jumps), np.split(t, jumps)):
                        ax.plot(xs, tt, color="w", lw=0.8, alpha=0.8)
                m_ = b["merged"] > 0
                if m_.any():
                    ax.plot(b["centre_m"][m_] / H, b["t_s"][m_], "rx", ms=7, mew=1.5,
                            label=f"merge ({int(m_.sum())})")
                    ax.legend(loc="upper right", fontsize=8)
                ax.set_xlim(0, W / H)
        ax.set_xlabel("x / H (-)      [white: large-rich band centres from the onset]")
        ax.set_ylabel("t (s)")
        ax.set_title(f"Space-time diagram — {title}")
        save(fig, os.path.join(figs, "spacetime.png"))

    def snapshot(idx, label, fname):
        p = os.path.join(run, "fields", f"{idx:06d}.h5")
        if not os.path.exists(p):
            return
        with h5py.File(p, "r") as f:
            t = float(f.attrs["time"])
            c = f["c"][()] if "c" in f else None
            u = f["u"][()] if "u" in f else None
            w = f["w"][()] if "w" in f else None
        if c is None:
            return
        # Wide boxes (W/H ~ 10) get a wide, short figure; z is stretched at most 3x for legibility.
        aspect = max(1.0, min(3.0, 0.3 * (W / H)))
        fig, ax = plt.subplots(figsize=(11, min(8.0, 11 * aspect * H_grid / W + 1.6)))
        m = ax.imshow(c, origin="lower", extent=[0, W / H, 0, H_grid / H], cmap="viridis", vmin=0, vmax=1,
                      aspect=aspect, interpolation="nearest")
        cb = fig.colorbar(m, ax=ax, shrink=0.9, pad=0.02)
        cb.set_label("large fraction c (-)", fontsize=9)
        if u is not None and w is not None:
            sp = np.hypot(u, w)
            if sp.max() > 0 and min(u.shape) >= 2:
                # Streamlines of the transverse flow in the plotted (x/H, z/H) frame, the line
                # width following the speed (a DEM snapshot's flow is noisy: its window mean is
                # what granrt compare counts rolls in).
                ax.streamplot(xg / H, zg / H, u, w, color="w", density=(min(4.0, 1.2 * W / H / 3), 1.2),
                              linewidth=0.4 + 1.6 * sp / sp.max(), arrowsize=0.6)
                ax.set_xlim(0, W / H)
                ax.set_ylim(0, H_grid / H)
                ax.set_xlabel(f"x / H (-)      [streamlines of the transverse flow (u, w), max {sp.max():.3g} m/s]")
        if u is None or w is None:
            ax.set_xlabel("x / H (-)")
        ax.set_ylabel("z / H (-)")
        ax.set_title(f"c(x, z) {label}, t = {t:.3g} s — {title}", fontsize=10)
        save(fig, os.path.join(figs, fname))

    if len(snap_t) > 0:
        if onset is not None:
            snapshot(int(np.argmin(np.abs(snap_t - onset))), "at onset", "c_onset.png")
        snapshot(len(snap_t) - 1, "final", "c_final.png")

        # Reduced-density profiles at up to 5 times.
        picks = sorted(set(np.linspace(0, len(snap_t) - 1, min(5, len(snap_t))).astype(int)))
        profiles = []
        for i in picks:
            p = os.path.join(run, "fields", f"{i:06d}.h5")
            if not os.path.exists(p):  # a run directory kept without its field snapshots
                continue
            with h5py.File(p, "r") as f:
                if "rho_star" in f:
                    profiles.append((float(f.attrs["time"]), f["rho_star"][()].mean(axis=1)))
        if profiles:
            fig, ax = plt.subplots(figsize=(4.5, 5))
            for t, r in profiles:
                ax.plot(r, zg / H, label=f"t = {t:.3g} s")
            ax.set_xlabel("reduced density $\\rho^* = \\rho/\\rho_s$ (-)")
            ax.set_ylabel("z / H (-)")
            ax.set_title(f"$\\rho^*(z)$ — {name}", fontsize=9)
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
            save(fig, os.path.join(figs, "rho_profiles.png"))

    if "t" in ts and "vrms" in ts:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.semilogy(ts["t"], np.maximum(ts["vrms"], 1e-12), label="rms transverse speed")
        if "max_transverse_speed" in ts:
            ax.semilogy(ts["t"], np.maximum(ts["max_transverse_speed"], 1e-12), label="max transverse speed")
        if "mean_downslope_speed" in ts:
            ax.semilogy(ts["t"], np.maximum(ts["mean_downslope_speed"], 1e-12), label="mean downslope speed")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("speed (m/s)")
        ax.set_title(f"Velocities — {title}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, os.path.join(figs, "velocity.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
