#!/usr/bin/python3
"""DEM stiffness study (docs/dem-stiffness.md): the homogeneous H = 20d mixture
(R_d = 2, R_rho = 1.5) of cases/stiffness/homogeneous_H20_W8_L8.toml at t_c = 1e-4 (paper),
3e-4 and 1e-3 s, e = 0.87 and dt = t_c/50 fixed, the same 10 s window; seeds 1 (all), 2 (3e-4,
1e-3) and 3 (1e-3) for the run-to-run noise.

    scripts/dem_stiffness_study.py run     [--runs DIR] [--granrt build/app/granrt]
    scripts/dem_stiffness_study.py analyze [--runs DIR] [--out docs/dem-stiffness]

`run` runs the nine cases one after another, single-threaded, under `nice -n 10` (skips a run
whose summary.json exists); `run --probes` also runs the slope probes (23-25 deg, a few seconds
each, into DIR/../probe*). Cost on this machine (measured, docs/dem-stiffness.md): ~793 moving
grains; 2 x 5e6 (t_c = 1e-4 s) + 2.5e6 (2e-4) + 3 x 1.7e6 (3e-4) steps plus settling, and three
t_c = 1e-3 s runs that abort within ~2 s: 1.47e10 particle-steps, ~16 core-minutes at the measured
1.3-1.6e7 particle-steps per CPU-second (the two paper-stiffness runs are 57% of it); the probes
add 1.9e9 (~2 core-minutes).
`analyze` reads timeseries.csv and fields/*.h5 of each run, writes summary CSVs and the figures.
"""
import argparse
import csv
import glob
import math
import re
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granrt_plot as gp  # noqa: E402
from granrt_plot import plt  # noqa: E402

CASE = "cases/stiffness/homogeneous_H20_W8_L8.toml"
RUNS = [("tc1e-4_s1", 1e-4, 1), ("tc1e-3_s1", 1e-3, 1), ("tc3e-4_s1", 3e-4, 1), ("tc3e-4_s2", 3e-4, 2),
        ("tc1e-3_s2", 1e-3, 2), ("tc1e-3_s3", 1e-3, 3), ("tc1e-4_s2", 1e-4, 2), ("tc2e-4_s1", 2e-4, 1),
        ("tc3e-4_s3", 3e-4, 3), ("tc2e-4_s2", 2e-4, 2)]
TCS = [1e-4, 2e-4, 3e-4, 1e-3]
T_END = 10.0
REF = 1e-4
WINDOWS = [(1, 2), (3, 4), (5, 6), (7, 8), (9, 10)]  # s, window means of the time series
PROFILE_WINDOW = (8.0, 10.0)                           # s, time average of v(z)
D = 0.006


PROBES = [("probe_tc1e-4_23", 1e-4, 23, 1.0), ("probe", 1e-3, 23, 0.5), ("probe_tc1e-4_24", 1e-4, 24, 2.5),
          ("probe_tc1e-3_24", 1e-3, 24, 3.0), ("probe_tc1e-3_25", 1e-3, 25, 3.0)]


def run_all(args):
    os.makedirs(args.runs, exist_ok=True)
    if args.probes:
        for name, tc, theta, t_end in PROBES:
            out = os.path.join(os.path.dirname(args.runs.rstrip("/")), name)
            cmd = ["nice", "-n", "10", args.granrt, "dem", CASE, "--out", out, "--force", "--quiet",
                   "--set", "dem.contact_time=%g" % tc, "--set", "geometry.theta_deg=%g" % theta,
                   "--set", "run.t_end=%g" % t_end, "--set", "dem.threads=1"]
            print(" ".join(cmd), flush=True)
            subprocess.run(cmd, check=False)
    for name, tc, seed in RUNS:
        out = os.path.join(args.runs, name)
        if os.path.exists(os.path.join(out, "summary.json")):
            print("skip", name)
            continue
        cmd = ["nice", "-n", "10", args.granrt, "dem", CASE, "--out", out, "--force", "--quiet",
               "--set", "dem.contact_time=%g" % tc, "--set", "initial.seed=%d" % seed, "--set", "dem.threads=1"]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=False)  # the t_c = 1e-3 s runs abort on the overlap guard (exit 1)


