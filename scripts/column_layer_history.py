#!/usr/bin/env python3
"""Segregation drift and diffusivity of a DEM column along its history (docs/calibration.md §11).

usage: column_layer_history.py RUN_DIR [RUN_DIR ...] [--rows K0:K1] [--windows 1:5,5:12,12:25,25:61]

From the layer history of a laterally uniform DEM run (data.h5 /layers, dem/layer_statistics.hpp),
per time window:
  * w_s = (dz_mean_large - dz_mean_small) / interval, each layer weighted by n_l n_s / (n_l + n_s),
    binned by the layer's c at the start of the interval (the previous output), in mm/s, with its
    standard error (from the scatter of the layers) and the mean start gradient dc/dz per d_small;
  * the species' vertical self-diffusivities D = (msd_z - dz_mean^2) / (2 interval) and
    kappa = D / (|gammadot| d_bar^2) per species and pooled (number-weighted), over the core rows;
  * the core shear rate and the strain per output interval (gammadot dt >~ 1: diffusive lag).
Core rows K0:K1 (default 3:16, i.e. 3 d to 16 d above the bed: away from the base and the
large-rich surface layer). Needs Debian's python3-h5py.
"""
import argparse

import h5py
import numpy as np


def load(run):
    L = h5py.File(run + '/data.h5', 'r')['layers']
    g = lambda n: L[n][()]
    return {n: g(n) for n in ['t', 'z', 'interval_s', 'all/c', 'all/shear_rate', 'large/count', 'small/count',
                              'large/dz_mean', 'small/dz_mean', 'large/msd_z', 'small/msd_z']}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--rows', default='3:16')
    ap.add_argument('--windows', default='1:5,5:12,12:25,25:61')
    ap.add_argument('--d-small', type=float, default=0.006)
    ap.add_argument('--size-ratio', type=float, default=2.0)
    a = ap.parse_args()
    k0, k1 = (int(x) for x in a.rows.split(':'))
    wins = [tuple(float(x) for x in w.split(':')) for w in a.windows.split(',')]
    ds, dl = a.d_small, a.d_small * a.size_ratio
    for run in a.runs:
        L = load(run)
        t, dt = L['t'], L['interval_s']
        c, gd = L['all/c'], np.abs(L['all/shear_rate'])
        nl, ns = L['large/count'], L['small/count']
        ws = (L['large/dz_mean'] - L['small/dz_mean']) / np.maximum(dt[:, None], 1e-30)
        Dl = (L['large/msd_z'] - L['large/dz_mean'] ** 2) / (2 * np.maximum(dt[:, None], 1e-30))
        Ds = (L['small/msd_z'] - L['small/dz_mean'] ** 2) / (2 * np.maximum(dt[:, None], 1e-30))
        print(f'# {run}: core rows {k0}-{k1 - 1}')
        print('window_s,gammadot_1_s,strain_per_output,kappa_large,kappa_small,kappa_pooled,D_large_over_D_small')
        for lo, hi in wins:
            ks = [k for k in range(1, len(t)) if lo < t[k] <= hi and dt[k] > 0]
            if not ks:
                continue
            sl = np.s_[k0:k1]
            kl, ksm, kp, ratio, g_ = [], [], [], [], []
            for k in ks:
                db2 = (c[k - 1, sl] * dl + (1 - c[k - 1, sl]) * ds) ** 2
                ok = (nl[k - 1, sl] > 2) & (ns[k - 1, sl] > 2) & (gd[k - 1, sl] > 0)
                if not ok.any():
                    continue
                kl.append(np.mean((Dl[k, sl] / (gd[k - 1, sl] * db2))[ok]))
                ksm.append(np.mean((Ds[k, sl] / (gd[k - 1, sl] * db2))[ok]))
                n1, n2 = nl[k - 1, sl][ok], ns[k - 1, sl][ok]
                kp.append(np.mean(((n1 * Dl[k, sl][ok] + n2 * Ds[k, sl][ok]) / (n1 + n2)) / (gd[k - 1, sl][ok] * db2[ok])))
                ratio.append(np.sum(Dl[k, sl][ok] * n1) / np.sum(n1) / (np.sum(Ds[k, sl][ok] * n2) / np.sum(n2)))
                g_.append(np.mean(gd[k - 1, sl][ok]))
            print(f'{lo:g}-{hi:g},{np.mean(g_):.2f},{np.mean(g_) * np.mean(dt[ks]):.1f},{np.mean(kl):.4f},'
                  f'{np.mean(ksm):.4f},{np.mean(kp):.4f},{np.mean(ratio):.2f}')
        print('c_bin,' + ','.join(f'w_s_mm_s_{lo:g}-{hi:g}s,stderr,dcdz_per_d,weight' for lo, hi in wins))
        for cb in np.arange(0.1, 0.9, 0.1):
            row = [f'{cb:.1f}-{cb + 0.1:.1f}']
            for lo, hi in wins:
                num = W = gr = 0.0
                xs, ws_ = [], []
                for k in range(1, len(t)):
                    if not (lo < t[k] <= hi and dt[k] > 0):
                        continue
                    for j in range(max(k0, 1), min(k1, c.shape[1] - 1)):
                        c0 = c[k - 1, j]
                        if not (cb <= c0 < cb + 0.1) or nl[k - 1, j] < 2 or ns[k - 1, j] < 2:
                            continue
                        w = nl[k - 1, j] * ns[k - 1, j] / (nl[k - 1, j] + ns[k - 1, j])
                        num += w * ws[k, j]
                        W += w
                        xs.append(ws[k, j])
                        ws_.append(w)
                        gr += w * (c[k - 1, j + 1] - c[k - 1, j - 1]) / 2  # one row = d_small
                if W > 20 and len(xs) > 2:
                    # standard error from the layers' scatter about the weighted mean (each layer and
                    # interval one sample; the per-grain noise of a layer of weight w is sigma^2 / w)
                    x, wt = np.array(xs), np.array(ws_)
                    m = num / W
                    se = np.sqrt(np.sum(wt * (x - m) ** 2) / (len(x) - 1) / W)
                    row.append(f'{1e3 * m:.2f},{1e3 * se:.2f},{gr / W:+.3f},{W:.0f}')
                else:
                    row.append(',,,')
            print(','.join(row))


if __name__ == '__main__':
    main()
