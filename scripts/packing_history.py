#!/usr/bin/env python3
"""Packing fraction of a laterally uniform DEM run along its history (docs/calibration.md §12).

usage: packing_history.py RUN_DIR [RUN_DIR ...] [--rows K0:K1] [--windows 1:5,5:12,12:25,25:61]
                          [--phi-I -0.134] [--fit]

From the layer history (data.h5 /layers, dem/layer_statistics.hpp: phi from the exact
sphere-slab overlap volumes), per time window and bin of the layer's c (0.1 wide), over the
core rows K0:K1 (default 3:16, 3 d to 16 d above the bed):
  * phi, the inertial number I, and phi0 = phi - phi_I I, the packing with the dilatancy of the
    calibration's phi(c, I) removed (phi_I default -0.134, calibration/study.toml), each with the
    standard error from the scatter of the layer samples;
  * with --fit: a least-squares fit of phi = phi_s (1 - c) + phi_l c + 4 Delta c (1 - c) + phi_I I
    (the calibration's packing law, calibration/packing_fit.hpp) to all core samples of each
    window, with standard errors from the scatter (each output's layers are one sample each;
    neighbouring outputs are correlated, so the errors are lower bounds).
A packing that changes along the history at fixed (c, I) would be a state variable the
closures do not carry. Needs Debian's python3-h5py.
"""
import argparse

import h5py
import numpy as np


def load(run):
    L = h5py.File(run + '/data.h5', 'r')['layers']
    return {n: L[n][()] for n in ['t', 'interval_s', 'all/c', 'all/phi', 'all/inertial_number', 'all/count']}


def fit_packing(c, I, phi):
    A = np.column_stack([1 - c, c, 4 * c * (1 - c), I])
    coef, *_ = np.linalg.lstsq(A, phi, rcond=None)
    r = phi - A @ coef
    dof = max(len(phi) - 4, 1)
    cov = np.linalg.inv(A.T @ A) * (r @ r) / dof
    return coef, np.sqrt(np.diag(cov)), np.sqrt(r @ r / dof)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--rows', default='3:16')
    ap.add_argument('--windows', default='1:5,5:12,12:25,25:61')
    ap.add_argument('--phi-I', type=float, default=-0.134)
    ap.add_argument('--fit', action='store_true')
    a = ap.parse_args()
    k0, k1 = (int(x) for x in a.rows.split(':'))
    wins = [tuple(float(x) for x in w.split(':')) for w in a.windows.split(',')]
    edges = np.round(np.arange(0.0, 1.01, 0.1), 2)
    for run in a.runs:
        L = load(run)
        t = L['t']
        c, phi, I, n = L['all/c'], L['all/phi'], L['all/inertial_number'], L['all/count']
        print(f'# {run}: core rows {k0}-{k1 - 1}; phi0 = phi - ({a.phi_I}) I')
        print('window_s,c_bin,samples,c,I,phi,phi_se,phi0,phi0_se')
        fits = []
        for lo, hi in wins:
            ks = [k for k in range(len(t)) if lo < t[k] <= hi]
            if not ks:
                continue
            sl = np.s_[k0:k1]
            cc, pp, ii = (x[ks][:, sl].ravel() for x in (c, phi, I))
            ok = (n[ks][:, sl].ravel() > 0) & np.isfinite(pp) & np.isfinite(ii) & (ii > 0)
            cc, pp, ii = cc[ok], pp[ok], ii[ok]
            p0 = pp - a.phi_I * ii
            for b0, b1 in zip(edges[:-1], edges[1:]):
                m = (cc >= b0) & (cc < b1)
                if m.sum() < 5:
                    continue
                se = lambda x: x.std(ddof=1) / np.sqrt(len(x))
                print(f'{lo:g}-{hi:g},{b0:.1f}-{b1:.1f},{m.sum()},{cc[m].mean():.3f},{ii[m].mean():.4f},'
                      f'{pp[m].mean():.4f},{se(pp[m]):.4f},{p0[m].mean():.4f},{se(p0[m]):.4f}')
            if a.fit and len(cc) > 8:
                fits.append((lo, hi, len(cc)) + fit_packing(cc, ii, pp))
        if fits:
            print('window_s,samples,phi_small,phi_large,mix_excess,phi_I,rms_residual')
            for lo, hi, m, coef, se, rms in fits:
                print(f'{lo:g}-{hi:g},{m},' + ','.join(f'{v:.4f}+-{e:.4f}' for v, e in zip(coef, se)) + f',{rms:.4f}')


if __name__ == '__main__':
    main()
