#!/usr/bin/python3
"""One-at-a-time sensitivity of the continuum's instability predictions to its closure coefficients.

    scripts/sensitivity.py CASE.toml CALIBRATION.toml OUT_DIR [--factor 0.2] [--granrt BIN]
                           [--entries a,b,...] [--joint a,b:FACTOR] [--no-repeat-base]
                           [--reuse] [--keep-fields] [--no-plot]
    scripts/sensitivity.py --plot-only OUT_DIR/sensitivity.csv [--out-png FILE.png]

What it computes
----------------
For every calibration entry e with base value v_e (a table ``[group.name]`` of the calibration file
with a ``value = ...`` line), two perturbed copies of the calibration file are written, with
v_e -> (1 - f) v_e and v_e -> (1 + f) v_e (f = --factor, default 0.2) and every other byte of the
file unchanged. For the base file and for each copy the script runs

    granrt stability CASE --out RUN/stability --force --quiet --set continuum.calibration=FILE
    granrt continuum CASE --out RUN/continuum --force --quiet --set continuum.calibration=FILE

and reads the two summary.json files:

    onset_s               continuum onset_time_s (lateral rms of c reaches the onset threshold)
    lambda_over_H         continuum wavelength_over_H at onset (the box holds an integer number n of
                          wavelengths, so this is W/(n H): it moves in jumps)
    si_peak, si_peak_t    continuum si.max and si.t_max_s (segregation index)
    si_final              continuum si.final
    max_transverse_ratio  continuum max_transverse_speed_over_mean_downslope
    linear_onset_s        stability onset_time_s (linear prediction)
    linear_lambda_over_H  stability wavelength_over_H (continuous in k)
    sigma_max             stability growth_rate_max_per_s (1/s)

The base case is run twice (unless --no-repeat-base) to show that the runs are deterministic: the
two base rows must agree to the last digit, so every difference between a perturbed row and the
base is the response to the coefficient, not noise.

Elasticity
----------
For a prediction Q and a coefficient v, from the pair Q_- = Q((1 - f) v), Q_+ = Q((1 + f) v) and
the base Q_0 = Q(v), the central elasticity is

    E = (dQ / Q) / (dv / v) ~ [(Q_+ - Q_-) / Q_0] / [((1 + f) v - (1 - f) v) / v]
      = (Q_+ - Q_-) / (2 f Q_0)

and the one-sided ones E_+ = (Q_+ - Q_0) / (f Q_0), E_- = (Q_0 - Q_-) / (f Q_0); E_+ != E_- says
that Q is not linear in v over +-f. With the calibration's standard error s_v of v, the onset
change that one standard error implies (one at a time, no covariance: the calibration file holds
none) is

    dQ_1sigma ~ |E| (s_v / v) Q_0

(with the one-sided E where only one side could run, e.g. no base flow at +f).

--joint a,b:FACTOR adds one row in which the listed entries are multiplied by FACTOR together
(e.g. segregation.C_size,segregation.C_dens:2 doubles the whole segregation velocity w_s, which
is linear in both coefficients); it gets no elasticity.

Outputs (OUT_DIR)
-----------------
    sensitivity.csv     one row per run: entry, factor, value, onset_s, lambda_over_H, si_peak,
                        si_peak_t, si_final, max_transverse_ratio, linear_onset_s,
                        linear_lambda_over_H, sigma_max, status
    elasticity.csv      one row per entry: entry, base_value, stderr, rel_stderr, and the central
                        (and one-sided, for the onset) elasticities of each prediction, and
                        onset_1sigma_s, linear_onset_1sigma_s
    sensitivity.png     tornado of the onset time change at -f / +f, nonlinear and linear
    cal/cal_base.toml   a copy of CALIBRATION.toml as read at the start (the base runs use it)
    cal/cal_<entry>_<factor>.toml   the perturbed calibration files
    runs/<label>/{stability,continuum}/   the runs (summary.json, timeseries.csv, log.txt; the
                        field files are deleted unless --keep-fields)

The CSV files are written to a .tmp file and renamed, so a failed sweep leaves no half-written CSV.

status is "ok", "ok, no onset by t_end" (the continuum did not become unstable: onset_s empty), or
"out of range: <loader message>" / "input error: <message>" when granrt refuses the perturbed
file with exit status 2 (bad input: a loader range check, mu_2 <= mu_s, or a slope without a
steady mu(I) base flow); those rows have no numbers. Any other failure (exit status 1, a signal, a
missing or interrupted summary.json), or any failure of the base run, stops the script with a
message and exit status 1, before any CSV is written. Bad arguments (a missing file, an entry
the calibration file does not have) give exit status 2.

Cost
----
Per run: one stability (~6-10 s) and one continuum run (~25 s at 64 x 16, t_end 180 s, on an idle
core; 35-60 s on the shared machine). Runs are sequential. 15 entries x 2 factors + 2 base runs =
32 pairs, 15-25 min.
Run it niced on a shared machine:

    nice -n 5 scripts/sensitivity.py cases/self_induced_H20_R1.5.toml calibration/columns.toml \\
        /tmp/sens/columns --granrt /tmp/sens/granrt

Measured on the flagship case (2 shared cores, niced): 1443-1538 s for calibration/columns.toml (15
entries, 33 run pairs), see docs/sensitivity.md. --reuse reads the runs already in OUT_DIR/runs
(same command, exit status 0, same calibration file content) instead of running them again, e.g.
to rewrite the CSV files and the figure after a change of this script.

Plot again from an existing CSV (matplotlib, /usr/bin/python3):

    scripts/sensitivity.py --plot-only /tmp/sens/columns/sensitivity.csv

Default entries: the closure coefficients of model.md §4 present in the file (rheology.mu_s, mu_2,
I_0; packing.phi_small, phi_large, mix_excess; segregation.C_size, C_dens, C_size_c, C_dens_c,
beta_size, beta_dens, C_p, n_I; diffusion.kappa_x, kappa_z; viscosity.factor).
viscosity.surface_layer (a regularisation depth) is perturbed only when named in --entries.

Standard library only (the calibration text is edited line by line, not parsed and rewritten);
matplotlib for the figure.
"""

