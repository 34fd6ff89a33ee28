#!/usr/bin/env python3
"""The per-cell species drift of a DEM run against its layer history (docs/a-priori.md, §3 of the test).

usage: drift_layers_vs_cells.py RUN_DIR

Per row of the field grid (= layer, both d_small thick), over the snapshots that carry the drift
fields: the cell-weighted relative drift <w_large - w_small>_W (diagnostics/species_drift.hpp),
the same fields' species means over the row, and the layer history's
(dz_mean_large - dz_mean_small) / interval (dem/layer_statistics.hpp), mean and standard error
over the snapshots, in mm/s. The second and third columns are the same numbers (one binning of the
same displacements); before the onset, where c does not vary across the flow, the first agrees
with them within noise. After it, the layer value mixes in the rolls' convective transport and the
cell value does not.
Needs Debian's python3-h5py.
"""
import glob
import sys

import h5py
import numpy as np
def main(run):
    d = h5py.File(run + '/data.h5', 'r')
    t = d['layers/t'][()]; z = d['layers/z'][()]; dt = d['layers/interval_s'][()]
    dl = d['layers/large/dz_mean'][()]; ds = d['layers/small/dz_mean'][()]
    nl = d['layers/large/count'][()]; ns = d['layers/small/count'][()]
    files = sorted(glob.glob(run + '/fields/*.h5'))
    rows = {}
    for f in files:
        h = h5py.File(f, 'r')
        if 'n_large' not in h: continue
        tt = h.attrs['time']; k = np.argmin(abs(t - tt))
        if dt[k] <= 0: continue
        NL = h['n_large'][()]; NS = h['n_small'][()]; WL = h['w_large'][()]; WS = h['w_small'][()]
        m = (NL > 0) & (NS > 0); W = np.where(m, NL * NS / np.maximum(NL + NS, 1), 0)
        for j in range(NL.shape[0]):
            if W[j].sum() == 0 or nl[k-1, j] < 2 or ns[k-1, j] < 2: continue
            cell = (W[j] * (WL[j] - WS[j])).sum() / W[j].sum()
            # species-mean over the whole row (the layer estimate, from the same fields)
            rowl = (NL[j] * WL[j]).sum() / NL[j].sum(); rows_ = (NS[j] * WS[j]).sum() / NS[j].sum()
            lay = (dl[k, j] - ds[k, j]) / dt[k]
            rows.setdefault(j, []).append((cell, rowl - rows_, lay))
    print("row  z(mm)  n   cell_ws   row_species_mean   layer_history  (mm/s)")
    for j in sorted(rows):
        a = np.array(rows[j]); n = len(a)
        m = a.mean(0) * 1e3; se = a.std(0, ddof=1) / np.sqrt(n) * 1e3
        print(f"{j:3d} {z[j]*1e3:6.1f} {n:3d}  {m[0]:6.2f}±{se[0]:.2f}  {m[1]:6.2f}±{se[1]:.2f}  {m[2]:6.2f}±{se[2]:.2f}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
