#!/usr/bin/python3
"""Validation report of wcmps (issue 3): validation.md and its plots from the run folders that
tools/run_validation.sh writes.

Usage: tools/validation_report.py RUNS_DIR

Every error is read from the runs' summary.json (computed by the engine,
engine/analysis/validation.cpp); this script tabulates, fits the observed order of convergence
and plots. One diagnostic is computed here, from the snapshots: the LaRocque discharge at the
velocity gauge (a mass balance) against Ritter's, an analysis of why the velocity errors stay
large, not an error the engine reports. Units: SI.
"""
import argparse
import glob
import json
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The reference paper's WC-MPS errors against the LaRocque experiment (paper.md).
PAPER = {("surface", 0.5): 0.0145, ("surface", 1.0): 0.0066, ("surface", 2.0): 0.0076,
         ("velocity", 0.5): 0.010, ("velocity", 1.0): 0.034, ("velocity", 1.5): 0.042}


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def load_runs(root):
    runs = {}
    for s in sorted(glob.glob(os.path.join(root, "*", "summary.json"))):
        with open(s) as f:
            runs[os.path.basename(os.path.dirname(s))] = json.load(f)
    return runs


def family(name):
    """Run name without its resolution: 'zhou_l0_0.01' -> 'zhou'."""
    for tag in ("_l0_", "_a"):
        if tag in name:
            return name[: name.rindex(tag)]
    return name


METHOD_NAMES = {"wcmps": "WC-MPS", "mps": "implicit MPS", "iisph": "IISPH"}
METHOD_STYLES = {"wcmps": "-", "mps": "--", "iisph": ":"}


def split_family(fam):
    """'zhou__mps' -> ('zhou', 'mps'); 'zhou' -> ('zhou', 'wcmps') (run_validation.sh names)."""
    if "__" in fam:
        case, method = fam.split("__", 1)
        return case, method
    return fam, "wcmps"


def error_rows(runs):
    rows = []
    for name, s in runs.items():
        l0 = s["derived"]["l0_m"]
        for q, e in s.get("errors", {}).items():
            if "times" in e:
                for t in e["times"]:
                    rows.append(dict(run=name, family=family(name), case=split_family(family(name))[0],
                                     method=split_family(family(name))[1],
                                     quantity=f"{q} t={t['t_s']:g} s",
                                     q=q, t=t["t_s"], l0=l0, rmse=t["rmse"], norm=t["rmse_over_H"],
                                     lp=None, peak=None, arrival=None, valid=t["valid"],
                                     solution=e.get("solution", ""), wall=s["run"]["wall_time_s"]))
            elif "rmse" in e:
                rows.append(dict(run=name, family=family(name), case=split_family(family(name))[0],
                                 method=split_family(family(name))[1], quantity=q, q=q, t=None,
                                 l0=l0,
                                 rmse=e["rmse"], norm=e["rmse_over_norm"],
                                 lp=e.get("rmse_lowpass"), peak=e.get("peak_error_rel"),
                                 arrival=e.get("arrival_error_s"), valid=True,
                                 solution=e.get("solution", e.get("reference", "")),
                                 wall=s["run"]["wall_time_s"]))
    return rows


def order(l0s, errs):
    """Least-squares slope of log(error) against log(l0)."""
    if len(l0s) < 2 or min(errs) <= 0:
        return None
    return float(np.polyfit(np.log(l0s), np.log(errs), 1)[0])


