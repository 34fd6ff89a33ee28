#!/usr/bin/env python3
"""The columns' segregation drift against the column's own segregation index (docs/calibration.md §16).

usage: drift_column_si.py   (from the repository root)

Every core layer sample (rows 2-16, 0.2 < c < 0.8, 3 s < t <= 61 s) of the closure columns in
cases/closure/reference/, its drift w = (dz_mean_large - dz_mean_small) / interval weighted by
n_l n_s / (n_l + n_s) (drift_start_memory.py), is fitted by weighted least squares as
    w = a + b (c - 1/2) + b2 (c - 1/2)^2 + e ln(gammadot) + f ln(p) - kappa gammadot d_bar^2 dc/dz + beta X(SI)
with SI the column's segregation index at the interval's middle (timeseries.csv), in the forms
X = SI, SI and SI^2, -ln(1 - SI). Printed:
  1. beta of each column alone (form -ln(1 - SI));
  2. the out-of-sample test: the law fitted to the column started mixed predicts the drift of the
     column started segregated (the same density ratio), per time window: the mean residual, with
     and without the SI term, in each form.
Needs Debian's python3-numpy and python3-h5py.
"""
import csv
import sys

import numpy as np

sys.path.insert(0, 'scripts')
import drift_start_memory as memory  # noqa: E402  (the layer samples and windows of §15)

ROOT = 'cases/closure/reference/'
COLUMNS = ['column_H20_R1', 'column_H20_R1.25', 'column_H20_R1.5', 'column_H20_R1.5_seed2', 'column_H20_R1.5_W16',
           'column_H20_R2', 'column_H30_R1.5', 'column_H20_R1_two_layer', 'column_H20_R1.5_two_layer',
           'column_H20_R1.5_two_layer_seed2', 'column_H20_R2_two_layer']
FORMS = {'none': [], 'SI': ['SI'], 'SI + SI^2': ['SI', 'SI2'], '-ln(1 - SI)': ['L']}


def load(name, t_min=3.0, t_max=61.0):
    run = ROOT + name + '/run'
    rows = list(csv.DictReader(open(run + '/timeseries.csv')))
    t, si = np.array([float(r['t']) for r in rows]), np.array([float(r['si']) for r in rows])
    out = []
    for s in memory.samples(run):
        if t_min < s['t'] <= t_max and 0.2 < s['c'] < 0.8 and s['p'] > 0 and s['gd'] > 0:
            x = float(np.interp(s['t'] - 0.25, t, si))  # the interval's middle (0.5 s intervals)
            out.append(dict(s, SI=x, SI2=x * x, L=-np.log(max(1.0 - x, 1e-3))))
    return out


def design(rows, extra):
    col = lambda k: np.array([r[k] for r in rows])  # noqa: E731
    c, gd, p, g, db = col('c'), col('gd'), col('p'), col('g'), col('db')
    X = np.column_stack([np.ones_like(c), c - 0.5, (c - 0.5) ** 2, np.log(gd), np.log(p), -gd * db ** 2 * g]
                        + [col(e) for e in extra])
    return X, col('w'), col('wt')


def fit(rows, extra):
    X, w, wt = design(rows, extra)
    A, b = X * np.sqrt(wt)[:, None], w * np.sqrt(wt)
    coef = np.linalg.lstsq(A, b, rcond=None)[0]
    r = b - A @ coef
    se = np.sqrt(np.diag(np.linalg.inv(A.T @ A) * (r ** 2).sum() / (len(b) - X.shape[1])))
    return coef, se


def main():
    data = {n: load(n) for n in COLUMNS}
    print('column,beta_mm_s_per_unit_-ln(1-SI),stderr,SI_min,SI_max,samples')
    for n, rows in data.items():
        coef, se = fit(rows, ['L'])
        si = [r['SI'] for r in rows]
        print(f'{n},{1e3 * coef[-1]:.2f},{1e3 * se[-1]:.2f},{min(si):.2f},{max(si):.2f},{len(rows)}')
    print()
    print('pair,form,beta_mm_s,stderr,' + ','.join(f'residual_{lo}-{hi}_s_mm_s,stderr' for lo, hi in memory.WINDOWS))
    for pair in ('R1', 'R1.5', 'R2'):
        mixed, segregated = data['column_H20_' + pair], data['column_H20_' + pair + '_two_layer']
        for form, extra in FORMS.items():
            coef, se = fit(mixed, extra)
            X, w, wt = design(segregated, extra)
            res = w - X @ coef
            cells = []
            for lo, hi in memory.WINDOWS:
                m = np.array([lo < r['t'] <= hi for r in segregated])
                mean = np.average(res[m], weights=wt[m])
                err = np.sqrt(np.average((res[m] - mean) ** 2, weights=wt[m]) / m.sum())
                cells.append(f'{1e3 * mean:.2f},{1e3 * err:.2f}')
            beta = f'{1e3 * coef[-1]:.2f},{1e3 * se[-1]:.2f}' if extra else ','
            print(f'{pair},{form},{beta},' + ','.join(cells))


if __name__ == '__main__':
    main()
