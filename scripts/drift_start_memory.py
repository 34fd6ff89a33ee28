#!/usr/bin/env python3
"""Does the columns' segregation drift remember how the column started? (docs/calibration.md §15)

usage: drift_start_memory.py [--candidates] [PAIR ...]   (from the repository root; default: R1 R1.5 R2)

For each density ratio, the homogeneous column cases/closure/reference/column_H20_<PAIR>/run and the
one started segregated (..._two_layer/run): every core layer sample (rows 2-16, 0.2 < c < 0.8) of
each time window, its drift w = (dz_mean_large - dz_mean_small) / interval weighted by
n_l n_s / (n_l + n_s), is fitted by weighted least squares as
    w = a + b (c - 1/2) + b2 (c - 1/2)^2 + e ln(gammadot) + f ln(p) - kappa gammadot d_bar^2 dc/dz + delta [segregated start]
with c the mean of the interval's two ends and dc/dz at its start. delta is the drift the local
state (c, gammadot, p, dc/dz) does not carry: how the two starts differ at the same state and time.

--candidates adds, one at a time, a state variable a closure could carry, and prints delta without
and with it (and the variable's coefficient). If one of them held the start's memory, delta would
fall to zero with it:
    lagged_grad   gammadot d_bar^2 (G_m - G), G_m the gradient relaxed with tau = 9 s (dG_m/dt = (G - G_m)/tau)
    lagged_c      c_m - c, c relaxed with tau = 9 s
    lagged_flux   (F_m - F) / c(1 - c), F = gammadot d_bar^2 dc/dz relaxed with tau = 9 s
    wide_grad_K   gammadot d_bar^2 (c[j+K] - c[j-K]) / (z[j+K] - z[j-K]) / c(1 - c): a kernel K layers wide
    ln_msd        ln msd_z of the mixture (the local mobility)
    ln_msd_ratio  ln(msd_z large / msd_z small)
    ln_szz_ratio  ln(szz large / szz small): the partial stress carried by each species
    phi           the local solid fraction
Needs Debian's python3-numpy and python3-h5py.
"""
import sys

import h5py
import numpy as np

D_SMALL, D_LARGE = 0.006, 0.012
WINDOWS = [(3, 6), (6, 12), (12, 25), (25, 40)]
TAU_MEMORY = 9.0  # s: the relaxation time of delta (§15)
CANDIDATES = ['lagged_grad', 'lagged_c', 'lagged_flux', 'wide_grad_3', 'wide_grad_5', 'wide_grad_8',
              'wide_grad_12', 'ln_msd', 'ln_msd_ratio', 'ln_szz_ratio', 'phi']
BASE = ['c', 'gd', 'p', 'g', 'db', 'w', 'wt', 't']


def relaxed(x, t, tau):
    """m with dm/dt = (x - m) / tau, m(0) = x(0), x held over each interval."""
    m = np.empty_like(x)
    m[0] = x[0]
    for k in range(1, len(t)):
        a = np.exp(-(t[k] - t[k - 1]) / tau)
        m[k] = a * m[k - 1] + (1 - a) * x[k - 1]
    return m