def self_convergence(runs, out, fam, probes, smooth_s=0.0):
    """Numerical error of each coarser run against the finest one of the same family: RMSE of
    the probe series over their common time span (probes.csv is sampled uniformly, at the same
    interval at every resolution). smooth_s > 0: a moving average first (noisy wall pressure).
    Returns [(probe, [l0...], [rmse vs finest...], order)] with the order of the two coarser
    runs, log(e1/e2)/log(l0_1/l0_2)."""
    members = sorted((n for n in runs if family(n) == fam),
                     key=lambda n: -runs[n]["derived"]["l0_m"])
    if len(members) < 3:
        return []
    series = {}
    for n in members:
        h, d = read_csv(os.path.join(out, n, "probes.csv"))
        series[n] = (h, d)
    res = []
    hf, df = series[members[-1]]
    for probe in probes:
        col = [c for c in hf if c.startswith(probe + "_")]
        if not col:
            continue
        col = col[0]

        def values(n):
            h, d = series[n]
            v = d[:, h.index(col)]
            if smooth_s > 0:
                k = max(1, int(round(smooth_s / (d[1, 0] - d[0, 0]))))
                v = np.convolve(v, np.ones(k) / k, mode="same")
            return d[:, 0], v

        tf, vf = values(members[-1])
        l0s, errs = [], []
        for n in members[:-1]:
            t, v = values(n)
            m = min(len(t), len(tf))
            errs.append(float(np.sqrt(np.mean((v[:m] - np.interp(t[:m], tf, vf)) ** 2))))
            l0s.append(runs[n]["derived"]["l0_m"])
        p = None
        if len(errs) >= 2 and errs[0] > 0 and errs[1] > 0:
            p = math.log(errs[0] / errs[1]) / math.log(l0s[0] / l0s[1])
        res.append((probe, l0s, errs, runs[members[-1]]["derived"]["l0_m"], p))
    return res


def fmt(v, f="{:.4g}"):
    return "" if v is None else f.format(v)


def plot_series(runs, fam, probes, fname, title, out, t_scale=1.0, v_scale=1.0, xlabel="t [s]",
                lowpass=False):
    # Every method's runs of the case: WC-MPS as solid lines, the comparators dashed/dotted.
    members = sorted((n for n in runs if split_family(family(n))[0] == fam),
                     key=lambda n: (split_family(family(n))[1] != "wcmps",
                                    split_family(family(n))[1], -runs[n]["derived"]["l0_m"]))
    if not members:
        return None
    wc = [n for n in members if family(n) == fam]
    fig, axes = plt.subplots(len(probes), 1, figsize=(9, 3 * len(probes)), squeeze=False)
    for ax, (probe, label) in zip(axes[:, 0], probes):
        for n in members:
            s = runs[n]
            h, d = read_csv(os.path.join(out, n, "probes.csv"))
            col = [c for c in h if c.startswith(probe + "_")][0]
            v = d[:, h.index(col)]
            if lowpass:
                k = max(1, int(round(0.01 / (d[1, 0] - d[0, 0]))))
                v = np.convolve(v, np.ones(k) / k, mode="same")
            m = split_family(family(n))[1]
            ax.plot(d[:, 0] / t_scale, v / v_scale, METHOD_STYLES.get(m, "-."), lw=1,
                    label=f"{METHOD_NAMES.get(m, m)}, l0 = {s['derived']['l0_m']:.4g} m")
        ref_run = (wc or members)[-1]
        s = runs[ref_run]
        for p in s["probes"]:
            if p["name"] == probe and p["reference"] and p["reference"] != "shallow_water":
                _, r = read_csv(os.path.join(s["case"]["case_dir"], p["reference"]))
                tr = r[:, 0] * p["reference_t_scale"] - s["reference_time_origin_s"]
                keep = (tr >= 0) & (tr <= s["run"]["simulated_time_s"])
                ax.plot(tr[keep] / t_scale, r[keep, 1] * p["reference_value_scale"] / v_scale, "o",
                        ms=4, mfc="none", color="tab:red", label="experiment")
            if p["name"] == probe and p["reference"] == "shallow_water":
                ha, da = read_csv(os.path.join(out, ref_run, "analytic.csv"))
                ax.plot(da[:, 0] / t_scale, da[:, ha.index(p["column"])] / v_scale, "k--", lw=1,
                        label=s["errors"][probe]["solution"])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel(xlabel)
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out, fname)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fname


