#!/usr/bin/env python3
"""Figures for `granrt compare`: several runs of one case side by side.

usage: plot_compare.py COMPARE_DIR [--time t|strain]
Reads COMPARE_DIR/runs.txt (one run directory per line; the first is the reference) and
COMPARE_DIR/compare.json (the summaries). Writes into COMPARE_DIR/figures/:

  compare_si.png         SI(t) and lateral rms A(t) overlaid (incomplete runs dashed)
  compare_spacetime.png  space-time diagrams c_bar(x, t) side by side, one colour scale
  compare_modes.png      amplitudes A_m(t) of the lateral modes of c_bar(x, t) (log scale):
                         each run's dominant mode solid, the next strongest dashed (modes.csv)
  compare_fields.png     c(x, z) with transverse velocity (u, w) arrows at matched times: the
                         reference run's onset, SI peak and end (each run's nearest snapshot)
  compare_profiles.png   horizontally averaged c(z) and rho*(z) at the same times
  compare_rolls.png      windowed roll strength along each run (rolls.csv, written by granrt
                         compare): the strongest candidate roll of the window-averaged flow
                         (filled where it counts as a roll) against 5 times its noise (dashed)
  compare_surface.png    the free surface over the bands (rolls.csv, free_surface.hpp): the band
                         dip (surface over large-rich minus over small-rich columns) along each run
                         with twice its standard error; and h(x) - <h> beside c_bar(x) - <c_bar>
                         at the reference's end (snapshots holding /surface_height)

--time strain: the time axes show the accumulated base strain gamma(t) = int_0^t U(t')/H dt'
(U the mean downslope speed, H the flow depth): stiffness and rheology errors change the clock
of a run, not its sequence, and strain compares the sequence.
"""
import glob
import json
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def load(run):
    r = {"dir": run, "name": os.path.basename(os.path.normpath(run))}
    with h5py.File(os.path.join(run, "data.h5"), "r") as h:
        r["solver"] = text(h.attrs.get("solver", "?"))
        ts = h["timeseries"]
        r["t"] = ts["t"][()]
        r["si"] = ts["si"][()]
        # A stability run predicts A(t) as the seeded amplitude grown by the linear growth.
        r["A"] = ts["lateral_rms"][()] if "lateral_rms" in ts else ts["linear_amplitude"][()]
        r["U"] = ts["mean_downslope_speed"][()] if "mean_downslope_speed" in ts else None
        r["H"] = float(h["grid"].attrs["H"])
        r["W"] = float(h["grid"].attrs["W"])
        if "spacetime" in h:
            r["st_t"] = h["spacetime/t"][()]
            r["st_c"] = h["spacetime/c_bar"][()]
    r["fields"] = []
    for fp in sorted(glob.glob(os.path.join(run, "fields", "*.h5"))):
        with h5py.File(fp, "r") as f:
            r["fields"].append((float(f.attrs["time"]), fp))
    return r


def strain_of(r):
    """Accumulated base strain at the run's output times (trapezoid rule)."""
    if r["U"] is None:
        return None
    g = np.concatenate([[0.0], np.cumsum(0.5 * (r["U"][1:] + r["U"][:-1]) * np.diff(r["t"]))]) / r["H"]
    return g


def axis(r, t, mode):
    if mode != "strain":
        return np.asarray(t)
    g = strain_of(r)
    if g is None:
        return np.asarray(t)
    return np.interp(t, r["t"], g)


def save(fig, out, name):
    p = os.path.join(out, "figures", name)
    fig.savefig(p + ".tmp.png", dpi=110, bbox_inches="tight")
    os.replace(p + ".tmp.png", p)
    plt.close(fig)


