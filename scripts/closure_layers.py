#!/usr/bin/python3
"""Layer-by-layer segregation and diffusion of a DEM closure column (docs/calibration.md §7).

    scripts/closure_layers.py DEM_RUN_DIR OUT_DIR [--steady T0 T1] [--calibration FILE.toml]

Reads the run's per-species layer history (data.h5 /layers, dem/layer_statistics.hpp) and writes
OUT_DIR/layers_steady.csv, one row per layer, averaged over the steady window (default: the last
40 % of the run):

  z_over_d        layer centre / d_small
  c, phi          large-grain volume concentration and solid fraction of the layer
  p_pa            mixture pressure (Pa); gammadot_s  |d v_y / dz| (1/s); inertial_number
  D_z             measured diffusivity normal to the bed (m^2/s): the within-species variance of
                  the z displacement over an output interval, pooled over both species, / (2 dt)
  kappa_z_local   D_z / (gammadot d_bar^2), the local diffusivity coefficient
  drift_rel       (1 - c)(w_l - w_small) (m/s): the large grains' drift relative to the mixture,
                  from the mean z displacements of the two species over each interval
  dcdz_per_d      dc/dz * d_small (central differences of the window-mean c)
  lambda_d        (dc/dz) / (c (1 - c)) * d_small: the local slope of logit c. At steady state the
                  net flux of large grains vanishes, w_s c (1 - c) = D dc/dz, so lambda = w_s / D:
                  the Péclet ratio of the closure, measured without fitting anything
  ws_balance      D_z lambda (m/s): the segregation velocity prefactor the balance implies
  ws_drift        drift_rel / (1 - c) (m/s): the same prefactor from the Lagrangian drift. The mean
                  displacement of grains binned by their starting layer is the drift of the
                  Fokker-Planck equation, not the net flux (an unbiased random walk in a gradient has
                  zero mean displacement), so at steady state ws_drift = ws_balance if the
                  continuum's flux w_s c (1 - c) - D dc/dz, with D the self-diffusivity, is right
  lambda_closure_d  the same ratio implied by the calibration file's laws, S(c) l / (kappa_z d_bar^2)
                  (fan/duan/asymmetric as continuum/closures/segregation_velocity.hpp, with the file's
                  length scale and pressure weakening), * d_small
  ratio           lambda_d / lambda_closure_d (1 = the closure reproduces the DEM's steady profile)

Two independent estimates of w_s per layer: ws_balance needs only the profile and D_z, ws_drift
only the species' drift; their agreement tests the form of the flux, not a coefficient.
"""
import argparse
import csv
import math
import os
import sys

import h5py
import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None


def case_value(text, section, key):
    sec = None
    for line in text.splitlines():
        s = line.split("#")[0].strip()
        if s.startswith("["):
            sec = s.strip("[]")
        elif "=" in s and sec == section and s.split("=")[0].strip() == key:
            return s.split("=", 1)[1].strip().strip('"')
    raise KeyError(section + "." + key)