def run_cost(run):
    """Moving grains, particle-steps (settling + flow), wall time and, when the run was timed by
    /usr/bin/time (its .log next to the run directory), CPU seconds."""
    n = 0
    with open(os.path.join(run, "log.txt")) as f:
        for line in f:
            m = re.search(r"particles: (\d+) small \+ (\d+) large moving", line)
            if m:
                n = int(m.group(1)) + int(m.group(2))
    summ = gp.read_summary(run)
    s = read_series(run)
    steps = s["steps"][-1] + summ.get("settle_steps", 0)
    cpu = float("nan")
    log = run.rstrip("/") + ".log"
    if os.path.exists(log):
        m = re.search(r"cpu_user=([0-9.]+) cpu_sys=([0-9.]+)", open(log).read())
        if m:
            cpu = float(m.group(1)) + float(m.group(2))
    return n, steps * n, summ.get("wall_time_s", float("nan")), cpu


def read_series(run):
    with open(os.path.join(run, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def window_mean(t, y, a, b):
    v = [yy for tt, yy in zip(t, y) if a < tt <= b + 1e-9]
    return sum(v) / len(v) if v else float("nan")


def read_profile(run, a, b):
    """x-averaged coarse-grained v(z) and phi(z), time-averaged over outputs with a < t <= b."""
    import h5py
    with h5py.File(os.path.join(run, "data.h5"), "r") as f:
        z = list(f["grid/z"][:])
    sv = [0.0] * len(z)
    sp = [0.0] * len(z)
    n = 0
    for path in sorted(glob.glob(os.path.join(run, "fields", "*.h5"))):
        with h5py.File(path, "r") as g:
            t = float(g.attrs["time"])
            if not (a < t <= b + 1e-9):
                continue
            v = g["v"][:]
            phi = g["phi"][:]
        for k in range(len(z)):
            w = sum(phi[k])
            sp[k] += w / len(phi[k])
            sv[k] += sum(phi[k][i] * v[k][i] for i in range(len(v[k]))) / w if w > 0 else 0.0
        n += 1
    return z, [s / n for s in sv], [s / n for s in sp]


def profile_metrics(z, v, phi):
    """Bed (phi >= half the bulk value): surface height, surface speed, depth-mean speed."""
    core = [phi[k] for k in range(len(z)) if 3 * D <= z[k] <= 15 * D]
    bulk = sum(core) / len(core)  # mean solid fraction of the core, 3d..15d
    bed = [k for k in range(len(z)) if phi[k] >= 0.5 * bulk]
    top = max(bed)
    vs = v[top]
    # Surface height: where phi crosses half the bulk value (linear interpolation above `top`).
    h = z[top]
    if top + 1 < len(z) and phi[top] != phi[top + 1]:
        h = z[top] + (phi[top] - 0.5 * bulk) / (phi[top] - phi[top + 1]) * (z[top + 1] - z[top])
    vmean = sum(v[k] * phi[k] for k in range(top + 1)) / sum(phi[k] for k in range(top + 1))
    # Shape: depth-mean over surface speed (Bagnold with no slip: 0.6) and the slip at the base
    # (first cell above z = 1d) over the surface speed.
    base = min(k for k in range(len(z)) if z[k] >= D)
    return {"h_over_d": h / D, "v_surface": vs, "v_depth_mean": vmean, "shape_mean_over_surface": vmean / vs,
            "v_base_over_surface": v[base] / vs, "phi_bulk": bulk}


def bagnold_alpha(z, v, phi, zbase=4.0, zeta_surface=0.5):
    """Exponent of v = v0 - A zeta^alpha over z >= zbase d and zeta >= zeta_surface d, zeta the
    overburden (solid volume per area above z, in d), as tests/dem/chute_profile_support.hpp."""
    import numpy as np
    z = np.asarray(z); v = np.asarray(v); phi = np.asarray(phi)
    dz = z[1] - z[0]
    zeta = (np.cumsum(phi[::-1])[::-1] - 0.5 * phi) * dz / D
    sel = (z >= zbase * D) & (zeta >= zeta_surface)
    x, y = zeta[sel], v[sel]

    def sse(a):
        M = np.vstack([np.ones_like(x), -x ** a]).T
        c, *_ = np.linalg.lstsq(M, y, rcond=None)
        return float(np.sum((M @ c - y) ** 2))
    lo, hi = 0.3, 4.0
    g = 0.5 * (math.sqrt(5) - 1)
    for _ in range(100):
        a1, a2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if sse(a1) < sse(a2):
            hi = a2
        else:
            lo = a1
    return 0.5 * (lo + hi)


def stats(vals):
    n = len(vals)
    m = sum(vals) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in vals) / (n - 1)) if n > 1 else float("nan")
    return m, sd


