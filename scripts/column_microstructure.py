#!/usr/bin/env python3
"""Microstructure beside the segregation drift of a DEM column (docs/calibration.md §11).

usage: column_microstructure.py RUN_DIR [--windows 0:5,5:12,12:25,25:41]

RUN_DIR: a laterally uniform DEM column run with particle snapshots at every output, e.g.
    granrt dem cases/closure/column_H20_R1.toml --set run.t_end=40 --set dem.snapshot_interval=0.5 --out RUN_DIR
Per layer (one d_small thick) and interval of the layer history (data.h5 /layers), from the
snapshot at the interval's start:
  * f_small: the fraction of the large grains' contacts (centre distance < 1.02 (r_i + r_j),
    base grains left out) that are with small grains, over a 3 d window centred on the layer;
  * T*: the vertical velocity variance of the layer's grains over (|gammadot| d_bar)^2;
and the layer drift w_s = (<dz>_large - <dz>_small) / interval (mm/s). Printed by start c (0.1
bins, weighted n_l n_s / (n_l + n_s)) and by layer height, per time window: does a microstructure
variable follow the drift where c, gammadot and p do not? Needs Debian's python3-h5py.
"""
import argparse
import glob

import h5py
import numpy as np


def snapshot(path, W, L, d_small):
    h = h5py.File(path, 'r')
    x, r, sp, v = h['position'][()], h['radius'][()], h['species'][()], h['velocity'][()]
    mob = sp != 2
    X, R, S, V = x[mob], r[mob], sp[mob], v[mob]
    d = X[:, None, :] - X[None, :, :]
    d[:, :, 0] -= W * np.round(d[:, :, 0] / W)
    d[:, :, 1] -= L * np.round(d[:, :, 1] / L)
    dist = np.sqrt((d ** 2).sum(-1))
    np.fill_diagonal(dist, np.inf)
    contact = dist < 1.02 * (R[:, None] + R[None, :])
    large = S == 1
    z = X[:, 2]
    nz = int(np.ceil(z.max() / d_small)) + 1
    vz_var = np.zeros(nz)
    for j in range(nz):
        s = (z >= j * d_small) & (z < (j + 1) * d_small)
        vz_var[j] = V[s, 2].var() if s.sum() > 3 else np.nan
    return round(float(h.attrs['time']), 6), dict(z=z, large=large, n_small=contact[:, ~large].sum(1),
                                                  n_large=contact[:, large].sum(1), vz_var=vz_var)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('run')
    ap.add_argument('--windows', default='0:5,5:12,12:25,25:41')
    a = ap.parse_args()
    wins = [tuple(float(x) for x in w.split(':')) for w in a.windows.split(',')]
    import tomllib
    case = tomllib.load(open(a.run + '/case.resolved.toml', 'rb'))
    ds = case['material']['d_small']
    dl = ds * case['material']['size_ratio']
    W, L = case['geometry']['W'] * ds, case['geometry']['L'] * ds
    snaps = dict(snapshot(f, W, L, ds) for f in sorted(glob.glob(a.run + '/particles/*.h5')))
    Ly = h5py.File(a.run + '/data.h5', 'r')['layers']
    t, dt = Ly['t'][()], Ly['interval_s'][()]
    c, gd = Ly['all/c'][()], np.abs(Ly['all/shear_rate'][()])
    nl, ns = Ly['large/count'][()], Ly['small/count'][()]
    ws = (Ly['large/dz_mean'][()] - Ly['small/dz_mean'][()]) / np.maximum(dt[:, None], 1e-30)
    rows = []  # t, layer, c, f_small, T*, w_s, weight
    for k in range(1, len(t)):
        s = snaps.get(round(float(t[k - 1]), 6))
        if s is None or not dt[k] > 0:
            continue
        for j in range(3, min(16, c.shape[1])):
            sel = s['large'] & (s['z'] >= (j - 1) * ds) & (s['z'] < (j + 2) * ds)
            if sel.sum() < 3 or nl[k - 1, j] < 2 or ns[k - 1, j] < 2 or not gd[k - 1, j] > 0:
                continue
            f_small = s['n_small'][sel].sum() / max(1, (s['n_small'][sel] + s['n_large'][sel]).sum())
            d_bar = c[k - 1, j] * dl + (1 - c[k - 1, j]) * ds
            T = s['vz_var'][j] / (gd[k - 1, j] * d_bar) ** 2 if j < len(s['vz_var']) else np.nan
            w = nl[k - 1, j] * ns[k - 1, j] / (nl[k - 1, j] + ns[k - 1, j])
            rows.append((t[k], j, c[k - 1, j], f_small, T, ws[k, j], w))
    A = np.array(rows)
    print('# by start c: per window f_small, T*, w_s (mm/s)')
    print('c_bin,' + ','.join(f'f_small_{lo:g}-{hi:g},T_star,w_s_mm_s' for lo, hi in wins))
    for cb in np.arange(0.1, 0.9, 0.1):
        out = [f'{cb:.1f}-{cb + 0.1:.1f}']
        for lo, hi in wins:
            m = (A[:, 0] > lo) & (A[:, 0] <= hi) & (A[:, 2] >= cb) & (A[:, 2] < cb + 0.1)
            if A[m, 6].sum() > 20:
                wt = A[m, 6]
                out.append(f'{np.average(A[m, 3], weights=wt):.3f},{np.nanmedian(A[m, 4]):.2f},'
                           f'{1e3 * np.average(A[m, 5], weights=wt):.2f}')
            else:
                out.append(',,')
        print(','.join(out))
    print('# by layer height: per window c, T* (median), w_s (mm/s)')
    print('z_over_d,' + ','.join(f'c_{lo:g}-{hi:g},T_star,w_s_mm_s' for lo, hi in wins))
    for j in range(3, 16):
        out = [f'{j + 0.5:.1f}']
        for lo, hi in wins:
            m = (A[:, 0] > lo) & (A[:, 0] <= hi) & (A[:, 1] == j)
            out.append(f'{A[m, 2].mean():.2f},{np.nanmedian(A[m, 4]):.2f},{1e3 * A[m, 5].mean():.2f}' if m.any() else ',,')
        print(','.join(out))


if __name__ == '__main__':
    main()
