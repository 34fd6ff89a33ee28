#!/usr/bin/python3
"""Figure of the long thick-pile Bagnold check (scripts/chute_bagnold_long.sh):
    scripts/plot_chute_bagnold.py [LOG] [OUT.png]
Reads the [bagnold] lines of the test log: per seed the time-averaged profile (z, phi, zeta, v)
and the fit v = v0 - A zeta^alpha; plots v(z) and the deficit v0 - v against the overburden zeta
(log-log) with the fitted power and the Bagnold slope 3/2."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granrt_plot as gp  # noqa: E402
from granrt_plot import plt  # noqa: E402

log = sys.argv[1] if len(sys.argv) > 1 else "runs/chute_bagnold_long.log"
out = sys.argv[2] if len(sys.argv) > 2 else "docs/dem-chute/bagnold_long.png"
profiles, fits = [], []
for line in open(log):
    if "profile over" in line:
        pts = re.findall(r"z=([-0-9.]+):phi=([-0-9.]+),zeta=([-0-9.]+),v=([-0-9.]+)", line)
        profiles.append([tuple(float(x) for x in p) for p in pts])
    m = re.search(r"alpha = ([0-9.]+) .*v0 = ([0-9.]+) m/s", line)
    if m and "over z >=" in line:
        fits.append((float(m.group(1)), float(m.group(2))))
os.makedirs(os.path.dirname(out), exist_ok=True)
fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
for k, (prof, (alpha, v0)) in enumerate(zip(profiles, fits)):
    c = "C%d" % k
    z = [p[0] for p in prof if p[1] > 0.05]
    v = [p[3] for p in prof if p[1] > 0.05]
    ax[0].plot(v, z, color=c, label="seed %d: alpha = %.3f" % (k + 1, alpha))
    core = [(p[2], v0 - p[3]) for p in prof if p[0] >= 4.0 and p[2] >= 0.5]
    ax[1].loglog([q[0] for q in core], [q[1] for q in core], "o", ms=3, color=c, label="seed %d (fit window)" % (k + 1))
    allp = [(p[2], v0 - p[3]) for p in prof if p[2] > 0.02 and v0 - p[3] > 0]
    ax[1].loglog([q[0] for q in allp], [q[1] for q in allp], "-", lw=0.6, color=c)
zz = [0.5, 11]
ax[1].loglog(zz, [0.08 * x ** 1.5 for x in zz], "k--", label="slope 3/2")
ax[1].loglog(zz, [0.25 * x for x in zz], "k:", label="slope 1")
ax[0].set(xlabel="v (m/s)", ylabel="z / d", title="v(z), H = 20d, 24 deg, (14, 30] s")
ax[1].set(xlabel="overburden zeta (d of solid)", ylabel="v0 - v (m/s)", title="deficit vs overburden")
ax[0].legend(fontsize=8)
ax[1].legend(fontsize=8)
gp.save(fig, out)
print("wrote", out)