import argparse
import csv
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

DEFAULT_ENTRIES = [
    "rheology.mu_s", "rheology.mu_2", "rheology.I_0",
    "packing.phi_small", "packing.phi_large", "packing.mix_excess",
    "segregation.C_size", "segregation.C_dens", "segregation.C_size_c", "segregation.C_dens_c",
    "segregation.beta_size", "segregation.beta_dens",
    "segregation.C_p", "segregation.n_I",
    "diffusion.kappa_x", "diffusion.kappa_z",
    "viscosity.factor",
]

COLUMNS = ["entry", "factor", "value", "onset_s", "lambda_over_H", "si_peak", "si_peak_t", "si_final",
           "max_transverse_ratio", "linear_onset_s", "linear_lambda_over_H", "sigma_max", "status"]

QUANTITIES = ["onset_s", "lambda_over_H", "si_peak", "si_final", "max_transverse_ratio",
              "linear_onset_s", "linear_lambda_over_H", "sigma_max"]


class SweepError(RuntimeError):
    pass


# ----------------------------------------------------------------------------- calibration text
def table_spans(lines):
    """{table name: (first line index after the header, end index)} of every [header]."""
    heads = []
    for i, ln in enumerate(lines):
        m = re.match(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$", ln)
        if m:
            heads.append((m.group(1).strip(), i))
    spans = {}
    for j, (name, i) in enumerate(heads):
        end = heads[j + 1][1] if j + 1 < len(heads) else len(lines)
        spans[name] = (i + 1, end)
    return spans


VALUE_RE = re.compile(r"^(\s*value\s*=\s*)([-+0-9.eEinfa_]+)(\s*(#.*)?)$")
STDERR_RE = re.compile(r"^\s*stderr\s*=\s*([-+0-9.eE]+)")


def read_entry(lines, spans, entry):
    """(value line index, value, stderr or None) of a calibration entry."""
    if entry not in spans:
        raise SweepError(f"entry '{entry}': no table [{entry}] in the calibration file")
    a, b = spans[entry]
    idx, val, se = None, None, None
    for i in range(a, b):
        m = VALUE_RE.match(lines[i].rstrip("\n"))
        if m and idx is None:
            idx, val = i, float(m.group(2).replace("_", ""))
        m2 = STDERR_RE.match(lines[i])
        if m2 and se is None:
            se = float(m2.group(1))
    if idx is None:
        raise SweepError(f"entry '{entry}': table [{entry}] has no 'value = NUMBER' line")
    return idx, val, se


def perturbed_text(lines, spans, scale):
    """Copy of the calibration text with each entry's value multiplied by scale[entry]."""
    out = list(lines)
    for entry, f in scale.items():
        idx, val, _ = read_entry(lines, spans, entry)
        m = VALUE_RE.match(lines[idx].rstrip("\n"))
        nl = "\n" if lines[idx].endswith("\n") else ""
        out[idx] = f"{m.group(1)}{val * f:.10g}{m.group(3)}{nl}"
    return "".join(out)


# ----------------------------------------------------------------------------- granrt runs
def granrt_error(stderr_text):
    msgs = [ln.split("granrt: error:", 1)[1].strip() for ln in stderr_text.splitlines() if "granrt: error:" in ln]
    if msgs:
        return msgs[-1]
    tail = [ln for ln in stderr_text.splitlines() if ln.strip()]
    return tail[-1] if tail else "(no message)"


def run_one(binary, sub, case, cal, out_dir, keep_fields, reuse=False):
    """Run `granrt sub`; return (summary dict, None, wall) or (None, status string, wall) on exit status 2.

    With reuse, a run directory whose sensitivity_command.log records the same command, exit
    status 0 and the same calibration file content (sha256), and whose summary.json is complete, is
    read instead of run again."""
    cmd = [binary, sub, case, "--out", out_dir, "--force", "--quiet",
           "--set", f"continuum.calibration={cal}"]
    os.makedirs(out_dir, exist_ok=True)
    logp, sj = os.path.join(out_dir, "sensitivity_command.log"), os.path.join(out_dir, "summary.json")
    with open(cal, "rb") as f:
        cal_sha = "calibration sha256 " + hashlib.sha256(f.read()).hexdigest()
    if reuse and os.path.isfile(logp) and os.path.isfile(sj):
        with open(logp) as f:
            head = [f.readline().rstrip("\n"), f.readline(), f.readline().rstrip("\n")]
        if head[0] == " ".join(cmd) and head[1].startswith("exit status 0,") and head[2] == cal_sha:
            with open(sj) as f:
                s = json.load(f)
            if not s.get("interrupted"):
                return s, None, 0.0
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    with open(os.path.join(out_dir, "sensitivity_command.log"), "w") as f:
        f.write(" ".join(cmd) + f"\nexit status {p.returncode}, {wall:.1f} s wall\n{cal_sha}\n--- stdout\n{p.stdout}\n--- stderr\n{p.stderr}")
    if p.returncode == 2:
        msg = granrt_error(p.stderr)
        kind = "out of range" if ("out of range" in msg or "must exceed" in msg) else "input error"
        return None, f"{kind}: {msg}", wall
    if p.returncode != 0:
        raise SweepError(f"granrt {sub} failed (exit status {p.returncode}) with {cal}:\n  {' '.join(cmd)}\n  "
                         f"{granrt_error(p.stderr)}")
    if not os.path.isfile(sj):
        raise SweepError(f"granrt {sub} exited 0 but wrote no {sj}")
    with open(sj) as f:
        s = json.load(f)
    if s.get("interrupted"):
        raise SweepError(f"granrt {sub}: {sj} says the run was interrupted")
    if not keep_fields:
        for junk in ("data.h5", "data.xdmf", "fields", "particles", "checkpoints"):
            pth = os.path.join(out_dir, junk)
            if os.path.isdir(pth):
                shutil.rmtree(pth)
            elif os.path.exists(pth):
                os.remove(pth)
    return s, None, wall


def num(x):
    return float(x) if isinstance(x, (int, float)) and math.isfinite(float(x)) else None


def run_pair(args, cal, label):
    base = os.path.join(args.out_dir, "runs", label)
    row = {k: None for k in QUANTITIES}
    statuses = []
    st, err_s, w1 = run_one(args.granrt, "stability", args.case, cal, os.path.join(base, "stability"), args.keep_fields,
                           args.reuse)
    if err_s:
        statuses.append(err_s)
    else:
        row["linear_onset_s"] = num(st.get("onset_time_s"))
        row["linear_lambda_over_H"] = num(st.get("wavelength_over_H"))
        row["sigma_max"] = num(st.get("growth_rate_max_per_s"))
    co, err_c, w2 = run_one(args.granrt, "continuum", args.case, cal, os.path.join(base, "continuum"), args.keep_fields,
                           args.reuse)
    if err_c:
        if err_c not in statuses:
            statuses.append(err_c)
    else:
        si = co.get("si", {})
        row["onset_s"] = num(co.get("onset_time_s"))
        row["lambda_over_H"] = num(co.get("wavelength_over_H"))
        row["si_peak"] = num(si.get("max"))
        row["si_peak_t"] = num(si.get("t_max_s"))
        row["si_final"] = num(si.get("final"))
        row["max_transverse_ratio"] = num(co.get("max_transverse_speed_over_mean_downslope"))
        if row["onset_s"] is None or not co.get("unstable", False):
            row["onset_s"] = None
            statuses.append("ok, no onset by t_end")
    row["status"] = "; ".join(statuses) if statuses else "ok"
    print(f"  {label:40s} onset {fmt(row['onset_s'])} s, lambda/H {fmt(row['lambda_over_H'])}, "
          f"linear onset {fmt(row['linear_onset_s'])} s, sigma {fmt(row['sigma_max'])} 1/s  "
          f"[{row['status']}] ({w1 + w2:.0f} s)", flush=True)
    return row


def fmt(x, p=4):
    return "-" if x is None else f"{x:.{p}g}"


# ----------------------------------------------------------------------------- elasticities
def elasticities(rows, f):
    base = next(r for r in rows if r["entry"] == "base")
    out = []
    by = {}
    for r in rows:
        by.setdefault(r["entry"], {})[r["factor"]] = r
    for entry, d in by.items():
        if entry in ("base", "base-repeat") or "+" in entry:
            continue
        lo, hi = d.get(round(1 - f, 12)), d.get(round(1 + f, 12))
        e = {"entry": entry, "base_value": base_values[entry][0], "stderr": base_values[entry][1]}
        v, se = e["base_value"], e["stderr"]
        e["rel_stderr"] = se / abs(v) if (se is not None and v) else None
        for q in QUANTITIES:
            q0 = base[q]
            qm = lo[q] if lo else None
            qp = hi[q] if hi else None
            e[f"E_{q}"] = (qp - qm) / (2 * f * q0) if None not in (qm, qp, q0) and q0 != 0 else None
            if q in ("onset_s", "linear_onset_s"):
                e[f"E_{q}_minus"] = (q0 - qm) / (f * q0) if None not in (qm, q0) and q0 != 0 else None
                e[f"E_{q}_plus"] = (qp - q0) / (f * q0) if None not in (qp, q0) and q0 != 0 else None
        for q, name in (("onset_s", "onset_1sigma_s"), ("linear_onset_s", "linear_onset_1sigma_s")):
            # central elasticity; the one-sided one where only one side ran (e.g. no base flow at +f)
            E = next((x for x in (e[f"E_{q}"], e[f"E_{q}_minus"], e[f"E_{q}_plus"]) if x is not None), None)
            e[name] = abs(E) * e["rel_stderr"] * base[q] if None not in (E, e["rel_stderr"], base[q]) else None
        out.append(e)
    return out


base_values = {}


# ----------------------------------------------------------------------------- CSV
def cell(x):
    if x is None:
        return ""
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)


