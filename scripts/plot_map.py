#!/usr/bin/env python3
"""Figures of one `granrt map` output directory (linear or nonlinear method).

usage: plot_map.py MAP_DIR

Reads MAP_DIR/map.h5 (written by continuum/src/maps/instability_map.cpp):
  /axis0[, /axis1]  varied values (attribute "key")
  /ok, /unstable, /onset_time_s (-1 = none), /wavelength_over_H (-1 = none),
  /growth_rate_max_per_s        arrays of shape (n1, n0) for 2D maps (slowest first), (n0,) for 1D
and writes MAP_DIR/figures/:
  2D: growth_rate.png, onset_time.png, wavelength.png — heat maps with the stability boundary
      (contour unstable = 1/2) drawn and failed points hatched/marked;
  1D: map_1d.png — growth rate, onset time and wavelength against the varied key, unstable
      points filled, the boundary (sign change of unstable) marked.
Needs Debian's python3-matplotlib and python3-h5py.
"""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from granrt_plot import plt, save  # noqa: E402




def attr(ds, name):
    v = ds.attrs[name]
    return v.decode() if isinstance(v, bytes) else str(v)


def main(d):
    figs = os.path.join(d, "figures")
    os.makedirs(figs, exist_ok=True)
    with h5py.File(os.path.join(d, "map.h5"), "r") as h:
        method = attr(h, "method") if "method" in h.attrs else "?"
        ax0 = h["axis0"][()]
        key0 = attr(h["axis0"], "key")
        two = "axis1" in h
        if two:
            ax1 = h["axis1"][()]
            key1 = attr(h["axis1"], "key")
        ok = h["ok"][()].astype(bool)
        uns = h["unstable"][()]
        onset = h["onset_time_s"][()]
        wl = h["wavelength_over_H"][()]
        gr = h["growth_rate_max_per_s"][()]
    onset = np.where(onset < 0, np.nan, onset)
    wl = np.where(wl < 0, np.nan, wl)
    gr = np.where(ok, gr, np.nan)
    fields = [("growth_rate", gr, r"max growth rate $\sigma_{max}$ (1/s)", "RdBu_r"),
              ("onset_time", onset, "predicted onset time (s)", "viridis_r"),
              ("wavelength", wl, r"wavelength at onset $\lambda / H$", "viridis")]
    if two:
        X, Y = np.meshgrid(ax0, ax1)
        for name, f, label, cmap in fields:
            fig, ax = plt.subplots(figsize=(6.4, 4.8))
            kw = {}
            if name == "growth_rate" and np.isfinite(f).any():
                v = np.nanmax(np.abs(f))
                kw = dict(vmin=-v, vmax=v)
            pc = ax.pcolormesh(X, Y, f, cmap=cmap, shading="nearest", **kw)
            fig.colorbar(pc, ax=ax, label=label)
            if len(ax0) > 1 and len(ax1) > 1 and uns.min() < 0.5 < uns.max():
                ax.contour(X, Y, uns, levels=[0.5], colors="k", linewidths=1.5)
            if (~ok).any():
                ax.plot(X[~ok], Y[~ok], "kx", ms=4, label="failed point")
                ax.legend(fontsize=8, loc="upper right")
            ax.set_xlabel(key0)
            ax.set_ylabel(key1)
            ax.set_title(f"{label} ({method}); black line: stability boundary")
            save(fig, os.path.join(figs, name + ".png"))
    else:
        fig, axs = plt.subplots(3, 1, figsize=(6.4, 8), sharex=True)
        for a, (name, f, label, _) in zip(axs, fields):
            a.plot(ax0, f, "-", color="0.5")
            u = (uns > 0.5) & ok
            a.plot(ax0[u], f[u], "o", color="C3", ms=4, label="unstable")
            a.plot(ax0[~u & ok], f[~u & ok], "o", mfc="none", color="C0", ms=4, label="stable")
            a.set_ylabel(label, fontsize=8)
            for j in range(len(ax0) - 1):
                if ok[j] and ok[j + 1] and uns[j] != uns[j + 1]:
                    a.axvline(0.5 * (ax0[j] + ax0[j + 1]), color="k", ls="--", lw=1)
        if name == "wavelength":
            pass
        axs[0].axhline(0, color="k", lw=0.5)
        axs[0].legend(fontsize=8)
        if (~ok).any():
            for a in axs:
                for x in ax0[~ok]:
                    a.axvline(x, color="r", lw=0.5, alpha=0.5)
        axs[-1].set_xlabel(key0)
        axs[0].set_title(f"instability map ({method}); dashed: stability boundary, red: failed points")
        save(fig, os.path.join(figs, "map_1d.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