def main(out, mode):
    with open(os.path.join(out, "runs.txt")) as f:
        runs = [load(l.strip()) for l in f if l.strip()]
    summ = json.load(open(os.path.join(out, "compare.json")))["runs"]
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    xlabel = "accumulated base strain (-)" if mode == "strain" else "t (s)"

    # SI(t), A(t)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for r, s in zip(runs, summ):
        ls = "-" if s.get("complete", True) else "--"
        lab = "%s (%s%s)" % (r["name"], r["solver"], "" if s.get("complete", True) else ", incomplete")
        x = axis(r, r["t"], mode)
        a1.plot(x, r["si"], ls, label=lab)
        a2.semilogy(x, np.maximum(r["A"], 1e-8), ls)
    a1.set_ylabel("SI (-)")
    a2.set_ylabel("lateral rms A (-)")
    a2.set_xlabel(xlabel)
    a1.legend(fontsize=8)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    save(fig, out, "compare_si.png")

    # Space-time diagrams on one colour scale
    have = [r for r in runs if "st_c" in r and len(r["st_t"])]
    if have:
        lo = min(float(np.min(r["st_c"])) for r in have)
        hi = max(float(np.max(r["st_c"])) for r in have)
        fig, axs = plt.subplots(1, len(have), figsize=(4 * len(have), 4), squeeze=False, sharey=True)
        for a, r in zip(axs[0], have):
            x = (np.arange(r["st_c"].shape[1]) + 0.5) / r["st_c"].shape[1] * r["W"] / r["H"]
            y = axis(r, r["st_t"], mode)
            im = a.pcolormesh(x, y, r["st_c"], vmin=lo, vmax=hi, cmap="viridis", shading="auto")
            a.set_title("%s (%s)" % (r["name"], r["solver"]), fontsize=9)
            a.set_xlabel("x / H")
        axs[0][0].set_ylabel(xlabel)
        fig.colorbar(im, ax=axs[0].tolist(), label="depth-averaged c")
        save(fig, out, "compare_spacetime.png")

    # Lateral mode amplitudes (modes.csv, written by granrt compare)
    mpath = os.path.join(out, "modes.csv")
    if os.path.exists(mpath):
        import csv
        rows = list(csv.DictReader(open(mpath)))
        fig, a = plt.subplots(figsize=(7, 4.5))
        for k, (r, s_) in enumerate(zip(runs, summ)):
            mine = [w for w in rows if w["run"] == s_["run_dir"]]
            if not mine:
                continue
            by = {}
            for w in mine:
                by.setdefault(int(w["m"]), []).append((float(w["t_s"]), float(w["amplitude"])))
            last = sorted(by, key=lambda m: by[m][-1][1], reverse=True)[:2]
            col = "C%d" % k
            for style, m in zip(("-", "--"), last):
                tt, aa = np.array(by[m]).T
                lam = float(next(w["lambda_over_H"] for w in mine if int(w["m"]) == m))
                a.semilogy(axis(r, tt, mode), np.maximum(aa, 1e-8), style, color=col,
                           label="%s (%s): m = %d, λ = %.2f H" % (r["name"], r["solver"], m, lam))
        a.set_xlabel(xlabel)
        a.set_ylabel("mode amplitude of c_bar (-)")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
        save(fig, out, "compare_modes.png")

    # Windowed roll strength against its noise (rolls.csv; the numbers come from granrt compare).
    rpath = os.path.join(out, "rolls.csv")
    if os.path.exists(rpath):
        import csv
        rows = list(csv.DictReader(open(rpath)))
        fig, a = plt.subplots(figsize=(7, 4.5))
        k = float(json.load(open(os.path.join(out, "compare.json")))["convection"][0].get("noise_factor", 5))
        drawn = False
        for n, (r, s_) in enumerate(zip(runs, summ)):
            mine = [w for w in rows if w["run"] == s_["run_dir"]]
            if not mine:
                continue
            tt = np.array([float(w["t_s"]) for w in mine])
            st = np.array([float(w["strongest_candidate_m2_s"]) for w in mine])
            nz = np.array([float(w["strongest_candidate_noise_m2_s"]) for w in mine])
            counted = np.array([w["roll_count"] not in ("", "0") for w in mine])
            col = "C%d" % n
            x = axis(r, tt, mode)
            a.semilogy(x, np.maximum(st, 1e-12), ".-", color=col, label="%s (%s): strongest candidate" % (r["name"], r["solver"]))
            a.semilogy(x, np.maximum(k * nz, 1e-12), "_--", color=col, label="%g x its noise" % k)
            a.semilogy(x[counted], np.maximum(st[counted], 1e-12), "o", color=col, ms=4)
            drawn = True
        if drawn:
            a.set_xlabel(xlabel)
            a.set_ylabel("|psi| of the roll (m^2/s)")
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
            save(fig, out, "compare_rolls.png")
        else:
            plt.close(fig)

    # The free surface over the bands (band dip from rolls.csv; profiles from the snapshots).
    if os.path.exists(rpath):
        rows = list(csv.DictReader(open(rpath)))
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
        drawn = False
        for n, (r, s_) in enumerate(zip(runs, summ)):
            mine = [w for w in rows if w["run"] == s_["run_dir"] and w.get("surface_band_dip_m", "") != ""]
            if not mine:
                continue
            tt = np.array([float(w["t_s"]) for w in mine])
            dip = np.array([float(w["surface_band_dip_m"]) for w in mine])
            se = np.array([float(w["surface_band_dip_standard_error_m"] or 0) for w in mine])
            a.errorbar(axis(r, tt, mode), 1e3 * dip, yerr=2e3 * se, fmt=".-", color="C%d" % n, capsize=2,
                       label="%s (%s)" % (r["name"], r["solver"]))
            drawn = True
        t_end = summ[0].get("t_last_s")
        b2 = None
        for n, r in enumerate(runs):
            snaps = r["fields"]
            if t_end is None or not snaps:
                continue
            tf, fp = min(snaps, key=lambda e: abs(e[0] - float(t_end)))
            with h5py.File(fp, "r") as f:
                if "surface_height" not in f or "phi" not in f:
                    continue
                h = f["surface_height"][()]
                c, phi = f["c"][()], f["phi"][()]
            cb = (c * phi).sum(axis=0) / np.maximum(phi.sum(axis=0), 1e-30)
            x = (np.arange(h.size) + 0.5) / h.size
            b.plot(x, 1e3 * (h - h.mean()), color="C%d" % n, label="%s h - <h> (t = %.3g s)" % (r["name"], tf))
            b2 = b2 or b.twinx()
            b2.plot(x, cb - cb.mean(), ":", color="C%d" % n)
            drawn = True
        if drawn:
            a.axhline(0, color="k", lw=0.5)
            a.set_xlabel(xlabel)
            a.set_ylabel("band dip (mm; < 0: dips over large bands)")
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
            b.set_xlabel("x / W")
            b.set_ylabel("surface height - mean (mm), solid")
            if b2 is not None:
                b2.set_ylabel("c_bar - mean (dotted)")
            b.grid(alpha=0.3)
            b.legend(fontsize=7)
            save(fig, out, "compare_surface.png")
        else:
            plt.close(fig)

    # Matched times: the reference's onset, SI peak and end.
    ref = summ[0]
    times = []
    for key, lab in (("onset_time_s", "onset"), ("si.t_max_s", "SI peak"), ("t_last_s", "end")):
        v = ref
        for k in key.split("."):
            v = v.get(k) if isinstance(v, dict) else None
        if v is not None:
            times.append((lab, float(v)))
    with_fields = [r for r in runs if r["fields"]]
    if times and with_fields:
        fig, axs = plt.subplots(len(with_fields), len(times), figsize=(4.2 * len(times), 2.2 * len(with_fields) + 0.6),
                                squeeze=False)
        pfig, paxs = plt.subplots(1, 2, figsize=(9, 4))
        for i, r in enumerate(with_fields):
            for j, (lab, t) in enumerate(times):
                tf, fp = min(r["fields"], key=lambda e: abs(e[0] - t))
                with h5py.File(fp, "r") as f:
                    c = f["c"][()]
                    u = f["u"][()] if "u" in f else None
                    w = f["w"][()] if "w" in f else None
                    rho = f["rho_star"][()] if "rho_star" in f else None
                nz, nx = c.shape
                a = axs[i][j]
                a.imshow(c, origin="lower", extent=[0, r["W"] / r["H"], 0, 1], vmin=0, vmax=1, cmap="viridis",
                         aspect="auto")
                if u is not None and w is not None:
                    sx, sz = max(1, nx // 24), max(1, nz // 8)
                    X, Z = np.meshgrid((np.arange(nx) + 0.5) / nx * r["W"] / r["H"], (np.arange(nz) + 0.5) / nz)
                    a.quiver(X[::sz, ::sx], Z[::sz, ::sx], u[::sz, ::sx], w[::sz, ::sx], color="w", width=0.003)
                a.set_title("%s, %s: t = %.1f s" % (r["name"], lab, tf), fontsize=8)
                if j == 0:
                    a.set_ylabel("z / H")
                if lab == "end":
                    z = (np.arange(nz) + 0.5) / nz
                    paxs[0].plot(np.mean(c, axis=1), z, label="%s t = %.1f s" % (r["name"], tf))
                    if rho is not None:
                        paxs[1].plot(np.mean(rho, axis=1), z, label=r["name"])
        save(fig, out, "compare_fields.png")
        paxs[0].set_xlabel("horizontally averaged c")
        paxs[1].set_xlabel("rho* (horizontal mean)")
        for a in paxs:
            a.set_ylabel("z / H")
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        pfig.suptitle("profiles at the end of each run's matched time", fontsize=9)
        save(pfig, out, "compare_profiles.png")


if __name__ == "__main__":
    args = sys.argv[1:]
    mode = "t"
    if "--time" in args:
        i = args.index("--time")
        mode = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1 or mode not in ("t", "strain"):
        sys.exit(__doc__)
    main(args[0], mode)
