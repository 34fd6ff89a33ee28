#!/usr/bin/env python3
"""Does the columns' segregation drift remember how the column started? (docs/calibration.md §15)

usage: drift_start_memory.py [PAIR ...]   (from the repository root; default: R1 R1.5 R2)

For each density ratio, the homogeneous column cases/closure/reference/column_H20_<PAIR>/run and the
one started segregated (..._two_layer/run): every core layer sample (rows 2-16, 0.2 < c < 0.8) of
each time window, its drift w = (dz_mean_large - dz_mean_small) / interval weighted by
n_l n_s / (n_l + n_s), is fitted by weighted least squares as
    w = a + b (c - 1/2) + b2 (c - 1/2)^2 + e ln(gammadot) + f ln(p) - kappa gammadot d_bar^2 dc/dz + delta [segregated start]
with c the mean of the interval's two ends and dc/dz at its start. delta is the drift the local
state (c, gammadot, p, dc/dz) does not carry: how the two starts differ at the same state and time.
Needs Debian's python3-numpy and python3-h5py.
"""
import sys

import h5py
import numpy as np

D_SMALL, D_LARGE = 0.006, 0.012
WINDOWS = [(3, 6), (6, 12), (12, 25), (25, 40)]


def samples(run, rows=(2, 17)):
    L = h5py.File(run + '/data.h5', 'r')['layers']
    t, dt, z = L['t'][()], L['interval_s'][()], L['z'][()]
    c, gd, p = L['all/c'][()], np.abs(L['all/shear_rate'][()]), L['all/szz'][()]
    nl, ns = L['large/count'][()], L['small/count'][()]
    dzl, dzs = L['large/dz_mean'][()], L['small/dz_mean'][()]
    out = []
    for k in range(1, len(t)):
        if dt[k] <= 0:
            continue
        for j in range(*rows):
            if nl[k - 1, j] < 2 or ns[k - 1, j] < 2:
                continue
            cc = 0.5 * (c[k - 1, j] + c[k, j])
            g = (c[k - 1, j + 1] - c[k - 1, j - 1]) / (z[j + 1] - z[j - 1])  # at the start: see §15
            db = cc * D_LARGE + (1 - cc) * D_SMALL
            out.append((cc, 0.5 * (gd[k - 1, j] + gd[k, j]), p[k - 1, j], g, db, (dzl[k, j] - dzs[k, j]) / dt[k],
                        nl[k - 1, j] * ns[k - 1, j] / (nl[k - 1, j] + ns[k - 1, j]), t[k]))
    return np.array(out)


def main():
    pairs = sys.argv[1:] or ['R1', 'R1.5', 'R2']
    root = 'cases/closure/reference/column_H20_'
    print('pair,window_s,delta_mm_s,stderr,kappa,stderr,samples')
    for pair in pairs:
        mixed, segregated = samples(root + pair + '/run'), samples(root + pair + '_two_layer/run')
        for lo, hi in WINDOWS:
            rows = []
            for S, flag in ((mixed, 0.0), (segregated, 1.0)):
                m = (S[:, 7] > lo) & (S[:, 7] <= hi) & (S[:, 0] > 0.2) & (S[:, 0] < 0.8) & (S[:, 2] > 0) & (S[:, 1] > 0)
                rows += [list(s) + [flag] for s in S[m]]
            S = np.array(rows)
            c, gd, p, g, db, w, wt, _, start = S.T
            if start.sum() < 10 or (1 - start).sum() < 10:
                continue
            X = np.c_[np.ones_like(c), c - 0.5, (c - 0.5) ** 2, np.log(gd), np.log(p), -gd * db ** 2 * g, start]
            A, b = X * np.sqrt(wt)[:, None], w * np.sqrt(wt)
            coef = np.linalg.lstsq(A, b, rcond=None)[0]
            r = b - A @ coef
            cov = np.linalg.inv(A.T @ A) * (r ** 2).sum() / (len(b) - X.shape[1])
            se = np.sqrt(np.diag(cov))
            print(f'{pair},{lo}-{hi},{1e3 * coef[-1]:.2f},{1e3 * se[-1]:.2f},{coef[-2]:.3f},{se[-2]:.3f},{len(b)}')


if __name__ == '__main__':
    main()
