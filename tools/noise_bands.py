#!/usr/bin/python3
"""Where the pressure noise is: band-limited RMS of a wall-pressure probe (issue 4).

Usage: tools/noise_bands.py OUT.png RUN_DIR... [--peer LABEL=CSV ...] [--probe P] [--t-end S]
                            [--csv OUT.csv]

For every run folder (its probes.csv and summary.json) and every peer series (a CSV of t_s and
p_Pa, e.g. ../shared/data/peers/*/pressure_rightwall_y0.16.csv), the signal is split into bands
by zero-phase 4th-order Butterworth low-passes (the filter of method.md §6 and engine/signal):
band [a, b) = lowpass_b(p) - lowpass_a(p). Each band's RMS is taken from the first rise of the
20 Hz low-passed signal above 0.1 rho0 g H (as the engine's statistics) to --t-end, and divided
by rho0 g H. The squares of the bands add up to (about) the square of the noise RMS at 10 Hz.

Why these bands: the acoustic column mode of a weakly compressible water layer of depth h is
f = c0 / (4 h) (method.md §6): 15-45 Hz for c0 = 35 m/s and h = 0.2-0.6 m. It falls in 10-50 Hz,
where an incompressible solver (interFoam) also has the content of the impact itself. The
particle scale rings above 50 Hz.

Output: a grouped bar chart OUT.png and, with --csv, the table (columns run, then one per band,
RMS / (rho0 g H) [1]).
"""
import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.signal import butter, sosfiltfilt  # noqa: E402

EDGES = [10.0, 20.0, 50.0, 100.0, 300.0, math.inf]  # Hz


def lowpass(p, fs, fc):
    if fc >= 0.5 * fs:
        return p
    return sosfiltfilt(butter(4, fc, fs=fs, output="sos"), p)


def bands(t, p, scale, t_end):
    """Band RMS / scale for EDGES; NaN where a band lies above the Nyquist frequency."""
    keep = t <= t_end
    t, p = t[keep], p[keep]
    fs = 1.0 / (t[1] - t[0])
    rise = lowpass(p, fs, 20.0) > 0.1 * scale
    if not rise.any():
        raise SystemExit("noise_bands.py: the signal never rises above 0.1 rho0 g H")
    i0 = int(np.argmax(rise))
    out = []
    for a, b in zip(EDGES[:-1], EDGES[1:]):
        if a >= 0.5 * fs:
            out.append(math.nan)
            continue
        r = (lowpass(p, fs, b) - lowpass(p, fs, a))[i0:]
        out.append(float(np.sqrt(np.mean(r * r)) / scale))
    return out


def label(a, b):
    return f"{a:g}-{b:g} Hz" if math.isfinite(b) else f"> {a:g} Hz"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("png")
    ap.add_argument("runs", nargs="*", help="run folders (probes.csv, summary.json)")
    ap.add_argument("--peer", action="append", default=[], help="LABEL=CSV (t_s, p_Pa)")
    ap.add_argument("--probe", default="P", help="wall_pressure probe name (default P)")
    ap.add_argument("--t-end", type=float, default=math.inf, help="end of the window [s]")
    ap.add_argument("--scale", type=float, default=None,
                    help="rho0 g H [Pa] for the peers (default: that of the first run)")
    ap.add_argument("--csv", default=None)
    a = ap.parse_args()

    rows = []
    scale0 = a.scale
    for run in a.runs:
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        if s.get("status") != "completed":
            print(f"noise_bands.py: skipping {run} ({s.get('status')})")
            continue
        scale = float(s["oscillation"]["scale_Pa"])
        scale0 = scale0 or scale
        d = np.genfromtxt(os.path.join(run, "probes.csv"), delimiter=",", names=True)
        col = f"{a.probe}_pressure_Pa"
        if col not in d.dtype.names:
            raise SystemExit(f"noise_bands.py: {run}/probes.csv has no column {col}")
        rows.append((os.path.basename(os.path.normpath(run)).replace("_", " "),
                     bands(d["t_s"], d[col], scale, a.t_end)))
    for spec in a.peer:
        name, _, path = spec.partition("=")
        if not path or scale0 is None:
            raise SystemExit("noise_bands.py: --peer LABEL=CSV needs a run or --scale first")
        d = np.genfromtxt(path, delimiter=",", skip_header=1)
        rows.append((name + " (peer)", bands(d[:, 0], d[:, 1], scale0, a.t_end)))
    if not rows:
        raise SystemExit("noise_bands.py: nothing to chart")

    names = [label(x, y) for x, y in zip(EDGES[:-1], EDGES[1:])]
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run"] + ["band_" + n.replace("> ", "above_").replace(" ", "_") +
                                  "_rms_over_rho0gH" for n in names] +
                       ["total_above_10_Hz_rms_over_rho0gH"])
            for r, v in rows:
                tot = math.sqrt(sum(x * x for x in v if math.isfinite(x)))
                w.writerow([r] + [f"{x:.5f}" for x in v] + [f"{tot:.5f}"])

    fig, ax = plt.subplots(figsize=(max(8, 0.55 * len(rows) + 3), 5))
    width = 0.8 / len(names)
    x = np.arange(len(rows))
    for k, n in enumerate(names):
        ax.bar(x + (k - (len(names) - 1) / 2) * width, [v[k] for _, v in rows], width, label=n)
    ax.set_xticks(x)
    ax.set_xticklabels([r for r, _ in rows], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("band RMS / (rho0 g H)")
    ax.set_title(f"Wall pressure {a.probe}: noise by frequency band")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    print(f"noise_bands.py: wrote {a.png}" + (f" and {a.csv}" if a.csv else ""))


if __name__ == "__main__":
    main()