def samples(run, rows=(2, 17)):
    L = h5py.File(run + '/data.h5', 'r')['layers']
    t, dt, z = L['t'][()], L['interval_s'][()], L['z'][()]
    c, gd, p = L['all/c'][()], np.abs(L['all/shear_rate'][()]), L['all/szz'][()]
    nl, ns = L['large/count'][()], L['small/count'][()]
    dzl, dzs = L['large/dz_mean'][()], L['small/dz_mean'][()]
    msd, msd_l, msd_s = L['all/msd_z'][()], L['large/msd_z'][()], L['small/msd_z'][()]
    szz_l, szz_s, phi = L['large/szz'][()], L['small/szz'][()], L['all/phi'][()]
    G = np.zeros_like(c)
    G[:, 1:-1] = (c[:, 2:] - c[:, :-2]) / (z[2:] - z[:-2])
    F = gd * (c * D_LARGE + (1 - c) * D_SMALL) ** 2 * G
    G_m, c_m, F_m = relaxed(G, t, TAU_MEMORY), relaxed(c, t, TAU_MEMORY), relaxed(F, t, TAU_MEMORY)
    occupied = nl + ns >= 2
    out = []
    for k in range(1, len(t)):
        if dt[k] <= 0:
            continue
        for j in range(*rows):
            if nl[k - 1, j] < 2 or ns[k - 1, j] < 2:
                continue
            cc = 0.5 * (c[k - 1, j] + c[k, j])
            db = cc * D_LARGE + (1 - cc) * D_SMALL
            s = dict(c=cc, gd=0.5 * (gd[k - 1, j] + gd[k, j]), p=p[k - 1, j], g=G[k - 1, j], db=db,
                     w=(dzl[k, j] - dzs[k, j]) / dt[k], wt=nl[k - 1, j] * ns[k - 1, j] / (nl[k - 1, j] + ns[k - 1, j]),
                     t=t[k])
            cw = max(cc * (1 - cc), 0.05)
            s['lagged_grad'] = s['gd'] * db ** 2 * (G_m[k - 1, j] - G[k - 1, j])
            s['lagged_c'] = c_m[k - 1, j] - c[k - 1, j]
            s['lagged_flux'] = (F_m[k - 1, j] - F[k - 1, j]) / cw
            for K in (3, 5, 8, 12):
                lo, hi = max(j - K, 0), min(j + K, len(z) - 1)
                while hi > j and not occupied[k - 1, hi]:
                    hi -= 1
                s[f'wide_grad_{K}'] = s['gd'] * db ** 2 * (c[k - 1, hi] - c[k - 1, lo]) / (z[hi] - z[lo]) / cw
            pos = msd[k, j] > 0 and msd_l[k, j] > 0 and msd_s[k, j] > 0 and szz_l[k, j] > 0 and szz_s[k, j] > 0
            s['ln_msd'] = np.log(msd[k, j]) if pos else np.nan
            s['ln_msd_ratio'] = np.log(msd_l[k, j] / msd_s[k, j]) if pos else np.nan
            s['ln_szz_ratio'] = np.log(szz_l[k, j] / szz_s[k, j]) if pos else np.nan
            s['phi'] = phi[k - 1, j]
            out.append(s)
    return out


def fit(S, extra):
    """Weighted least squares; returns (delta, its stderr, the extra's coefficient, its stderr)."""
    A = np.array([[s[k] for k in BASE + extra + ['start']] for s in S])
    A = A[np.all(np.isfinite(A), axis=1)]
    c, gd, p, g, db, w, wt, _ = A[:, :8].T
    X = np.column_stack([np.ones_like(c), c - 0.5, (c - 0.5) ** 2, np.log(gd), np.log(p), -gd * db ** 2 * g]
                        + [A[:, 8 + i] for i in range(len(extra))] + [A[:, -1]])
    Aw, b = X * np.sqrt(wt)[:, None], w * np.sqrt(wt)
    coef = np.linalg.lstsq(Aw, b, rcond=None)[0]
    r = b - Aw @ coef
    se = np.sqrt(np.diag(np.linalg.inv(Aw.T @ Aw) * (r ** 2).sum() / (len(b) - X.shape[1])))
    return coef[-1], se[-1], coef[-2], se[-2], coef[5], se[5], len(b)


def main():
    args = sys.argv[1:]
    candidates = '--candidates' in args
    pairs = [a for a in args if not a.startswith('--')] or ['R1', 'R1.5', 'R2']
    root = 'cases/closure/reference/column_H20_'
    if candidates:
        print('pair,window_s,candidate,delta_mm_s,stderr,delta_with_mm_s,stderr,coefficient,stderr')
    else:
        print('pair,window_s,delta_mm_s,stderr,kappa,stderr,samples')
    for pair in pairs:
        runs = ((samples(root + pair + '/run'), 0.0), (samples(root + pair + '_two_layer/run'), 1.0))
        for lo, hi in WINDOWS:
            S = [dict(s, start=flag) for R, flag in runs for s in R
                 if lo < s['t'] <= hi and 0.2 < s['c'] < 0.8 and s['p'] > 0 and s['gd'] > 0]
            if sum(s['start'] for s in S) < 10 or sum(1 - s['start'] for s in S) < 10:
                continue
            d0, e0, _, _, kappa, ekappa, n = fit(S, [])
            if not candidates:
                print(f'{pair},{lo}-{hi},{1e3 * d0:.2f},{1e3 * e0:.2f},{kappa:.3f},{ekappa:.3f},{n}')
                continue
            for cand in CANDIDATES:
                d, e, a, ea, _, _, _ = fit(S, [cand])
                print(f'{pair},{lo}-{hi},{cand},{1e3 * d0:.2f},{1e3 * e0:.2f},{1e3 * d:.2f},{1e3 * e:.2f},{a:.4g},{ea:.2g}')


if __name__ == '__main__':
    main()
