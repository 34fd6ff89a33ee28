#!/usr/bin/env python3
"""Drift ratio b (DEM over the continuum's law) by c and by the local transverse speed (docs/calibration.md §11).

usage: drift_ratio_by_speed.py APRIORI_DIR RUN_DIR

APRIORI_DIR is a `granrt apriori` output (its fields/NNNNNN.h5 hold per interval the cell-mean c,
the DEM's w_s = w_large - w_small (ws_run) and the law's at the same state (ws_continuum));
RUN_DIR the DEM run it read (its snapshots give the cells' transverse speed |(u, w)| and the
species counts, averaged over each interval's snapshots). Per c bin the cells are split into
terciles of the transverse speed; b = sum(g ws_run) / sum(g ws_continuum) with the weight
g = n_l n_s / (n_l + n_s) (the weight of the a priori test), with the standard error from the
scatter of the intervals' ratios. A history variable set by the remixing of the rolls would show
as b growing with the speed at a fixed c. Needs Debian's python3-h5py.
"""
import glob
import json
import sys

import h5py
import numpy as np


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    apr, run = sys.argv[1], sys.argv[2]
    summary = json.load(open(apr + '/summary.json'))
    snaps = []
    for f in sorted(glob.glob(run + '/fields/*.h5')):
        with h5py.File(f, 'r') as h:
            snaps.append((float(h.attrs['time']), f))
    rows = []
    for k, (iv, f) in enumerate(zip(summary['intervals'], sorted(glob.glob(apr + '/fields/*.h5')))):
        with h5py.File(f, 'r') as a:
            c, wr, wc = a['c'][()], a['ws_run'][()], a['ws_continuum'][()]
        sel = [fn for t, fn in snaps if iv['t_begin_s'] - 1e-9 <= t <= iv['t_end_s'] + 1e-9]
        acc = {n: [] for n in ('u', 'w', 'n_large', 'n_small')}
        for fn in sel:
            with h5py.File(fn, 'r') as h:
                for n in acc:
                    acc[n].append(h[n][()])
        m = {n: np.mean(v, 0) for n, v in acc.items()}
        speed = np.hypot(m['u'], m['w'])
        g = m['n_large'] * m['n_small'] / np.maximum(m['n_large'] + m['n_small'], 1e-30)
        ok = np.isfinite(wr) & np.isfinite(wc) & np.isfinite(c) & (g > 0)
        rows += [(a_, b_, c_, s_, g_, k) for a_, b_, c_, s_, g_ in zip(wr[ok], wc[ok], c[ok], speed[ok], g[ok])]
    r = np.array(rows)
    print(f'# {apr}: {len(r)} cell-intervals, {int(r[:, 5].max()) + 1} intervals')
    print('c_bin,speed_lo_mm_s,speed_hi_mm_s,b,stderr,cells')
    for lo, hi in [(0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 0.95)]:
        inbin = (r[:, 2] >= lo) & (r[:, 2] < hi)
        if inbin.sum() < 30:
            continue
        q = np.quantile(r[inbin, 3], [0, 1 / 3, 2 / 3, 1])
        for i in range(3):
            s = r[inbin & (r[:, 3] >= q[i]) & (r[:, 3] <= q[i + 1])]
            b = (s[:, 0] * s[:, 4]).sum() / (s[:, 1] * s[:, 4]).sum()
            per = [(t[:, 0] * t[:, 4]).sum() / (t[:, 1] * t[:, 4]).sum()
                   for t in (s[s[:, 5] == k] for k in np.unique(s[:, 5])) if (t[:, 1] * t[:, 4]).sum() > 0]
            se = np.std(per, ddof=1) / np.sqrt(len(per)) if len(per) > 1 else float('nan')
            print(f'{lo}-{hi},{q[i] * 1e3:.1f},{q[i + 1] * 1e3:.1f},{b:.3f},{se:.3f},{len(s)}')


if __name__ == '__main__':
    main()
