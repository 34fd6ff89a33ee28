#!/usr/bin/python3
"""Convergence figures of docs/verification.md and docs/performance-continuum.md.

  scripts/plot_verification.py [--run] [BUILD_DIR]

--run first (re)creates the run directories under runs/verification/ with BUILD_DIR/app/granrt
(default build): the van Keken et al. (1997) benchmark at 58x32 (rtol 1e-4), 74x40 and 92x50
(rtol 1e-5), and the demo case at 64x16 (every_rhs rtol 1e-4 and 1e-3, per_step, every_rhs tight
reference rtol 1e-6 atol 1e-9), 96x24 and 128x32 (every_rhs). That takes ~30 min of CPU on the
2-core development machine. Without --run the existing run directories are plotted.
Figures (docs/figures/): vankeken_vrms.png, vankeken_convergence.png, demo_resolution_si.png.
Needs Debian's python3-matplotlib.
"""
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = os.path.join(ROOT, "runs", "verification")
FIG = os.path.join(ROOT, "docs", "figures")
T_PUB, V_PUB = 208.99, 3.0916e-3  # van Keken et al. 1997, case 1a, first v_rms peak

VK = {"vk32": (58, 32, "1e-4"), "vk40": (74, 40, "1e-5"), "vk50": (92, 50, "1e-5")}
DEMO = {
    "g64er2": ["--set", "continuum.nx=64", "--set", "continuum.nz=16"],
    "g64r3": ["--set", "continuum.nx=64", "--set", "continuum.nz=16", "--set", "continuum.rtol=1e-3"],
    "g64ps": ["--set", "continuum.nx=64", "--set", "continuum.nz=16", "--set", "continuum.coupling=per_step"],
    "g64ref": ["--set", "continuum.nx=64", "--set", "continuum.nz=16", "--set", "continuum.rtol=1e-6",
               "--set", "continuum.atol=1e-9"],
    "g96er": ["--set", "continuum.nx=96", "--set", "continuum.nz=24"],
    "g128er": ["--set", "continuum.nx=128", "--set", "continuum.nz=32"],
}


def series(run):
    with open(os.path.join(RUNS, run, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def first_peak(t, v):
    for j in range(1, len(v) - 1):
        if v[j] >= v[j - 1] and v[j] >= v[j + 1]:
            a, b, c = v[j - 1], v[j], v[j + 1]
            d = 0.5 * (a - c) / (a - 2 * b + c)
            return t[j] + d * (t[j] - t[j - 1]), b - 0.25 * (a - c) * d
    raise RuntimeError("no peak")


def run_all(build):
    exe = os.path.join(build, "app", "granrt")
    env = dict(os.environ, GRANRT_PLOT_SCRIPT="/nonexistent", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    vk = os.path.join(ROOT, "benchmarks", "vankeken1997_isoviscous_rt", "case.toml")
    for name, (nx, nz, rtol) in VK.items():
        subprocess.run([exe, "continuum", vk, "--out", os.path.join(RUNS, name), "--force", "--quiet",
                        "--set", f"continuum.nx={nx}", "--set", f"continuum.nz={nz}", "--set", f"continuum.rtol={rtol}"],
                       check=True, env=env)
    demo = os.path.join(ROOT, "cases", "self_induced_H20_R1.5.toml")
    for name, extra in DEMO.items():
        subprocess.run([exe, "continuum", demo, "--out", os.path.join(RUNS, name), "--force", "--quiet"] + extra,
                       check=True, env=env)


def main():
    args = [a for a in sys.argv[1:] if a != "--run"]
    if "--run" in sys.argv:
        run_all(args[0] if args else os.path.join(ROOT, "build"))
    os.makedirs(FIG, exist_ok=True)

    # van Keken: v_rms(t) and the peak errors against the grid spacing
    fig, ax = plt.subplots(figsize=(6.4, 4))
    hs, et, ev = [], [], []
    for name, (nx, nz, rtol) in VK.items():
        s = series(name)
        ax.plot(s["t"], s["vrms"], label=f"{nx}x{nz} (rtol {rtol})")
        tp, vp = first_peak(s["t"], s["vrms"])
        hs.append(1.0 / nz)
        et.append(100 * (tp / T_PUB - 1))
        ev.append(100 * (vp / V_PUB - 1))
        print(f"vanKeken {nx}x{nz}: t_peak {tp:.3f} ({et[-1]:+.3f}%), v_peak {vp:.6e} ({ev[-1]:+.3f}%)")
    ax.plot([T_PUB], [V_PUB], "k*", ms=12, label="van Keken et al. 1997")
    ax.set_xlabel("t (H^2/kappa)")
    ax.set_ylabel("v_rms (kappa/H)")
    ax.set_title("Isoviscous RT benchmark (case 1a)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "vankeken_vrms.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(hs, et, "o-", label="first peak time")
    ax.plot(hs, ev, "s-", label="first peak v_rms")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("dz / H")
    ax.set_ylabel("error vs published (%)")
    ax.set_xlim(0, max(hs) * 1.1)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "vankeken_convergence.png"), dpi=120)

    # demo case: SI(t) across resolutions and couplings
    fig, ax = plt.subplots(figsize=(7, 4))
    labels = {"g64ref": "64x16 every_rhs rtol 1e-6 (reference)", "g64er2": "64x16 every_rhs rtol 1e-4 (demo)",
              "g64r3": "64x16 every_rhs rtol 1e-3", "g64ps": "64x16 per_step rtol 1e-4",
              "g96er": "96x24 every_rhs", "g128er": "128x32 every_rhs"}
    for name, lab in labels.items():
        if not os.path.exists(os.path.join(RUNS, name, "timeseries.csv")):
            continue
        s = series(name)
        with open(os.path.join(RUNS, name, "summary.json")) as f:
            summ = json.load(f)
        ax.plot(s["t"], s["si"], label=f"{lab}: onset {summ['onset_time_s']:.2f} s, "
                                       f"lambda/H {summ['wavelength_over_H']:.2f}",
                ls="--" if "ref" in name else "-")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("SI")
    ax.set_title("self_induced_H20_R1.5: resolution and coupling")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "demo_resolution_si.png"), dpi=120)


if __name__ == "__main__":
    main()