def analyze(args):
    os.makedirs(args.out, exist_ok=True)
    data = {}
    for name, tc, seed in RUNS:
        run = os.path.join(args.runs, name)
        if not os.path.exists(os.path.join(run, "timeseries.csv")):
            print("missing", name)
            continue
        s = read_series(run)
        t = s["t"]
        if t[-1] < T_END - 1e-6:  # aborted (overlap guard): time series only
            print("%s aborted at t = %.3f s (max overlap at outputs %.3f d)" % (name, t[-1], max(s["max_overlap_over_d"])))
            data[name] = {"tc": tc, "seed": seed, "series": s, "q": None, "aborted_at": t[-1]}
            continue
        q = {}
        for a, b in WINDOWS:
            q["v_%g_%g" % (a, b)] = window_mean(t, s["mean_downslope_speed"], a, b)
            q["dSI_%g_%g" % (a, b)] = window_mean(t, s["si"], a, b) - s["si"][0]
        flow = [o for tt, o in zip(t, s["max_overlap_over_d"]) if tt > 0]
        q["max_overlap_over_d"] = max(flow)
        q["median_overlap_over_d"] = sorted(flow)[len(flow) // 2]
        q["t_end"] = t[-1]
        z, v, phi = read_profile(run, *PROFILE_WINDOW)
        q.update(profile_metrics(z, v, phi))
        q["bagnold_alpha"] = bagnold_alpha(z, v, phi)
        data[name] = {"tc": tc, "seed": seed, "series": s, "q": q, "profile": (z, v, phi)}

    done = {n: r for n, r in data.items() if r["q"] is not None}
    keys = list(next(iter(done.values()))["q"].keys())
    with open(os.path.join(args.out, "cost.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["run", "t_c", "seed", "moving", "particle_steps", "wall_s", "cpu_s", "t_reached"])
        tot = 0
        for name, r in data.items():
            n, ps, wall, cpu = run_cost(os.path.join(args.runs, name))
            tot += ps
            w.writerow([name, r["tc"], r["seed"], n, "%.4g" % ps, "%.0f" % wall, "%.0f" % cpu, "%.3g" % r["series"]["t"][-1]])
        print("total particle-steps %.3g" % tot)
    with open(os.path.join(args.out, "runs.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["run", "t_c", "seed"] + keys)
        for name, r in done.items():
            w.writerow([name, r["tc"], r["seed"]] + ["%.6g" % r["q"][k] for k in keys])
        for name, r in data.items():
            if r["q"] is None:
                w.writerow([name, r["tc"], r["seed"]] + ["aborted at t = %.3f s" % r["aborted_at"]] + [""] * (len(keys) - 1))

    # Per-quantity relative difference vs the paper stiffness, with the run-to-run noise.
    # Run-to-run (seed) noise of one run, sigma: pooled over every t_c with >= 2 seeds (sample
    # variances weighted by their degrees of freedom). The difference of the seed means at t_c and
    # at the paper stiffness then has noise sigma sqrt(1/n_tc + 1/n_ref).
    compare = [k for k in keys if k not in ("t_end",)]
    rows = []
    for k in compare:
        by_tc = {tc: [r["q"][k] for r in done.values() if r["tc"] == tc] for tc in TCS}
        num = den = 0.0
        for vals in by_tc.values():
            if len(vals) > 1:
                num += stats(vals)[1] ** 2 * (len(vals) - 1)
                den += len(vals) - 1
        sigma = math.sqrt(num / den) if den else float("nan")
        ref = by_tc[REF]
        if not ref:
            continue
        mref = stats(ref)[0]
        for tc in TCS:
            vals = by_tc[tc]
            if not vals:
                continue
            m, sd = stats(vals)
            rel = (m - mref) / abs(mref) if mref else float("nan")
            noise = sigma * math.sqrt(1.0 / len(vals) + 1.0 / len(ref))
            if tc == REF:  # reference row: 0 by construction; its noise column is one run's noise
                noise = sigma
            rel_noise = noise / abs(mref) if mref else float("nan")
            rows.append([k, tc, len(vals), mref, m, sd, sigma, rel, rel_noise])
    with open(os.path.join(args.out, "differences.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "t_c", "n_seeds", "mean_tc1e-4", "mean_tc", "seed_sd_tc", "pooled_seed_sd",
                    "rel_diff", "rel_noise_1sigma"])
        for r in rows:
            w.writerow([r[0], "%g" % r[1], r[2]] + ["%.4g" % x for x in r[3:]])
    for r in rows:
        print("%-22s t_c=%-6g n=%d ref=%-10.4g mean=%-10.4g sd=%-9.3g sigma=%-9.3g rel=%+7.1f%%  noise=%5.1f%%" %
              (r[0], r[1], r[2], r[3], r[4], r[5], r[6], 100 * r[7], 100 * r[8]))

    # Relative differences of the window means vs t_c = 1e-4 s, with the 1-sigma run-to-run noise.
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for j, pre in enumerate(["v_", "dSI_"]):
        for tc, col in [(1e-4, "k"), (2e-4, "tab:green"), (3e-4, "tab:blue")]:
            xs, ys, es = [], [], []
            for r in rows:
                if re.fullmatch(pre + r"[0-9.]+_[0-9.]+", r[0]) and r[1] == tc:
                    a, b = (float(x) for x in r[0][len(pre):].split("_"))
                    xs.append(0.5 * (a + b) + (tc - 2e-4) * 300)
                    ys.append(100 * r[7])
                    es.append(100 * r[8])
            if xs:
                ax[j].errorbar(xs, ys, yerr=es, fmt="o-", color=col, capsize=3,
                               label=("t_c = 1e-4 s: one run's noise" if tc == REF else "t_c = %g s, seed mean" % tc))
        ax[j].axhspan(-5, 5, color="0.9", zorder=0)
        ax[j].axhline(0, color="0.5", lw=0.8)
        ax[j].set(xlabel="window centre (s)", ylabel="relative difference vs t_c = 1e-4 s (%)",
                  title=["mean downslope velocity (1 s windows)", "SI rise SI(t) - SI(0) (1 s windows)"][j])
        ax[j].legend(fontsize=8)
    gp.save(fig, os.path.join(args.out, "differences.png"))

    colours = {1e-4: "k", 2e-4: "tab:green", 3e-4: "tab:blue", 1e-3: "tab:red"}
    styles = {1: "-", 2: "--", 3: ":"}
    # Probes (slope choice): the same column at 23-25 deg, see docs/dem-stiffness.md.
    probes = [(n, tc, th) for n, tc, th, _ in PROBES]
    have = [(n, tc, th) for n, tc, th in probes if os.path.exists(os.path.join(os.path.dirname(args.runs.rstrip("/")), n, "timeseries.csv"))]
    if have:
        fig, ax = plt.subplots(figsize=(6, 4))
        with open(os.path.join(args.out, "probes.csv"), "w") as f:
            w = csv.writer(f)
            w.writerow(["probe", "t_c", "theta_deg", "t", "si", "mean_downslope_speed", "max_overlap_over_d"])
            for n, tc, th in have:
                s = read_series(os.path.join(os.path.dirname(args.runs.rstrip("/")), n))
                for k in range(len(s["t"])):
                    w.writerow([n, tc, th, "%.4g" % s["t"][k], "%.5g" % s["si"][k], "%.5g" % s["mean_downslope_speed"][k],
                                "%.4g" % s["max_overlap_over_d"][k]])
                ax.plot(s["t"], s["mean_downslope_speed"], color="k" if tc == 1e-4 else "tab:red",
                        ls={23: ":", 24: "-", 25: "--"}[th], label="t_c = %g s, %d deg" % (tc, th))
        ax.set(xlabel="t (s)", ylabel="mean downslope velocity (m/s)", yscale="log", ylim=(1e-3, 3),
               title="probes: W = L = 8d, H = 20d, seed 1")
        ax.legend(fontsize=8)
        gp.save(fig, os.path.join(args.out, "probes.png"))

    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for name, r in data.items():
        s = r["series"]
        lab = "t_c = %g s, seed %d" % (r["tc"], r["seed"])
        kw = dict(color=colours[r["tc"]], ls=styles[r["seed"]], lw=1.2, label=lab)
        ax[0].plot(s["t"], s["si"], **kw)
        ax[1].plot(s["t"], s["mean_downslope_speed"], **kw)
        ax[2].plot(s["t"][1:], [100 * o for o in s["max_overlap_over_d"][1:]], **kw)
    ax[0].set(xlabel="t (s)", ylabel="SI", title="segregation index")
    ax[1].set(xlabel="t (s)", ylabel="mean downslope velocity (m/s)", title="mean velocity")
    ax[2].set(xlabel="t (s)", ylabel="max overlap (% of d)", title="max overlap (at outputs)", yscale="log")
    ax[1].legend(fontsize=7)
    gp.save(fig, os.path.join(args.out, "timeseries.png"))

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for name, r in done.items():
        z, v, phi = r["profile"]
        kw = dict(color=colours[r["tc"]], ls=styles[r["seed"]], lw=1.2, label="t_c = %g s, seed %d" % (r["tc"], r["seed"]))
        top = [k for k in range(len(z)) if phi[k] > 0.1 * r["q"]["phi_bulk"]]
        zz = [z[k] / D for k in top]
        ax[0].plot([v[k] for k in top], zz, **kw)
        ax[1].plot([v[k] / r["q"]["v_surface"] for k in top], zz, **kw)
        ax[2].plot([phi[k] for k in top], zz, **kw)
    ax[0].set(xlabel="v (m/s)", ylabel="z / d", title="v(z), t in (%g, %g] s" % PROFILE_WINDOW)
    ax[1].set(xlabel="v / v_surface", ylabel="z / d", title="shape v(z) / v_surface")
    ax[2].set(xlabel="solid fraction", ylabel="z / d", title="phi(z)")
    ax[0].legend(fontsize=7)
    gp.save(fig, os.path.join(args.out, "profiles.png"))
    print("wrote", args.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["run", "analyze", "all"])
    ap.add_argument("--runs", default="runs/stiff")
    ap.add_argument("--out", default="docs/dem-stiffness")
    ap.add_argument("--granrt", default="build/app/granrt")
    ap.add_argument("--probes", action="store_true", help="run: also the slope probes")
    args = ap.parse_args()
    if args.mode in ("run", "all"):
        run_all(args)
    if args.mode in ("analyze", "all"):
        analyze(args)


if __name__ == "__main__":
    main()