def plot_profiles(runs, fam, out, fname, title):
    members = sorted((n for n in runs if family(n) == fam),
                     key=lambda n: -runs[n]["derived"]["l0_m"])
    if not members:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    for n, ls in zip(members, ["-", "-", "-"]):
        l0 = runs[n]["derived"]["l0_m"]
        for ax, prof in zip(axes, ["surface", "velocity"]):
            f = os.path.join(out, n, "profiles", prof + ".csv")
            if not os.path.exists(f):
                continue
            _, d = read_csv(f)
            times = sorted(set(d[:, 0]) - {0.0})
            for k, t in enumerate(times):
                m = d[:, 0] == t
                c = plt.cm.viridis(0.9 * k / max(1, len(times) - 1))
                alpha = 0.35 + 0.65 * (l0 == runs[members[-1]]["derived"]["l0_m"])
                if prof == "surface":
                    ax.plot(d[m, 1], d[m, 2], ls, color=c, alpha=alpha, lw=1,
                            label=f"t = {t:g} s, l0 = {l0:g}")
                else:
                    ax.plot(d[m, 2], d[m, 1], ls, color=c, alpha=alpha, lw=1,
                            label=f"t = {t:g} s, l0 = {l0:g}")
    finest = members[-1]
    for ax, prof in zip(axes, ["surface", "velocity"]):
        f = os.path.join(out, finest, "profiles", prof + "_analytic.csv")
        if os.path.exists(f):
            _, a = read_csv(f)
            for k, t in enumerate(sorted(set(a[:, 0]))):
                m = a[:, 0] == t
                c = plt.cm.viridis(0.9 * k / max(1, len(set(a[:, 0])) - 1))
                if prof == "surface":
                    ax.plot(a[m, 1], a[m, 2], "--", color=c, lw=1.5)
                else:
                    ax.plot(a[m, 2], a[m, 1], "--", color=c, lw=1.5)
    axes[0].set_xlabel("x [m]")
    axes[0].set_ylabel("depth [m]")
    axes[1].set_xlabel("u [m/s] (30 cm upstream of the gate)")
    axes[1].set_ylabel("y [m]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    fig.suptitle(title + " (dashed: Ritter 1892)")
    fig.tight_layout()
    path = os.path.join(out, fname)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fname


def ritter_discharge(x, t, x0, h0, g):
    """Ritter (1892) discharge per unit width q = h u at x, t for a dry-bed release of depth h0 at
    x0 [m^2/s]: u = 2/3 (c0 + xi), h = (2 c0 - xi)^2 / (9 g), xi = (x - x0)/t, in the fan
    -c0 < xi < 2 c0 (method.md; engine/analysis/shallow_water.cpp), 0 upstream of the fan's
    head."""
    c0 = math.sqrt(g * h0)
    xi = (x - x0) / t
    if xi <= -c0:
        return 0.0
    xi = min(xi, 2 * c0)
    return 2.0 / 3.0 * (c0 + xi) * (2 * c0 - xi) ** 2 / (9 * g)


def gauge_discharge(run_dir):
    """Discharge through the velocity gauge of a LaRocque run from a mass balance: the fluid
    volume upstream of the gauge, N l0^2 per unit width (a particle's mass over rho0) in each
    snapshot, and q = -dV/dt by central differences [m^2/s]. Independent of the velocity probe:
    it checks that the probe's depth-averaged velocity deficit against Ritter is the flow's.
    Returns (t, q, q_ritter, T = t sqrt(g/H)) or None without snapshots."""
    with open(os.path.join(run_dir, "case.toml"), "rb") as f:
        c = tomllib.load(f)
    snaps = sorted(glob.glob(os.path.join(run_dir, "snapshots", "snap_*.h5")))
    gauge = c.get("probes", {}).get("velocity", {})
    if len(snaps) < 3 or gauge.get("kind") != "velocity_profile":
        return None
    xg = gauge["x"]
    x0 = c["water"]["reservoir"]["x_max"]
    h0 = c["water"]["reservoir"]["y_max"] - c["water"]["reservoir"]["y_min"]
    g = c["physics"]["gravity"]
    l0 = c["particles"]["spacing"]
    ts, vs = [], []
    for s in snaps:
        with h5py.File(s, "r") as h:
            kind = h["kind"][:]
            x = h["x"][:]
            ts.append(float(h.attrs["time_s"]))
            vs.append(np.count_nonzero((kind == 0) & (x < xg)) * l0 * l0)
    ts, vs = np.array(ts), np.array(vs)
    t = ts[1:-1]
    q = -(vs[2:] - vs[:-2]) / (ts[2:] - ts[:-2])
    qr = np.array([ritter_discharge(xg, tt, x0, h0, g) for tt in t])
    return t, q, qr, t * math.sqrt(g / h0)


def larocque_discharge(runs, out, fname):
    """Table rows and a plot of the gauge discharge against Ritter for every LaRocque run."""
    names = sorted((n for n in runs if split_family(family(n))[0].startswith("larocque")),
                   key=lambda n: (family(n), -runs[n]["derived"]["l0_m"]))
    series = {}
    for n in names:
        d = gauge_discharge(os.path.join(out, n))
        if d is not None:
            series[n] = d
    if not series:
        return None, []
    rows = []
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for n, (t, q, qr, tt) in series.items():
        case, m = split_family(family(n))
        l0 = runs[n]["derived"]["l0_m"]
        # Table: the velocity probe's times that are snapshot times.
        for p in runs[n].get("errors", {}).get("velocity", {}).get("times", []):
            k = np.argmin(abs(t - p["t_s"]))
            if abs(t[k] - p["t_s"]) < 1e-6 and qr[k] > 0:
                rows.append(f"| {case} | {METHOD_NAMES.get(m, m)} | {l0:.4g} | {p['t_s']:g} "
                            f"| {q[k]:.4f} | {qr[k]:.4f} | {q[k] / qr[k] - 1:+.1%} |")
        ok = qr > 0.5 * qr.max()  # not the fan's head, where q_Ritter -> 0
        ax.plot(tt[ok], q[ok] / qr[ok], METHOD_STYLES.get(m, "-"), lw=1,
                label=f"{case} {METHOD_NAMES.get(m, m)} l0 = {l0:g}")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xlabel("T = t sqrt(g/H)")
    ax.set_ylabel("q / q_Ritter at the velocity gauge")
    ax.set_ylim(0.4, 1.2)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    ax.set_title("LaRocque: discharge 30 cm upstream of the gate (mass balance)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, fname), dpi=110)
    plt.close(fig)
    return fname, rows


def bore_delay(out, gate, instant, xs=(0.5, 0.6, 0.8, 1.0, 1.5, 2.0)):
    """Time by which the lifting gate delays the bore at positions xs [s]."""
    res = []
    for x in xs:
        ts = []
        for n in (gate, instant):
            h, d = read_csv(os.path.join(out, n, "probes.csv"))
            b = d[:, h.index("bore_x_m")]
            k = np.argmax(b >= x)
            ts.append(d[k, 0] if b[k] >= x else math.nan)
        res.append((x, ts[0] - ts[1]))
    return res


def plot_janosi(runs, out, fname):
    pairs = sorted({n.split("_l0_")[1] for n in runs if n.startswith("janosi_gate_l0_")},
                   key=float)
    pairs = [l0 for l0 in pairs if f"janosi_instant_l0_{l0}" in runs]
    if not pairs:
        return None, {}
    l0 = pairs[0]  # the finest resolution for the snapshots
    gate, inst = f"janosi_gate_l0_{l0}", f"janosi_instant_l0_{l0}"
    times = [0.1, 0.3, 0.6, 1.0]
    fig, axes = plt.subplots(len(times) + 1, 1, figsize=(11, 2.0 * len(times) + 3.5))
    for ax, t in zip(axes[:-1], times):
        for n, colour, lab in ((inst, "tab:orange", "gate removed at once"),
                               (gate, "tab:blue", "gate lifted at 1.5 m/s")):
            files = sorted(glob.glob(os.path.join(out, n, "snapshots", "snap_*.h5")))
            best = min(files, key=lambda f: abs(h5py.File(f, "r").attrs["time_s"] - t))
            with h5py.File(best, "r") as hf:
                x, y, k = hf["x"][:], hf["y"][:], hf["kind"][:]
            ax.scatter(x[k == 0], y[k == 0], s=0.2, color=colour, lw=0, label=lab)
            ax.scatter(x[k != 0], y[k != 0], s=0.2, color="0.5", lw=0)
        ax.set_xlim(0, 2.2)
        ax.set_ylim(-0.01, 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t} s (l0 = {l0} m)", fontsize=9)
        ax.legend(fontsize=7, markerscale=20, loc="upper right")
    ax = axes[-1]
    for n, colour in ((inst, "tab:orange"), (gate, "tab:blue")):
        h, d = read_csv(os.path.join(out, n, "probes.csv"))
        ax.plot(d[:, 0], d[:, h.index("bore_x_m")], color=colour, label=n)
    ha, da = read_csv(os.path.join(out, gate, "analytic.csv"))
    ax.plot(da[:, 0], da[:, ha.index("bore_x_m")], "k--", label="Stoker 1957")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("bore position [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, fname), dpi=110)
    plt.close(fig)
    return fname, {r: bore_delay(out, f"janosi_gate_l0_{r}", f"janosi_instant_l0_{r}")
                   for r in pairs}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", help="folder with one sub-folder per run")
    ap.add_argument("--note", default="", help="a remark on these runs, printed under the title")
    a = ap.parse_args()
    runs = load_runs(a.runs)
    if not runs:
        print("no runs found in " + a.runs, file=sys.stderr)
        return 1
    failed = {n: s for n, s in runs.items() if s["status"] != "completed"}
    runs = {n: s for n, s in runs.items() if n not in failed}
    rows = error_rows(runs)
    lines = ["# wcmps validation report", "",
             "Generated by `tools/validation_report.py` from the runs of `tools/run_validation.sh`. "
             "Errors are computed by the engine (`summary.json`, "
             "`engine/analysis/validation.cpp`). Units SI; "
             "normalised errors divide by the reservoir depth H (pressure by rho0 g H). "
             "Zhou 1999 and Martin & Moyce 1952 are compared with the experiments; LaRocque 2013 and "
             "Janosi 2004 with the shallow-water solutions (Ritter, Stoker) where they hold "
             "(the case READMEs). Low-passed: zero-phase 4th-order Butterworth at 20 Hz.", ""]
    if a.note:
        lines += ["**Note on these runs:** " + a.note, ""]
    if failed:
        # A failed run keeps its partial results in <name>.failed/ (the engine's rule); its
        # errors are not tabulated.
        lines += ["## Runs that did not complete", "",
                  "| run | failure | at t [s] | message |", "|---|---|---|---|"]
        for n, s in sorted(failed.items()):
            f = s.get("failure") or {}
            msg = str(f.get("message", s["status"])).replace("|", "/")
            lines.append(f"| {n} | {f.get('kind', s['status'])} | {fmt(f.get('t_s'), '{:.3f}')} "
                         f"| {msg} |")
        lines.append("")
    lines += ["## Errors", "",
              "| case | method | quantity | l0 [m] | RMSE | RMSE/H | low-passed RMSE | peak error | arrival error [s] | paper | reference | wall time [s] |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    mkey = {"wcmps": 0, "mps": 1, "iisph": 2}
    for r in sorted(rows, key=lambda r: (r["case"], r["quantity"], mkey.get(r["method"], 9),
                                         -r["l0"])):
        paper = ""
        if r["case"] == "larocque_h0.25" and r["t"] is not None:
            paper = fmt(PAPER.get((r["q"], r["t"])))
        flag = "" if r["valid"] else " (outside the validity window)"
        lines.append(f"| {r['case']} | {METHOD_NAMES.get(r['method'], r['method'])} | "
                     f"{r['quantity']}{flag} | {r['l0']:.4g} | {fmt(r['rmse'])} | "
                     f"{fmt(r['norm'], '{:.3g}')} | {fmt(r['lp'])} | "
                     f"{fmt(r['peak'], '{:+.1%}')} | {fmt(r['arrival'], '{:+.3f}')} | {paper} | "
                     f"{r['solution']} | {r['wall']:.0f} |")
    lines += ["", "## Observed order of convergence", "",
              "Least-squares slope of log(RMSE) against log(l0) over the resolutions run "
              "(positive: the error falls as l0 falls).", "",
              "| case | method | quantity | l0 [m] | RMSE | order |", "|---|---|---|---|---|---|"]
    groups = {}
    for r in rows:
        groups.setdefault((r["family"], r["quantity"]), []).append(r)
    for (fam, q), rs in sorted(groups.items(),
                               key=lambda kv: (split_family(kv[0][0])[0], kv[0][1],
                                               mkey.get(split_family(kv[0][0])[1], 9))):
        rs = sorted(rs, key=lambda r: -r["l0"])
        if len(rs) < 2:
            continue
        p = order([r["l0"] for r in rs], [r["rmse"] for r in rs])
        l0s = ", ".join("{:.4g}".format(r["l0"]) for r in rs)
        errs = ", ".join(fmt(r["rmse"]) for r in rs)
        case, m = split_family(fam)
        lines.append(f"| {case} | {METHOD_NAMES.get(m, m)} | {q} | {l0s} | {errs} | "
                     f"{fmt(p, '{:.2f}')} |")
    # Methods side by side at each resolution that more than one method ran (issue 6).
    side = {}
    for r in rows:
        side.setdefault((r["case"], r["quantity"], r["l0"]), {})[r["method"]] = r
    shared = {k: v for k, v in side.items() if len(v) > 1}
    if shared:
        ms = sorted({m for v in shared.values() for m in v}, key=lambda m: mkey.get(m, 9))
        lines += ["", "## Methods side by side", "",
                  "RMSE of each method on the same particles, walls, neighbour search and probes "
                  "(`solver.method`), with the wall time in brackets [s]; the smaller error in "
                  "bold.", "",
                  "| case | quantity | l0 [m] | " + " | ".join(METHOD_NAMES.get(m, m) for m in ms)
                  + " |", "|---|---|---|" + "---|" * len(ms)]
        wins = {m: 0 for m in ms}
        for (case, q, l0), v in sorted(shared.items(), key=lambda kv: (kv[0][0], kv[0][1],
                                                                        -kv[0][2])):
            best = min(v, key=lambda m: v[m]["rmse"])
            wins[best] += 1
            cells = []
            for m in ms:
                if m not in v:
                    cells.append("")
                    continue
                e = fmt(v[m]["rmse"])
                cells.append((f"**{e}**" if m == best else e) + f" ({v[m]['wall']:.0f})")
            lines.append(f"| {case} | {q} | {l0:.4g} | " + " | ".join(cells) + " |")
        lines += ["", "Smaller error: " + ", ".join(f"{METHOD_NAMES.get(m, m)} {wins[m]}"
                                                    for m in ms) + f" of {len(shared)}."]
    out = a.runs
    # Self-convergence: how far each run is from the finest one of its family. Where the error
    # against an experiment does not fall with l0 (Martin & Moyce's front, Zhou's H1), this
    # tells whether the solution itself converges, and the experiment lies elsewhere.
    sc_rows = []
    for fam, probes, smooth in (("martin_moyce", ("front", "height"), 0.0),
                                ("zhou", ("H1", "H2", "P"), 0.01)):
        for probe, l0s, errs, l0f, p in self_convergence(runs, out, fam, probes, smooth):
            sc_rows.append(f"| {fam} | {probe} | {', '.join('{:.4g}'.format(v) for v in l0s)} | "
                           f"{l0f:.4g} | {', '.join(fmt(e) for e in errs)} | "
                           f"{fmt(p, '{:.2f}')} |")
    if sc_rows:
        lines += ["", "## Self-convergence (WC-MPS)", "",
                  "RMSE of each coarser run's probe series against the finest run's, over the "
                  "whole run (SI units; the Zhou pressure after a 10 ms moving average), and the "
                  "order from the two coarser runs (positive: the solution converges).", "",
                  "| case | probe | l0 [m] | finest l0 [m] | RMSE against the finest | order |",
                  "|---|---|---|---|---|---|"] + sc_rows
    lines += ["", "## Figures", ""]
    mm_ts = 0.0763262
    figs = [
        plot_series(runs, "martin_moyce", [("front", "Z = x / a"), ("height", "H = h / a")],
                    "martin_moyce.png", "Martin & Moyce 1952: front and residual column", out,
                    t_scale=mm_ts, v_scale=0.05715, xlabel="T = t sqrt(g/a)"),
        plot_series(runs, "zhou", [("H1", "H1 depth [m]"), ("H2", "H2 depth [m]"),
                                   ("P", "wall pressure [Pa] (10 ms mean)")],
                    "zhou.png", "Zhou et al. 1999", out, lowpass=True),
        plot_profiles(runs, "larocque_h0.25", out, "larocque_h0.25.png",
                      "LaRocque et al. 2013, H = 0.25 m"),
        plot_profiles(runs, "larocque_h0.35", out, "larocque_h0.35.png",
                      "LaRocque et al. 2013, H = 0.35 m"),
    ]
    dis, dis_rows = larocque_discharge(runs, out, "larocque_discharge.png")
    figs.append(dis)
    jan, delay = plot_janosi(runs, out, "janosi.png")
    figs.append(jan)
    for f in figs:
        if f:
            lines += [f"![{f}]({f})", ""]
    if delay:
        l0s = sorted(delay, key=float)
        lines += ["## Janosi 2004: the delay the lifting gate causes", "",
                  "Time by which the bore of the run with the gate lifted at 1.5 m/s reaches x later "
                  "than with the gate removed at once, at each resolution (the bore: where the "
                  "depth crosses the mean of h1 and h2, probes.csv):", "",
                  "| x [m] | " + " | ".join(f"delay [s], l0 = {r} m" for r in l0s) + " |",
                  "|---|" + "---|" * len(l0s)]
        for k, (x, _) in enumerate(delay[l0s[0]]):
            lines.append(f"| {x:g} | " + " | ".join(f"{delay[r][k][1]:+.3f}" for r in l0s) + " |")
        lines.append("")
    if dis_rows:
        lines += ["## LaRocque 2013: the discharge at the velocity gauge", "",
                  "Discharge per unit width through the velocity gauge (30 cm upstream of the "
                  "gate) from a mass balance: the fluid volume upstream of the gauge in the "
                  "snapshots (N l0^2 per unit width), q = -dV/dt by central differences over "
                  "two snapshot intervals. It does not use the velocity probe. A deficit here against Ritter is "
                  "the flow's, and it explains the velocity RMSE: Ritter's fan is hydrostatic "
                  "from t = 0, the released column first accelerates vertically.", "",
                  "| case | method | l0 [m] | t [s] | q [m^2/s] | q Ritter [m^2/s] | q / q_Ritter - 1 |",
                  "|---|---|---|---|---|---|---|"] + dis_rows + [""]
    with open(os.path.join(out, "validation.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
