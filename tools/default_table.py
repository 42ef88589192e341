#!/usr/bin/python3
"""The table of docs/defaults.md from the runs of tools/default_study.sh.

Usage: tools/default_table.py OUT_DIR

For every shipped case, plain WC-MPS ("none") against the quiet preset: the errors the case's
probes measure (RMSE against its reference, SI units), the wall-pressure noise (10 Hz high-pass
RMS over rho0 g H), the spatial pressure noise at the snapshot times (mean, over rho0 g H), the
peak density error and the run time on one thread. A quantity a run did not measure is "-".
"""
import glob
import json
import os
import sys

import h5py
import numpy as np

CASES = [("zhou", "Zhou 1999"), ("lr25", "LaRocque 0.25 m"), ("lr35", "LaRocque 0.35 m"),
         ("mm", "Martin & Moyce"), ("janosi", "Jánosi 2004"), ("still", "still tank (to 5 s)")]


def errors(j):
    """(label, value, unit) of each error the run's summary holds."""
    out = []
    for name, e in j.get("errors", {}).items():
        if not isinstance(e, dict):
            continue
        if "rmse_lowpass" in e and e.get("normalised_by") == "rho0 g H":
            out.append((f"{name} RMSE (20 Hz)", e["rmse_lowpass"], "Pa"))
        elif "rmse" in e:
            out.append((f"{name} RMSE", e["rmse"], "m"))
        for t in e.get("times", []):
            unit = "m/s" if e.get("kind") == "velocity_profile" else "m"
            out.append((f"{name} RMSE at {t['t_s']:g} s", t["rmse"], unit))
    return out


def still_tank(d):
    """Mean and standard deviation of the bottom sensor over 1-5 s [Pa]."""
    f = os.path.join(d, "probes.csv")
    a = np.genfromtxt(f, delimiter=",", names=True)
    m = (a["t_s"] >= 1) & (a["t_s"] <= 5)
    p = a["bottom_pressure_Pa"][m]
    return [("bottom sensor mean, 1-5 s (hydrostatic 2,649 Pa)", p.mean(), "Pa"),
            ("bottom sensor std, 1-5 s", p.std(), "Pa")]


def bottom_row(d):
    """Mean pressure of the lowest fluid row of the tallest block at t = 0, and its hydrostatic
    rho0 g (y_top - y) [Pa]."""
    case = json.load(open(os.path.join(d, "summary.json")))
    snaps = sorted(glob.glob(os.path.join(d, "snapshots", "*.h5")))
    if not snaps:
        return []
    par = case["parameters"]
    rho0, g = par["physics"]["density"], par["physics"]["gravity"]
    # The lowest fluid row under the tallest water block.
    block = max(par["water"].values(), key=lambda b: b["y_max"])
    top = block["y_max"]
    with h5py.File(snaps[0], "r") as h:
        x, y, kind, p = h["x"][:], h["y"][:], h["kind"][:], h["p"][:]
    fluid = (kind == 0) & (x >= block["x_min"]) & (x <= block["x_max"])
    low = fluid & (y < y[fluid].min() + 1e-6)
    r = [("bottom fluid row at t = 0, mean", p[low].mean(), "Pa")]
    r.append(("  its hydrostatic rho0 g (y_top - y)", rho0 * g * (top - y[low].mean()), "Pa"))
    return r


def rows(out_dir, key):
    res = {}
    for preset in ("none", "quiet"):
        d = os.path.join(out_dir, f"out_{key}_{preset}")
        f = os.path.join(d, "summary.json")
        if not os.path.exists(f):
            continue
        j = json.load(open(f))
        r = bottom_row(d) + errors(j)
        if key == "still":
            r += still_tank(d)
        osc = j.get("oscillation", {})
        for s, v in osc.get("signals", {}).items():
            r.append((f"{s} noise, 10 Hz high-pass [rho0 g H]", v["stats"][0]["noise_rms"], ""))
        sp = osc.get("spatial_noise", {}).get("mean")
        if sp is not None:
            r.append(("spatial pressure noise [rho0 g H]", sp, ""))
        r.append(("peak density error", j["run"]["peak_density_error"], ""))
        r.append(("run time, 1 thread", j["run"]["wall_time_s"], "s"))
        res[preset] = r
    return res


def fmt(v):
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:,.0f}"


def main():
    out_dir = sys.argv[1]
    print("| case | quantity | plain | quiet |")
    print("|---|---|---|---|")
    for key, title in CASES:
        res = rows(out_dir, key)
        if not res:
            print(f"| {title} | not run | - | - |")
            continue
        labels = [r[0] for r in res.get("none", res.get("quiet"))]
        for lab in labels:
            vals = []
            unit = ""
            for preset in ("none", "quiet"):
                hit = [r for r in res.get(preset, []) if r[0] == lab]
                vals.append(fmt(hit[0][1]) if hit else "-")
                unit = hit[0][2] if hit else unit
            u = f" [{unit}]" if unit else ""
            print(f"| {title} | {lab}{u} | {vals[0]} | {vals[1]} |")


if __name__ == "__main__":
    main()
