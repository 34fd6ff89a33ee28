#!/usr/bin/env python3
"""The DEM's lateral density anomaly against the packing closure's (docs/a-priori.md).

usage: density_anomaly.py RUN_DIR CALIBRATION.toml [--modes M] [--write-run OUT_DIR]

The continuum's buoyancy is (rho(c) - <rho>) g with rho(c) = phi(c) rho_p(c), phi(c) the calibrated
packing (continuum/closures/packing.hpp). The DEM's own bulk density is phi_DEM rho_p(c). Per
snapshot, over the rows that lie inside the flow in every column (phi > 0.45; the two basal rows
left out), the lateral anomalies (row mean removed, lateral Fourier modes 1..M kept: the scales of
the rolls, not the grain noise) of both are compared: the projection ratio
<rho'_DEM, rho'_closure> / <rho'_closure, rho'_closure> and the rms of each, averaged over 5 s bins.
A ratio above 1 means the DEM's density contrast is stronger than the closure's for the same c.

--write-run OUT_DIR writes a copy of RUN_DIR whose c carries the DEM's lateral density anomaly
beyond the closure's (c_eff = c + rho'_excess / (d rho / dc), all modes, same rows), so that
`granrt apriori OUT_DIR` solves the continuum's Stokes flow for the DEM's own density field (to
first order: the viscosity then sees c_eff, a few per cent from c). Needs Debian's python3-h5py.
"""
import argparse
import glob
import os
import shutil
import tomllib

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('run')
    ap.add_argument('calibration')
    ap.add_argument('--modes', type=int, default=4)
    ap.add_argument('--write-run')
    a = ap.parse_args()
    cal = tomllib.load(open(a.calibration, 'rb'))['packing']
    phs, phl, ex = (cal[k]['value'] for k in ('phi_small', 'phi_large', 'mix_excess'))
    mat = tomllib.load(open(a.run + '/case.resolved.toml', 'rb'))['material']
    rs = mat['rho_small']
    rl = rs * mat['density_ratio']
    rho_p = lambda c: rs * (1 - c) + rl * c
    phi_c = lambda c: phs * (1 - c) + phl * c + 4 * ex * c * (1 - c)
    drho_dc = lambda c: (phl - phs + 4 * ex * (1 - 2 * c)) * rho_p(c) + phi_c(c) * (rl - rs)

    def low(f):
        F = np.fft.rfft(f, axis=1)
        F[:, 0] = 0
        F[:, a.modes + 1:] = 0
        return np.fft.irfft(F, n=f.shape[1], axis=1)

    if a.write_run:
        shutil.rmtree(a.write_run, ignore_errors=True)
        os.makedirs(a.write_run + '/fields')
        for f in os.listdir(a.run):
            if os.path.isfile(os.path.join(a.run, f)):
                shutil.copy2(os.path.join(a.run, f), os.path.join(a.write_run, f))
    bins = {}
    for f in sorted(glob.glob(a.run + '/fields/*.h5')):
        with h5py.File(f, 'r') as h:
            t = float(h.attrs['time'])
            c, phi = h['c'][()], h['phi'][()]
            cc = np.nan_to_num(c)
            rows = (phi > 0.45).all(axis=1) & np.isfinite(c).all(axis=1)
            rows[:2] = False
            if rows.sum() >= 3:
                rd = phi[rows] * rho_p(cc[rows])
                rc = phi_c(cc[rows]) * rho_p(cc[rows])
                d, m = low(rd), low(rc)
                bins.setdefault(int(t // 5) * 5, []).append(((d * m).sum() / (m * m).sum(), np.sqrt((d ** 2).mean()),
                                                             np.sqrt((m ** 2).mean())))
            if a.write_run:
                with h5py.File(os.path.join(a.write_run, 'fields', os.path.basename(f)), 'w') as out:
                    for k in h:
                        if k != 'c':
                            out.create_dataset(k, data=h[k][()])
                    for k, v in h.attrs.items():
                        out.attrs[k] = v
                    ce = c.copy()
                    excess = phi * rho_p(cc) - phi_c(cc) * rho_p(cc)
                    excess -= excess.mean(axis=1, keepdims=True)
                    ce[rows] = np.clip(cc[rows] + excess[rows] / drho_dc(cc[rows]), 0, 1)
                    out.create_dataset('c', data=ce)
    print(f'# {a.run}: lateral modes 1-{a.modes}, packing of {a.calibration}')
    print('window_s,projection_ratio,stderr,rms_anomaly_dem_kg_m3,rms_anomaly_closure_kg_m3,snapshots')
    for lo in sorted(bins):
        s = np.array(bins[lo])
        se = s[:, 0].std(ddof=1) / np.sqrt(len(s)) if len(s) > 1 else float('nan')
        print(f'{lo}-{lo + 5},{s[:, 0].mean():.3f},{se:.3f},{s[:, 1].mean():.1f},{s[:, 2].mean():.1f},{len(s)}')


if __name__ == '__main__':
    main()