def write_csv(path, fields, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for r in rows:
            w.writerow([cell(r.get(k)) for k in fields])
    os.replace(tmp, path)


def read_csv(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k in r:
                if k not in ("entry", "status") and r[k] != "":
                    r[k] = float(r[k])
                elif r[k] == "":
                    r[k] = None
            rows.append(r)
    return rows


# ----------------------------------------------------------------------------- figure
def tornado(rows, png, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    base = next(r for r in rows if r["entry"] == "base")
    by = {}
    for r in rows:
        if r["entry"] in ("base", "base-repeat") or "+" in r["entry"]:
            continue
        by.setdefault(r["entry"], []).append(r)
    panels = [("onset_s", "continuum onset"), ("linear_onset_s", "linear-stability onset")]
    fig, axes = plt.subplots(1, 2, figsize=(11, 0.42 * max(len(by), 4) + 1.6), sharey=True)

    def spread(entry):
        vals = [r["onset_s"] for r in by[entry] if r["onset_s"] is not None]
        return max(abs(v - base["onset_s"]) for v in vals) if vals else -1.0

    order = sorted(by, key=spread)
    for ax, (q, label) in zip(axes, panels):
        q0 = base[q]
        for y, entry in enumerate(order):
            for r in sorted(by[entry], key=lambda r: r["factor"]):
                if r[q] is None:
                    ax.text(0, y + (-0.2 if r["factor"] < 1 else 0.2), "  " + (r["status"] or "")[:40],
                            fontsize=6, va="center", color="0.4")
                    continue
                d = r[q] - q0
                col = "tab:blue" if r["factor"] < 1 else "tab:red"
                ax.barh(y + (-0.2 if r["factor"] < 1 else 0.2), d, height=0.38, left=0, color=col, alpha=0.8)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(f"{label}: base {q0:.3g} s", fontsize=10)
        ax.set_xlabel("onset change (s)")
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(order)))
    axes[0].set_yticklabels(order, fontsize=8)
    from matplotlib.patches import Patch
    f = next((1 - r["factor"] for r in rows if r["factor"] is not None and r["factor"] < 1), 0.2)
    axes[1].legend(handles=[Patch(color="tab:blue", label=f"value x {1 - f:g}"),
                            Patch(color="tab:red", label=f"value x {1 + f:g}")], fontsize=8, loc="lower right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, png)
    print(f"wrote {png}")


# ----------------------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", nargs="?")
    ap.add_argument("calibration", nargs="?")
    ap.add_argument("out_dir", nargs="?")
    ap.add_argument("--factor", type=float, default=0.2, help="relative perturbation f (default 0.2: x0.8, x1.2)")
    ap.add_argument("--granrt", default="build/app/granrt", help="granrt binary (default build/app/granrt)")
    ap.add_argument("--entries", default=None, help="comma-separated entries (default: the closure coefficients present)")
    ap.add_argument("--joint", action="append", default=[], metavar="a,b:FACTOR",
                    help="extra run with the listed entries multiplied by FACTOR together (repeatable)")
    ap.add_argument("--no-repeat-base", action="store_true", help="run the base only once")
    ap.add_argument("--reuse", action="store_true",
                    help="read runs already in OUT_DIR/runs made by the same command (exit status 0) instead of rerunning")
    ap.add_argument("--keep-fields", action="store_true", help="keep data.h5/fields of every run")
    ap.add_argument("--no-plot", action="store_true", help="no tornado figure")
    ap.add_argument("--plot-only", metavar="CSV", help="only draw the tornado from an existing sensitivity.csv")
    ap.add_argument("--out-png", default=None, help="figure path (default OUT_DIR/sensitivity.png)")
    args = ap.parse_args()

    if args.plot_only:
        rows = read_csv(args.plot_only)
        png = args.out_png or os.path.join(os.path.dirname(os.path.abspath(args.plot_only)), "sensitivity.png")
        tornado(rows, png, os.path.basename(os.path.dirname(os.path.abspath(args.plot_only))))
        return 0
    if not (args.case and args.calibration and args.out_dir):
        ap.error("CASE.toml CALIBRATION.toml OUT_DIR are required (or --plot-only CSV)")
    if not (0 < args.factor < 1):
        ap.error("--factor must be in (0, 1)")
    for p, what in ((args.case, "case"), (args.calibration, "calibration file")):
        if not os.path.isfile(p):
            ap.error(f"{what} '{p}' does not exist")
    if not (os.path.isfile(args.granrt) and os.access(args.granrt, os.X_OK)):
        ap.error(f"granrt binary '{args.granrt}' is not an executable file")
    args.granrt = os.path.abspath(args.granrt)

    with open(args.calibration) as fh:
        lines = fh.readlines()
    spans = table_spans(lines)
    if args.entries:
        entries = [e.strip() for e in args.entries.split(",") if e.strip()]
    else:
        entries = [e for e in DEFAULT_ENTRIES if e in spans]
    joints = []
    try:
        for e in entries:
            idx, v, se = read_entry(lines, spans, e)
            base_values[e] = (v, se)
        for j in args.joint:
            names, _, fac = j.rpartition(":")
            names = [n.strip() for n in names.split(",") if n.strip()]
            if not names:
                ap.error(f"--joint '{j}': expected a,b:FACTOR")
            for n in names:
                read_entry(lines, spans, n)
            joints.append((names, float(fac)))
    except (SweepError, ValueError) as ex:
        ap.error(f"{args.calibration}: {ex}")

    f = args.factor
    os.makedirs(os.path.join(args.out_dir, "cal"), exist_ok=True)
    # The base runs read a copy of the text the perturbations are made from, so the sweep stays
    # consistent if the calibration file is rewritten while it runs.
    cal_base = os.path.abspath(os.path.join(args.out_dir, "cal", "cal_base.toml"))
    with open(cal_base, "w") as fh:
        fh.write("".join(lines))
    t_start = time.time()
    print(f"sensitivity of {args.case} to {len(entries)} entries of {args.calibration}, x{1 - f:g} and x{1 + f:g}; "
          f"{args.granrt}", flush=True)

    rows = []
    try:
        for label in (["base", "base-repeat"] if not args.no_repeat_base else ["base"]):
            r = run_pair(args, cal_base, label)
            if r["status"] not in ("ok", "ok, no onset by t_end"):
                raise SweepError(f"the base run failed: {r['status']}")
            r.update(entry=label, factor=1.0, value=None)
            rows.append(r)
        if len(rows) == 2:
            diff = [q for q in QUANTITIES if rows[0][q] != rows[1][q]]
            print("  base repeated: " + ("identical in every quantity" if not diff else "DIFFERS in " + ", ".join(diff)),
                  flush=True)
        for e in entries:
            for fac in (round(1 - f, 12), round(1 + f, 12)):
                if base_values[e][0] == 0.0:
                    print(f"  {e}: value 0, a relative perturbation does nothing; skipped", flush=True)
                    rows.append({"entry": e, "factor": fac, "value": 0.0, "status": "value 0: not perturbed"})
                    continue
                cal = os.path.abspath(os.path.join(args.out_dir, "cal", f"cal_{e}_{fac:g}.toml"))
                with open(cal, "w") as fh:
                    fh.write(perturbed_text(lines, spans, {e: fac}))
                r = run_pair(args, cal, f"{e}_{fac:g}")
                r.update(entry=e, factor=fac, value=base_values[e][0] * fac)
                rows.append(r)
        for names, fac in joints:
            label = "+".join(names)
            cal = os.path.abspath(os.path.join(args.out_dir, "cal", f"cal_{label}_{fac:g}.toml"))
            with open(cal, "w") as fh:
                fh.write(perturbed_text(lines, spans, {n: fac for n in names}))
            r = run_pair(args, cal, f"{label}_{fac:g}")
            r.update(entry=label, factor=fac, value=None)
            rows.append(r)
    except SweepError as ex:
        print(f"sensitivity.py: error: {ex}\nno CSV written (runs so far are in {args.out_dir}/runs)", file=sys.stderr)
        return 1

    write_csv(os.path.join(args.out_dir, "sensitivity.csv"), COLUMNS, rows)
    el = elasticities(rows, f)
    efields = ["entry", "base_value", "stderr", "rel_stderr"] + \
        [k for q in QUANTITIES for k in ([f"E_{q}"] + ([f"E_{q}_minus", f"E_{q}_plus"] if q in ("onset_s", "linear_onset_s") else []))] + \
        ["onset_1sigma_s", "linear_onset_1sigma_s"]
    write_csv(os.path.join(args.out_dir, "elasticity.csv"), efields, el)
    print(f"wrote {args.out_dir}/sensitivity.csv, {args.out_dir}/elasticity.csv; {time.time() - t_start:.0f} s wall")
    for e in sorted(el, key=lambda e: -abs(e["E_onset_s"] or 0)):
        print(f"  {e['entry']:24s} E(onset) {fmt(e['E_onset_s'], 3):>7s}  E(linear onset) {fmt(e['E_linear_onset_s'], 3):>7s}"
              f"  E(lambda) {fmt(e['E_lambda_over_H'], 3):>7s}  rel stderr {fmt(e['rel_stderr'], 2)}")
    if not args.no_plot:
        try:
            tornado(rows, args.out_png or os.path.join(args.out_dir, "sensitivity.png"),
                    f"{os.path.basename(args.case)}, {os.path.basename(args.calibration)}: value x{1 - f:g} / x{1 + f:g}")
        except ImportError as ex:
            print(f"sensitivity.py: error: no figure ({ex}); run with /usr/bin/python3 or --no-plot", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
