#!/usr/bin/env python3
"""Figures of one `granrt stability` run directory.

usage: plot_stability.py RUN_DIR

Reads RUN_DIR/stability.h5 and summary.json, writes RUN_DIR/figures/:
  sigma_k.png        sigma(k) at several frozen times (x: wavelength / H)
  sigma_kt.png       heat map sigma(lambda / H, t) with lambda_max(t) and the predicted onset
  growth.png         sigma_max(t), lambda_max(t)/H, base-state SI(t), accumulated growth vs ln(A_onset/A_noise)
  eigenfunction.png  leading mode at the onset (or at the largest growth rate): c'(x, z) over
                     one wavelength with streamlines of psi', and the profiles c^(z), |Psi(z)|, c0(z)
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
    with h5py.File(os.path.join(run, "stability.h5"), "r") as h:
        H = float(h.attrs["H"])
        t = h["t"][()]
        k = h["k"][()]
        sig = h["sigma"][()]
        smax = h["sigma_max"][()]
        lmax = h["lambda_max_over_H"][()]
        si = h["si"][()]
        G = h["accumulated_growth"][()]
        z = h["z"][()]
        c0 = h["base/c"][()]
        cre, cim = h["mode/c_re"][()], h["mode/c_im"][()]
        pre, pim = h["mode/psi_re"][()], h["mode/psi_im"][()]
        kmax = h["k_max"][()]
        onset = float(h.attrs["onset_time_s"])
        noise = float(h.attrs["noise_amplitude"])
        thr = float(h.attrs["onset_threshold"])
    name = summary.get("case", os.path.basename(run.rstrip("/")))
    lam = 2 * np.pi / (k * H)
    nt = len(t)

    # sigma(k) curves
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    sel = sorted(set(np.linspace(0, nt - 1, min(nt, 6)).round().astype(int)))
    for j in sel:
        ax.semilogx(lam[j], sig[j], label=f"t = {t[j]:.3g} s")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(r"wavelength $\lambda / H$")
    ax.set_ylabel(r"growth rate $\sigma$ (1/s)")
    ax.set_title(f"{name}: dispersion relation")
    ax.legend(fontsize=8)
    save(fig, os.path.join(figs, "sigma_k.png"))

    # sigma(k, t) heat map
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if nt > 1:
        vmax = max(np.abs(sig).max(), 1e-30)
        pc = ax.pcolormesh(t, lam[0], sig.T, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="nearest")
        fig.colorbar(pc, ax=ax, label=r"$\sigma$ (1/s)")
        ax.plot(t, lmax, "k-", lw=1.2, label=r"$\lambda_{max}$")
        ax.contour(t, lam[0], sig.T, levels=[0.0], colors="k", linewidths=0.6, linestyles="--")
        if onset >= 0:
            ax.axvline(onset, color="g", lw=1.0, label="predicted onset")
        ax.set_yscale("log")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(r"$\lambda / H$")
        ax.legend(fontsize=8, loc="upper right")
    else:
        ax.text(0.5, 0.5, "one frozen time only", ha="center")
    ax.set_title(f"{name}: $\\sigma(\\lambda, t)$")
    save(fig, os.path.join(figs, "sigma_kt.png"))

    # growth summary
    fig, axs = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    axs[0, 0].plot(t, smax, "o-", ms=3)
    axs[0, 0].axhline(0, color="k", lw=0.6)
    axs[0, 0].set_ylabel(r"$\sigma_{max}$ (1/s)")
    axs[0, 1].plot(t, lmax, "o-", ms=3)
    axs[0, 1].set_ylabel(r"$\lambda_{max} / H$")
    axs[1, 0].plot(t, si, "o-", ms=3)
    axs[1, 0].set_ylabel("SI (base state)")
    axs[1, 1].plot(t, G, "o-", ms=3, label=r"$\int \sigma_{max} dt$")
    axs[1, 1].axhline(np.log(thr / noise), color="r", lw=0.8, label=r"$\ln(A_{onset}/A_{noise})$")
    axs[1, 1].legend(fontsize=8)
    for a in axs.flat:
        if onset >= 0:
            a.axvline(onset, color="g", lw=0.8)
    axs[1, 0].set_xlabel("t (s)")
    axs[1, 1].set_xlabel("t (s)")
    fig.suptitle(f"{name}: fastest mode over time" + (f" (onset {onset:.3g} s)" if onset >= 0 else " (no onset)"))
    save(fig, os.path.join(figs, "growth.png"))

    # leading eigenfunction
    j = int(np.argmin(np.abs(t - onset))) if onset >= 0 else int(np.argmax(smax))
    kk = kmax[j]
    x = np.linspace(0, 2 * np.pi / kk, 121)
    X, Z = np.meshgrid(x, z)
    ph = np.exp(1j * kk * X)
    cfield = np.real((cre[j] + 1j * cim[j])[:, None] * ph)
    psi = np.real((pre[j] + 1j * pim[j])[:, None] * ph)
    fig, axs = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [2.2, 1]})
    pc = axs[0].pcolormesh(X / H, Z / H, cfield, cmap="RdBu_r", shading="auto", vmin=-1, vmax=1)
    axs[0].contour(X / H, Z / H, psi, levels=12, colors="k", linewidths=0.6)
    fig.colorbar(pc, ax=axs[0], label="c' (max |c^| = 1)")
    axs[0].set_xlabel("x / H")
    axs[0].set_ylabel("z / H")
    axs[0].set_title(f"leading mode at t = {t[j]:.3g} s, $\\lambda/H$ = {lmax[j]:.3g}, $\\sigma$ = {smax[j]:.3g}/s")
    axs[0].set_aspect("equal")
    amp = np.hypot(pre[j], pim[j])
    axs[1].plot(np.hypot(cre[j], cim[j]), z / H, label="|c^|")
    axs[1].plot(amp / max(amp.max(), 1e-300), z / H, label="|Psi| (scaled)")
    axs[1].plot(c0[j], z / H, "k--", label="c0")
    axs[1].set_xlabel("amplitude")
    axs[1].legend(fontsize=8)
    save(fig, os.path.join(figs, "eigenfunction.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
