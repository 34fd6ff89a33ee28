"""Shared helpers of granrt's plotting scripts (Debian python3-matplotlib, python3-h5py)."""
import json
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)


def save(fig, path):
    """Write a PNG atomically: never a half-written figure under the final name."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def read_summary(run):
    """summary.json of a run directory as a dict ({} when absent)."""
    p = os.path.join(run, "summary.json")
    if os.path.exists(p):
        with open(p) as f:
            return json.load(f)
    return {}


def figures_dir(run):
    d = os.path.join(run, "figures")
    os.makedirs(d, exist_ok=True)
    return d