def closure_lambda(cal, c, p, gammadot, size_ratio, density_ratio, d_small, rho_small, g):
    """w_s / D of the calibration's segregation and diffusion laws, transcribed from
    continuum/closures/segregation_velocity.hpp (keep the two in step):
    w_s = gammadot l [S_size(c) f_p - S_dens(c) f_p^dens] f_I, D = kappa_z gammadot d_bar^2."""
    seg, dif = cal["segregation"], cal["diffusion"]
    val = lambda e, d=0.0: float(seg[e]["value"]) if e in seg else d
    lnRd, lnRr = math.log(size_ratio), math.log(density_ratio)
    law = seg.get("law", "fan")
    size, dens = val("C_size") * lnRd, val("C_dens") * lnRr
    if law == "asymmetric":
        size *= math.exp(val("beta_size") * (c - 0.5))
        dens *= math.exp(val("beta_dens") * (c - 0.5))
    elif law == "duan":
        size += c * val("C_size_c") * lnRd
        dens += c * val("C_dens_c") * lnRr
    d_l = size_ratio * d_small
    d_bar = c * d_l + (1 - c) * d_small
    rho_p = rho_small * (1 - c + density_ratio * c)
    l = d_small if seg.get("length_scale", "d_small") == "d_small" else d_bar
    f_p = f_d = 1.0
    if seg.get("pressure_weakening", False):
        f_p = 1.0 / (1.0 + p / (val("C_p", 1.0) * rho_p * g * d_bar))
        f_d = 1.0 if seg.get("pressure_weakens", "both") == "size" else f_p
    f_i = 1.0
    if seg.get("inertial_dependence", False):
        I = gammadot * d_bar / math.sqrt(p / rho_p) if p > 0 and gammadot > 0 else (1e-3 if p > 0 else 10.0)
        f_i = (min(max(I, 1e-3), 10.0) / 0.1) ** (-val("n_I"))
    return (size * f_p - dens * f_d) * f_i * l / (float(dif["kappa_z"]["value"]) * d_bar * d_bar)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--steady", nargs=2, type=float, metavar=("T0", "T1"))
    ap.add_argument("--calibration", default=os.path.join(os.path.dirname(__file__), "..", "calibration", "study.toml"))
    a = ap.parse_args()
    case = open(os.path.join(a.run, "case.resolved.toml")).read()
    d = float(case_value(case, "material", "d_small"))
    rho_s = float(case_value(case, "material", "rho_small"))
    Rd = float(case_value(case, "material", "size_ratio"))
    Rr = float(case_value(case, "material", "density_ratio"))
    g = float(case_value(case, "geometry", "gravity"))
    with h5py.File(os.path.join(a.run, "data.h5"), "r") as f:
        L = f["layers"]
        t = L["t"][...]
        dt = L["interval_s"][...]
        z = L["z"][...]
        q = {grp + "/" + k: L[grp][k][...] for grp in ("all", "small", "large") for k in L[grp]}
    if len(t) < 4:
        sys.exit("closure_layers: %s has %d layer outputs (need 4)" % (a.run, len(t)))
    t0, t1 = a.steady if a.steady else (t[0] + 0.6 * (t[-1] - t[0]), t[-1])
    rows = [k for k in range(1, len(t)) if t0 - 1e-9 <= t[k - 1] and t[k] <= t1 + 1e-9 and dt[k] > 0]
    if len(rows) < 3:
        sys.exit("closure_layers: fewer than 3 outputs in the window [%g, %g] s" % (t0, t1))
    cal = None
    if tomllib and os.path.exists(a.calibration):
        with open(a.calibration, "rb") as fh:
            cal = tomllib.load(fh)
    nl = len(z)
    mean = lambda key: np.array([np.mean(q[key][rows, j]) for j in range(nl)])
    c = mean("all/c")
    phi = mean("all/phi")
    p = mean("all/p")
    gd = np.array([np.mean(np.abs(q["all/shear_rate"][rows, j])) for j in range(nl)])
    I = mean("all/inertial_number")
    # Pooled within-species z variance per interval -> D_z; drift of large relative to small.
    Dz = np.zeros(nl)
    drift = np.zeros(nl)
    for j in range(nl):
        ss = n = 0.0
        dl = []
        for k in rows:
            for sp in ("small", "large"):
                ng = q[sp + "/count"][k - 1, j]
                if ng < 2:
                    continue
                m = q[sp + "/dz_mean"][k, j]
                ss += ng * (q[sp + "/msd_z"][k, j] - m * m) / (2 * dt[k])
                n += ng
            if q["small/count"][k - 1, j] >= 1 and q["large/count"][k - 1, j] >= 1:
                cc = q["all/c"][k, j]
                dl.append((1 - cc) * (q["large/dz_mean"][k, j] - q["small/dz_mean"][k, j]) / dt[k])
        Dz[j] = ss / n if n > 0 else float("nan")
        drift[j] = np.mean(dl) if dl else float("nan")
    dcdz = np.gradient(c, z)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "layers_steady.csv")
    with open(path + ".tmp", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["z_over_d", "c", "phi", "p_pa", "gammadot_s", "inertial_number", "D_z", "kappa_z_local",
                    "drift_rel", "dcdz_per_d", "lambda_d", "ws_balance", "ws_drift", "lambda_closure_d", "ratio"])
        for j in range(nl):
            if phi[j] < 0.3:  # above the free surface
                continue
            d_bar = c[j] * Rd * d + (1 - c[j]) * d
            cc = min(max(c[j], 1e-9), 1 - 1e-9)
            lam = dcdz[j] / (cc * (1 - cc))
            lam_c = closure_lambda(cal, c[j], p[j], gd[j], Rd, Rr, d, rho_s, g) if cal else float("nan")
            kap = Dz[j] / (gd[j] * d_bar * d_bar) if gd[j] > 0 else float("nan")
            w.writerow(["%.3f" % (z[j] / d), "%.5f" % c[j], "%.5f" % phi[j], "%.4g" % p[j], "%.4g" % gd[j],
                        "%.4g" % I[j], "%.4g" % Dz[j], "%.4g" % kap, "%.4g" % drift[j], "%.4g" % (dcdz[j] * d),
                        "%.4g" % (lam * d), "%.4g" % (Dz[j] * lam), "%.4g" % (drift[j] / (1 - cc)), "%.4g" % (lam_c * d),
                        "%.4g" % (lam / lam_c if lam_c else float("nan"))])
    os.replace(path + ".tmp", path)
    print("closure_layers: %s -> %s (window %.1f-%.1f s, %d outputs)" % (a.run, path, t0, t1, len(rows)))


if __name__ == "__main__":
    main()
