#!/usr/bin/python3
"""Run a case over a list of settings and chart the results (issues 4 and 5).

Usage: tools/sweep.py SPEC.toml OUT_DIR [--bin BUILD/apps] [--report-only] [--resume]

SPEC (TOML):
  title = "..."                 # chart and report title
  app = "dambreak_dry"          # executable in --bin
  args = ["--set", "particles.spacing=0.01"]   # for every run (optional)
  x = "wall"                    # metric on the x axis (see METRICS, or a summary.json path)
  y = ["H1", "H2", "noise10"]   # one chart per metric
  [[run]]
  label = "plain WC-MPS"        # folder name is derived from it
  family = "WC-MPS"             # runs of a family share a colour and are joined by a line
  args = ["--set", "remedies.shifting=2"]
  [peers]                       # optional: other solvers' series scored the same way
  time_origin = 3.37            # s, subtracted from the reference times (case's reference.time_origin)
  t_max = 1.5                   # s, end of the error window
  lowpass_hz = 20               # for the metrics named rmse_lowpass
  reference = { H1 = "cases/.../H1.csv", P = "cases/.../P.csv" }   # metric -> reference CSV
  [[peer]]
  label = "DualSPHysics"
  dir = "cases/zhou_1999/peers/dualsphysics_dp0.01"
  wall = 85.0                   # s, its wall time (stated where it was measured)
  files = { H1 = "depth_x2.725.csv", P = "pressure_rightwall_y0.16.csv" }

Each run writes OUT_DIR/<slug>/ (summary.json, probes.csv). The report OUT_DIR/sweep.md has a
table of every metric, and one PNG per y metric of y against x (log-log) with the Pareto front
(the runs no other run beats on both) marked. Metric paths: dotted keys into summary.json, a
list element selected by [key=value], e.g. oscillation.signals.P.stats[fc_hz=10].noise_rms.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = {
    "wall": ("run.wall_time_s", "wall time [s]"),
    "steps_per_s": ("run.particle_steps_per_s", "particle-steps/s"),
    "H1": ("errors.H1.rmse", "H1 depth RMSE [m]"),
    "H2": ("errors.H2.rmse", "H2 depth RMSE [m]"),
    "P": ("errors.P.rmse_lowpass", "wall pressure RMSE, 20 Hz low-passed [Pa]"),
    "first_peak": ("|errors.P.first_peak_error_rel|", "|first-impact peak error| [1]"),
    "noise10": ("oscillation.signals.P.stats[fc_hz=10].noise_rms", "noise RMS (10 Hz) / (rho0 g H)"),
    "noise50": ("oscillation.signals.P.stats[fc_hz=50].noise_rms", "noise RMS (50 Hz) / (rho0 g H)"),
    "hf10": ("oscillation.signals.P.stats[fc_hz=10].hf_fraction", "energy above 10 Hz [1]"),
    "tv10": ("oscillation.signals.P.stats[fc_hz=10].tv_ratio", "TV ratio (10 Hz)"),
    "spatial": ("oscillation.spatial_noise.mean", "spatial noise / (rho0 g H)"),
    "energy_lost": ("energy.lost_fraction", "mechanical energy lost by the fluid [1]"),
    "front": ("errors.front.rmse", "front RMSE [m]"),
    "height": ("errors.height.rmse", "residual height RMSE [m]"),
    "particles": ("particles.total", "particles"),
}


def resolve(summary, path):
    absolute = path.startswith("|") and path.endswith("|")
    if absolute:
        path = path[1:-1]
    node = summary
    for part in path.split("."):
        m = re.fullmatch(r"(\w+)\[(\w+)=([^\]]+)\]", part)
        try:
            if m:
                key, fk, fv = m.groups()
                node = [e for e in node[key] if str(e.get(fk)) in (fv, str(float(fv)))][0]
            else:
                node = node[part]
        except (KeyError, IndexError, TypeError, ValueError):
            return math.nan
    if not isinstance(node, (int, float)):
        return math.nan
    return abs(node) if absolute else float(node)


def peer_metrics(spec, root):
    """Errors of the [[peer]] series against the references, as the engine computes them:
    RMSE at the reference points in [0, t_max] (reference time minus time_origin), the peer
    series interpolated linearly; for metrics whose path ends in rmse_lowpass, the peer series
    is first low-passed (zero-phase 4th-order Butterworth, as engine/signal)."""
    import numpy as np
    from scipy.signal import butter, filtfilt
    cfg = spec.get("peers", {})
    out = []
    for peer in spec.get("peer", []):
        vals = {"wall": float(peer.get("wall", math.nan))}
        for key, fname in peer.get("files", {}).items():
            ref_path = cfg.get("reference", {}).get(key)
            if not ref_path:
                continue
            ref = np.genfromtxt(os.path.join(root, ref_path), delimiter=",", skip_header=1)
            ps = np.genfromtxt(os.path.join(root, peer["dir"], fname), delimiter=",",
                               skip_header=1)
            t, v = ps[:, 0], ps[:, 1]
            if METRICS.get(key, (key,))[0].endswith("rmse_lowpass"):
                fs = 1 / (t[1] - t[0])
                b, a_ = butter(4, min(cfg.get("lowpass_hz", 20), 0.45 * fs), fs=fs)
                v = filtfilt(b, a_, v)
            tr = ref[:, 0] - cfg.get("time_origin", 0.0)
            keep = (tr >= 0) & (tr <= min(cfg.get("t_max", math.inf), t[-1]))
            d = np.interp(tr[keep], t, v) - ref[keep, 1]
            vals[key] = float(np.sqrt(np.mean(d * d))) if keep.any() else math.nan
        out.append((peer, vals))
    return out


def slug(label):
    return re.sub(r"[^A-Za-z0-9_.=+-]+", "_", label).strip("_")


def pareto(points):
    """Indices of the points not dominated (smaller x and smaller y) by another."""
    keep = []
    for i, (x, y) in enumerate(points):
        if math.isnan(x) or math.isnan(y):
            continue
        dominated = any((x2 <= x and y2 <= y) and (x2 < x or y2 < y)
                        for j, (x2, y2) in enumerate(points) if j != i
                        and not (math.isnan(x2) or math.isnan(y2)))
        if not dominated:
            keep.append(i)
    return sorted(keep, key=lambda i: points[i][0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("spec")
    ap.add_argument("out")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "..", "build", "release", "apps"))
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--resume", action="store_true",
                    help="skip runs whose summary.json (or failed summary) already exists")
    a = ap.parse_args()
    with open(a.spec, "rb") as f:
        spec = tomllib.load(f)
    os.makedirs(a.out, exist_ok=True)
    runs = spec["run"]
    failed = 0
    for r in runs:
        d = os.path.join(a.out, slug(r["label"]))
        if a.report_only:
            continue
        if a.resume and (os.path.exists(os.path.join(d, "summary.json")) or
                         os.path.exists(d + ".failed/summary.json")):
            continue
        cmd = [os.path.join(a.bin, spec.get("app", "dambreak_dry"))] + spec.get("args", []) + \
            r.get("args", []) + ["--out", d, "--quiet", "--no-plots"]
        t0 = time.time()
        rc = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        print(f"{'ok    ' if rc == 0 else 'FAILED'} {r['label']} ({time.time() - t0:.0f} s)",
              flush=True)
        failed += rc != 0
    rows = []
    for r in runs:
        d = os.path.join(a.out, slug(r["label"]))
        f = os.path.join(d, "summary.json")
        if not os.path.exists(f):
            f = d + ".failed/summary.json"
        if not os.path.exists(f):
            continue
        with open(f) as fh:
            s = json.load(fh)
        rows.append((r, s))
    xkey = spec.get("x", "wall")
    ykeys = spec.get("y", ["H1"])
    cols = [xkey] + [k for k in ykeys if k != xkey]
    path = lambda k: METRICS.get(k, (k, k))[0]  # noqa: E731
    label = lambda k: METRICS.get(k, (k, k))[1]  # noqa: E731
    md = [f"# {spec.get('title', 'sweep')}", "",
          f"`tools/sweep.py {os.path.relpath(a.spec)}`: every run's summary.json; "
          "the Pareto front (no other run is both cheaper and more accurate) is marked with *.", "",
          "| run | family | status | " + " | ".join(label(k) for k in cols) + " |",
          "|---|---|---|" + "---|" * len(cols)]
    values = [[resolve(s, path(k)) for k in cols] for _, s in rows]
    fronts = {}
    for k in ykeys:
        pts = [(v[0], v[cols.index(k)]) for v in values]
        fronts[k] = set(pareto(pts))
    for i, ((r, s), v) in enumerate(zip(rows, values)):
        star = "*" if any(i in f for f in fronts.values()) else ""
        md.append(f"| {r['label']}{star} | {r.get('family', '')} | {s['status']} | " +
                  " | ".join("" if math.isnan(x) else f"{x:.4g}" for x in v) + " |")
    peers = peer_metrics(spec, os.getcwd()) if spec.get("peer") else []
    for peer, pv in peers:
        md.append(f"| {peer['label']} | other solver | peer | " +
                  " | ".join("" if math.isnan(pv.get(k, math.nan)) else f"{pv[k]:.4g}"
                             for k in cols) + " |")
    md.append("")
    families = list(dict.fromkeys(r.get("family", "") for r, _ in rows))
    colours = plt.cm.tab10.colors
    for k in ykeys:
        fig, ax = plt.subplots(figsize=(8, 5.5))
        pts = [(v[0], v[cols.index(k)]) for v in values]
        for fam, c in zip(families, colours):
            idx = [i for i, (r, _) in enumerate(rows) if r.get("family", "") == fam
                   and not any(math.isnan(t) for t in pts[i])]
            ax.plot([pts[i][0] for i in idx], [pts[i][1] for i in idx], "o-", color=c, label=fam,
                    lw=0.8)
            for i in idx:
                ax.annotate(rows[i][0]["label"], pts[i], fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
        for peer, pv in peers:
            px, py = pv.get(xkey, math.nan), pv.get(k, math.nan)
            if not (math.isnan(px) or math.isnan(py)):
                ax.plot([px], [py], "k*", ms=9)
                ax.annotate(peer["label"], (px, py), fontsize=6, xytext=(3, -8),
                            textcoords="offset points")
        f = sorted(fronts[k], key=lambda i: pts[i][0])
        ax.plot([pts[i][0] for i in f], [pts[i][1] for i in f], "k--", lw=1.5, alpha=0.5,
                label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label(xkey))
        ax.set_ylabel(label(k))
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
        ax.set_title(spec.get("title", ""), fontsize=10)
        fig.tight_layout()
        name = f"sweep_{k}.png"
        fig.savefig(os.path.join(a.out, name), dpi=110)
        plt.close(fig)
        md += [f"![{k}]({name})", ""]
    with open(os.path.join(a.out, "sweep.md"), "w") as fh:
        fh.write("\n".join(md))
    # csv quotes the labels that hold commas ("continuity 1, walls too").
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["run", "family", "status"] + cols)
        for (r, s), v in zip(rows, values):
            w.writerow([r["label"], r.get("family", ""), s["status"]] + [f"{x:.6g}" for x in v])
    print("report: " + os.path.join(a.out, "sweep.md"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
