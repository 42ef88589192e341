#!/usr/bin/python3
"""Plots of one wcmps run: probe time series against the experiment (and other solvers), and
particle snapshots coloured by pressure.

Usage: tools/plot_run.py OUT_DIR [--quiet]

Reads OUT_DIR/summary.json, OUT_DIR/probes.csv and OUT_DIR/snapshots/*.h5; writes
OUT_DIR/plots/probes.png and OUT_DIR/plots/snapshots.png. Units: SI (s, m, Pa).
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

QUANTITY = {"depth_m": ("water depth", "m"), "pressure_Pa": ("wall pressure", "Pa"),
            "x_m": ("front position", "m"), "height_m": ("column height", "m")}


def read_csv(path):
    """(header, 2-D array) of a CSV with one header row."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def quantity(column):
    for suffix, (name, unit) in QUANTITY.items():
        if column.endswith(suffix):
            return name, unit
    return column, ""


def plot_probes(out, summary, quiet):
    header, data = read_csv(os.path.join(out, "probes.csv"))
    t = data[:, 0]
    probes = summary["probes"]
    if not probes:
        return None
    case_dir = summary["case"]["case_dir"]
    origin = summary.get("reference_time_origin_s", 0.0)
    energy = "E_kin_J_per_m" in header and "E_pot_J_per_m" in header
    panels = len(probes) + (1 if energy else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(9, 2.8 * panels), sharex=True, squeeze=False)
    if energy:
        # Mechanical energy of the fluid: what the scheme (and the impact) dissipates.
        ax = axes[-1, 0]
        ek = data[:, header.index("E_kin_J_per_m")]
        ep = data[:, header.index("E_pot_J_per_m")]
        ep0 = ep[0]
        ax.plot(t, ek, lw=1.0, label="kinetic")
        ax.plot(t, ep - ep0, lw=1.0, label=f"potential - {ep0:.4g}")
        ax.plot(t, ek + ep - ep0, "k-", lw=1.2, label="total - initial")
        ax.set_ylabel("fluid energy [J/m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower left", ncol=3)
    for ax, p in zip(axes[:, 0], probes):
        col = header.index(p["column"])
        name, unit = quantity(p["column"])
        if p.get("peer_file"):
            for f in sorted(glob.glob(os.path.join(case_dir, "peers", "*", p["peer_file"]))):
                _, d = read_csv(f)
                ax.plot(d[:, 0], d[:, 1], lw=0.8, alpha=0.6,
                        label=os.path.basename(os.path.dirname(f)))
        ax.plot(t, data[:, col], "k-", lw=1.0, label="wcmps (this run)")
        if p.get("reference") == "shallow_water":
            ana = os.path.join(out, "analytic.csv")
            if os.path.exists(ana):
                ha, da = read_csv(ana)
                ax.plot(da[:, 0], da[:, ha.index(p["column"])], "--", color="tab:red", lw=1.2,
                        label=summary.get("errors", {}).get(p["name"], {}).get(
                            "solution", "shallow water"))
        elif p.get("reference"):
            ref = os.path.join(case_dir, p["reference"])
            if os.path.exists(ref):
                _, d = read_csv(ref)
                tr = d[:, 0] * p["reference_t_scale"] - origin
                keep = tr <= t[-1] * 1.02
                ax.plot(tr[keep], d[keep, 1] * p["reference_value_scale"], "o", ms=3.5,
                        mfc="none", color="tab:red", label="experiment")
        ax.set_ylabel(f"{p['name']}: {name} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 0].set_xlim(0, t[-1])
    fig.suptitle(f"{summary['case']['name']}: probes (l0 = {summary['derived']['l0_m']} m, "
                 f"c0 = {summary['derived']['c0_m_per_s']:.3g} m/s)")
    fig.tight_layout()
    path = os.path.join(out, "plots", "probes.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_profiles(out, summary):
    """One panel per profile probe: each time as a line, the shallow-water solution dashed."""
    files = sorted(f for f in glob.glob(os.path.join(out, "profiles", "*.csv"))
                   if not f.endswith("_analytic.csv"))
    if not files:
        return None
    fig, axes = plt.subplots(len(files), 1, figsize=(10, 3.2 * len(files)), squeeze=False)
    for ax, f in zip(axes[:, 0], files):
        name = os.path.basename(f)[:-4]
        header, d = read_csv(f)
        ana = f[:-4] + "_analytic.csv"
        a = read_csv(ana)[1] if os.path.exists(ana) else None
        times = sorted(set(d[:, 0]))
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(times)))
        velocity = header[1] == "y_m"
        for t, c in zip(times, colours):
            m = d[:, 0] == t
            if velocity:
                ax.plot(d[m, 2], d[m, 1], "-", color=c, label=f"t = {t:g} s")
            else:
                ax.plot(d[m, 1], d[m, 2], "-", color=c, label=f"t = {t:g} s")
            if a is not None:
                ma = a[:, 0] == t
                if velocity:
                    ax.plot(a[ma, 2], a[ma, 1], "--", color=c, lw=1)
                else:
                    ax.plot(a[ma, 1], a[ma, 2], "--", color=c, lw=1)
        if velocity:
            ax.set_xlabel("u [m/s]")
            ax.set_ylabel("y [m]")
        else:
            ax.set_xlabel("x [m]")
            ax.set_ylabel("depth [m]")
        sol = summary.get("errors", {}).get(name, {}).get("solution")
        ax.set_title(f"{name}" + (f" (dashed: {sol})" if sol else ""), fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=4)
    fig.suptitle(f"{summary['case']['name']}: profiles")
    fig.tight_layout()
    path = os.path.join(out, "plots", "profiles.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_snapshots(out, summary, frames=6):
    files = sorted(glob.glob(os.path.join(out, "snapshots", "snap_*.h5")))
    if not files:
        return None
    pick = [files[int(round(k))] for k in np.linspace(0, len(files) - 1, min(frames, len(files)))]
    d = summary["derived"]
    rho_g_h = summary["parameters"]["physics"]["density"] * \
        summary["parameters"]["physics"]["gravity"] * d["water_height_m"]
    ncol = 2
    nrow = (len(pick) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(12, 2.6 * nrow), squeeze=False)
    sc = None
    for ax, f in zip(axes.flat, pick):
        with h5py.File(f, "r") as h:
            x, y, p, kind = h["x"][:], h["y"][:], h["p"][:], h["kind"][:]
            t = h.attrs["time_s"]
        fl = kind == 0
        ax.scatter(x[~fl], y[~fl], s=0.3, c="0.6", lw=0)
        sc = ax.scatter(x[fl], y[fl], s=0.6, c=p[fl] / 1e3, cmap="viridis", lw=0, vmin=0,
                        vmax=1.5 * rho_g_h / 1e3)
        ax.set_title(f"t = {t:.3f} s", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(x.min(), x.max())
        ax.set_ylim(y.min(), max(y[fl].max() if fl.any() else 0, d["water_height_m"]) * 1.1)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(pick):]:
        ax.axis("off")
    fig.colorbar(sc, ax=axes, shrink=0.8, label="pressure [kPa]")
    fig.suptitle(f"{summary['case']['name']}: particles coloured by pressure (x, y in m)")
    path = os.path.join(out, "plots", "snapshots.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="output folder of a run")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    with open(os.path.join(a.out, "summary.json")) as f:
        summary = json.load(f)
    os.makedirs(os.path.join(a.out, "plots"), exist_ok=True)
    made = [plot_probes(a.out, summary, a.quiet), plot_profiles(a.out, summary),
            plot_snapshots(a.out, summary)]
    if not a.quiet:
        for m in made:
            if m:
                print(f"plot: {m}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
