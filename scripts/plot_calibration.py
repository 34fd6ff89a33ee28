#!/usr/bin/env python3
"""Figures of a granrt calibration (granrt calibrate ... --out FILE.toml).

usage: plot_calibration.py FIG_DIR

Reads FIG_DIR/fits.json (written by granrt calibrate next to FILE.toml as
FILE-figures/) and writes, in FIG_DIR, data points with error bars and the fitted
curve of every fit:
  mu_of_i.png       mu = tau/p against I (log axis; chute and plane-shear points) with
                    mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1) and the Jop et al. 2006 curve
  packing.png       phi against c (colour: I) with phi(c) at I_ref; rho*(c) per density ratio (data shifted to I_ref)
  diffusion.png     var/d_bar^2 against 2 gammadot tau with slope kappa, for x and z
  segregation.png   S = w_s / (gammadot l) against c per material with the chosen law
  segregation_laws.png  AICc of every candidate law (rejected ones listed)
  viscosity.png     transverse shear rate against tau_xz / eta_secant with slope 1/factor (forced runs only)
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)  # never a half-written PNG under the final name


def wrap(text, width=90):
    words, lines, cur = text.split(" "), [], ""
    for w in words:
        if len(cur) + len(w) + 1 > width:
            lines.append(cur)
            cur = w
        else:
            cur = (cur + " " + w).strip()
    lines.append(cur)
    return "\n".join(lines)


# Literature reference drawn with the fit: Jop, Forterre & Pouliquen (2006), glass beads
# (the values of calibration/default.toml).
JOP2006 = (0.383, 0.643, 0.279)


def plot_mu(d, out):
    m = d["mu_of_i"]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    I, mu, err = m["I"], m["mu"], m["mu_err"]
    shear = m.get("shear_cell", [0] * len(I))
    for kind, marker, name in ((0, "o", "chute core layers"), (1, "s", "plane-shear core layers")):
        idx = [k for k in range(len(I)) if int(shear[k]) == kind]
        if idx:
            ax.errorbar([I[k] for k in idx], [mu[k] for k in idx], yerr=[err[k] for k in idx], fmt=marker, ms=3,
                        capsize=2, label="DEM " + name)
    ax.plot(m["curve_I"], m["curve_mu"], "-", label="fit mu(I)")
    ms, m2, i0 = JOP2006
    ax.plot(m["curve_I"], [ms + (m2 - ms) / (i0 / x + 1) for x in m["curve_I"]], "--", color="gray",
            label="Jop et al. 2006 (glass beads)")
    ax.set_xscale("log")
    ax.set_xlabel("inertial number I")
    ax.set_ylabel("mu = tau / p")
    ax.legend(fontsize=7)
    ax.set_title(wrap(m["label"]), fontsize=7)
    save(fig, os.path.join(out, "mu_of_i.png"))


def plot_packing(d, out):
    p = d["packing"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    sc = a1.scatter(p["c"], p["phi"], c=p["I"], s=12, cmap="viridis", zorder=3)
    a1.errorbar(p["c"], p["phi"], yerr=p["phi_err"], fmt="none", ecolor="0.6", capsize=2, zorder=2)
    a1.plot(p["curve_c"], p["curve_phi"], "k-", label="phi(c) at I_ref = %.3g" % p["I_ref"])
    fig.colorbar(sc, ax=a1, label="I")
    a1.set_xlabel("c (large-particle concentration)")
    a1.set_ylabel("solid fraction phi")
    a1.legend(fontsize=8)
    a1.set_title(wrap(p["label"], 60), fontsize=7)
    # measured rho* = phi_small + R_rho phi_large, shifted to I_ref with the fitted dilatancy
    # slope: rho* + phi_I (I_ref - I)(1 - c + R_rho c), coloured by density ratio like the curves
    rs, c, I, R = (np.array(p[k]) for k in ("rho_star", "c", "I", "density_ratio"))
    rs_ref = rs + p["phi_I"] * (p["I_ref"] - I) * (1 - c + R * c)
    for i, cur in enumerate(p["curve_rho_star"]):
        col = "C%d" % i
        sel = (rs > 0) & (np.abs(R - cur["density_ratio"]) < 1e-9)
        if sel.any():
            a2.plot(c[sel], rs_ref[sel], "o", ms=3, color=col, label="DEM at I_ref, R_rho = %g" % cur["density_ratio"])
        a2.plot(p["curve_c"], cur["rho_star"], "-", color=col, label="fit, R_rho = %g" % cur["density_ratio"])
    a2.set_xlabel("c")
    a2.set_ylabel("rho* = rho / rho_small at I_ref")
    a2.legend(fontsize=8)
    save(fig, os.path.join(out, "packing.png"))


def plot_diffusion(d, out):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, key in zip(axes, ("kappa_x", "kappa_z")):
        k = d[key]
        X = np.array(k["X"])
        ax.errorbar(X, k["y"], yerr=k["y_err"], fmt="o", ms=2, alpha=0.5, capsize=1, label="DEM layers x outputs")
        xs = np.linspace(0, X.max() * 1.05 if X.size else 1, 50)
        ax.plot(xs, k["kappa"] * xs + k["b"], "k-", label="%s = %.4g" % (key, k["kappa"]))
        ax.set_xlabel("2 |gammadot| tau")
        ax.set_ylabel("var / d_bar^2")
        ax.legend(fontsize=8)
        ax.set_title(wrap(k["label"], 60), fontsize=7)
    save(fig, os.path.join(out, "diffusion.png"))


def plot_segregation(d, out):
    s = d["segregation"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for i, g in enumerate(s["groups"]):
        col = "C%d" % i
        # bin the samples in c (10 bins): weighted means with their standard errors
        c, S, e = np.array(g["c"]), np.array(g["S"]), np.array(g["S_err"])
        ax.plot(c, S, ".", color=col, alpha=0.15, ms=2)
        edges = np.linspace(0, 1, 11)
        bc, bm, be = [], [], []
        for lo, hi in zip(edges[:-1], edges[1:]):
            sel = (c >= lo) & (c < hi)
            if sel.sum() == 0:
                continue
            w = 1.0 / e[sel] ** 2
            bc.append(0.5 * (lo + hi))
            bm.append((w * S[sel]).sum() / w.sum())
            be.append(1.0 / np.sqrt(w.sum()))
        ax.errorbar(bc, bm, yerr=be, fmt="o", color=col, capsize=2,
                    label="DEM R_d = %g, R_rho = %g" % (g["size_ratio"], g["density_ratio"]))
        ax.plot(g["curve_c"], g["curve_S"], "-", color=col)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("c")
    ax.set_ylabel("S = w_s / (gammadot l)")
    ax.legend(fontsize=7)
    ax.set_title(wrap("chosen law %s: %s" % (s["law"], s["label"]), 80), fontsize=7)
    save(fig, os.path.join(out, "segregation.png"))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ok = [c for c in s["candidates"] if c["ok"]]
    ax.barh([c["law"] for c in ok], [c["aicc"] - min(x["aicc"] for x in ok) for c in ok])
    ax.set_xlabel("AICc - min AICc (0 = chosen)")
    rej = [c["law"] for c in s["candidates"] if not c["ok"]]
    if rej:
        ax.set_title("rejected: " + ", ".join(rej), fontsize=7)
    save(fig, os.path.join(out, "segregation_laws.png"))


def plot_viscosity(d, out):
    v = d.get("viscosity")
    if not v:
        return
    fig, ax = plt.subplots(figsize=(5, 4.2))
    X = np.array(v["X"])
    ax.errorbar(X, v["gammadot_x"], yerr=v["gammadot_x_err"], fmt="o", ms=3, capsize=2, label="DEM core layers")
    xs = np.linspace(0, X.max() * 1.05 if X.size else 1, 20)
    ax.plot(xs, xs / v["factor"], "k-", label="factor = %.3f +- %.3f" % (v["factor"], v["factor_err"]))
    ax.plot(xs, xs, "k:", label="secant viscosity (factor 1)")
    ax.set_xlabel("tau_xz / eta_secant (1/s)")
    ax.set_ylabel("transverse shear rate d<v_x>/dz (1/s)")
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "viscosity.png"))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "fits.json")) as f:
        d = json.load(f)
    # A calibration with --fit has only the closures it fitted.
    if "mu_of_i" in d:
        plot_mu(d, out)
    if "packing" in d:
        plot_packing(d, out)
    if "kappa_z" in d:
        plot_diffusion(d, out)
    if "segregation" in d:
        plot_segregation(d, out)
    plot_viscosity(d, out)


if __name__ == "__main__":
    main()
