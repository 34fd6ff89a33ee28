#!/usr/bin/env python3
"""Figures of one `granrt channel` run directory (docs/channel.md).

usage: plot_channel.py RUN_DIR

Reads RUN_DIR/data.h5 (/channel/y, /channel/c_surface, /spacetime/c_bar, /timeseries, grid),
the fields/NNNNNN.h5 stations and summary.json, and writes RUN_DIR/figures/:
  plan_view.png    surface concentration c(x, z = H) along the channel, seen from above
                   (y downstream to the right, x across): the experimentalist's picture
  along.png        SI(y) and the lateral rms A(y) of c_bar with the three downstream positions
  cbar.png         depth-averaged concentration c_bar(x, y)
  stations.png     c(x, z) with the transverse velocity at six stations along the channel
Needs Debian's python3-matplotlib and python3-h5py.
"""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from granrt_plot import figures_dir, plt, read_summary, save  # noqa: E402

POSITIONS = [("segregation_y_m", "SI half-way", "tab:blue"), ("onset_y_m", "onset", "tab:red"),
             ("bands_y_m", "bands", "tab:green")]


def lookup(summary, dotted, default=None):
    """summary.json member by dotted name ("channel.velocity" is summary["channel"]["velocity"])."""
    v = summary
    for part in dotted.split("."):
        if not isinstance(v, dict) or part not in v:
            return default
        v = v[part]
    return v


def mark_positions(ax, summary, scale, vertical=True):
    for key, label, colour in POSITIONS:
        y = summary.get(key)
        if y is not None:
            (ax.axvline if vertical else ax.axhline)(y / scale, color=colour, ls="--", lw=1,
                                                      label=f"{label} y = {y / scale:.3g}")


def main(run):
    figs = figures_dir(run)
    summary = read_summary(run)
    with h5py.File(os.path.join(run, "data.h5"), "r") as h:
        name = h.attrs.get("case_name", "?")
        name = name.decode() if isinstance(name, bytes) else name
        W = float(h["grid"].attrs["W"])
        H = float(h["grid"].attrs["H"])
        xg = h["grid/x"][()]
        zg = h["grid/z"][()]
        y = h["channel/y"][()]
        surf = h["channel/c_surface"][()]
        cbar = h["spacetime/c_bar"][()]
        ts = {k: h["timeseries"][k][()] for k in h["timeseries"]}
    # Lengths in units of the flow depth H, the natural scale of the pattern.
    yH, xH = y / H, xg / H
    title = f"{name} (channel, v {lookup(summary, 'channel.velocity', '?')})"

    fig, ax = plt.subplots(figsize=(10, 3.2))
    m = ax.pcolormesh(yH, xH, surf.T, shading="nearest", cmap="viridis", vmin=0, vmax=1)
    mark_positions(ax, summary, H)
    ax.set_xlabel("y / H (downstream)")
    ax.set_ylabel("x / H (across)")
    ax.set_title(f"Surface concentration c(x, z = H) — plan view — {title}")
    fig.colorbar(m, ax=ax, label="c (large fraction)")
    ax.legend(loc="upper left", fontsize=7)
    save(fig, os.path.join(figs, "plan_view.png"))

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(yH, ts["si"], label="SI")
    ax.plot(yH, ts["lateral_rms"], label="lateral rms A of $\\bar c$")
    thr = summary.get("onset_threshold", 0.1)
    ax.axhline(thr, color="grey", ls=":", lw=1, label=f"onset threshold {thr:g}")
    mark_positions(ax, summary, H)
    ax.set_xlabel("y / H (downstream)")
    ax.set_ylabel("SI, A (-)")
    ax.set_title(f"Along the channel — {title}")
    ax.legend(fontsize=7)
    save(fig, os.path.join(figs, "along.png"))

    fig, ax = plt.subplots(figsize=(7, 4))
    m = ax.pcolormesh(xH, yH, cbar, shading="nearest", cmap="viridis")
    ax.set_xlabel("x / H")
    ax.set_ylabel("y / H (downstream)")
    ax.set_title(f"Depth-averaged $\\bar c(x, y)$ — {title}")
    fig.colorbar(m, ax=ax, label="$\\bar c$")
    save(fig, os.path.join(figs, "cbar.png"))

    n = len(y)
    picks = sorted(set(np.linspace(0, n - 1, 6).round().astype(int)))
    fig, axes = plt.subplots(len(picks), 1, figsize=(8, 1.3 * len(picks) + 0.5), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, s in zip(axes, picks):
        with h5py.File(os.path.join(run, "fields", f"{s:06d}.h5"), "r") as f:
            c = f["c"][()]
            u, w = f["u"][()], f["w"][()]
        ax.pcolormesh(xH, zg / H, c, shading="nearest", cmap="viridis", vmin=0, vmax=1)
        step = max(1, len(xg) // 24)
        ax.quiver(xH[::step], zg / H, u[:, ::step], w[:, ::step], color="w", width=0.002)
        ax.set_ylabel("z / H")
        ax.set_title(f"y / H = {yH[s]:.3g}", fontsize=8)
        ax.set_aspect("equal")
    axes[-1].set_xlabel("x / H")
    fig.suptitle(f"c(x, z) at stations — {title}", fontsize=9)
    save(fig, os.path.join(figs, "stations.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
