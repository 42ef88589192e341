#!/usr/bin/python3
"""Sound-speed study report (issue 4): wall pressure of each c0 against the experiment, and each
oscillation statistic and the pressure errors against c0, from tools/sound_speed_study.sh runs.

Usage: tools/sound_speed_report.py STUDY_DIR
Writes STUDY_DIR/sound_speed.md, sound_speed_pressure.png, sound_speed_stats.png. Units: SI.
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study")
    a = ap.parse_args()
    runs = []
    for d in sorted(glob.glob(os.path.join(a.study, "c0_*"))):
        f = os.path.join(d, "summary.json")
        if not os.path.exists(f):
            continue
        with open(f) as fh:
            s = json.load(fh)
        runs.append((d, s))
    if not runs:
        print("no runs in " + a.study, file=sys.stderr)
        return 1
    l0s = sorted({s["derived"]["l0_m"] for _, s in runs}, reverse=True)
    # Wall pressure of every c0 against the experiment, one panel per resolution.
    fig, axes = plt.subplots(len(l0s), 1, figsize=(10, 3.6 * len(l0s)), squeeze=False)
    for ax, l0 in zip(axes[:, 0], l0s):
        members = sorted((r for r in runs if r[1]["derived"]["l0_m"] == l0),
                         key=lambda r: r[1]["derived"]["c0_m_per_s"])
        for d, s in members:
            h, p = read_csv(os.path.join(d, "probes.csv"))
            v = p[:, h.index("P_pressure_Pa")]
            k = max(1, int(round(0.005 / (p[1, 0] - p[0, 0]))))
            ax.plot(p[:, 0], np.convolve(v, np.ones(k) / k, mode="same"), lw=0.8,
                    label=f"c0 = {s['derived']['c0_m_per_s']:.3g} m/s")
        s = members[-1][1]
        ref = [q for q in s["probes"] if q["name"] == "P"][0]
        _, r = read_csv(os.path.join(s["case"]["case_dir"], ref["reference"]))
        tr = r[:, 0] - s["reference_time_origin_s"]
        keep = (tr >= 0) & (tr <= s["run"]["end_time_s"])
        ax.plot(tr[keep], r[keep, 1], "o", mfc="none", ms=3.5, color="k", label="experiment")
        ax.set_title(f"Zhou 1999 wall pressure at 0.16 m, l0 = {l0} m (5 ms moving mean)",
                     fontsize=9)
        ax.set_ylabel("p [Pa]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(a.study, "sound_speed_pressure.png"), dpi=110)
    plt.close(fig)
    # Statistics against c0.
    stats = [("noise_rms", "noise RMS / (rho0 g H)"), ("hf_fraction", "energy fraction above fc"),
             ("tv_ratio", "TV(p) / TV(p~)")]
    fig, axes = plt.subplots(2, 3, figsize=(14, 7))
    table = ["| l0 [m] | c0 [m/s] | status | noise RMS (10 Hz) | noise RMS (50 Hz) | HF fraction (10 Hz) | "
             "TV ratio (10 Hz) | spatial noise | P RMSE low-passed [Pa] | first-peak error | mean P 0.8-1.4 s [Pa] | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for l0, marker in zip(l0s, ["o-", "s--"]):
        members = sorted((r for r in runs if r[1]["derived"]["l0_m"] == l0),
                         key=lambda r: r[1]["derived"]["c0_m_per_s"])
        c0 = [s["derived"]["c0_m_per_s"] for _, s in members]
        for ax, (key, label) in zip(axes[0], stats):
            for fc, alpha in ((10.0, 1.0), (50.0, 0.5)):
                y = []
                for _, s in members:
                    st = [q for q in s["oscillation"]["signals"]["P"]["stats"] if q["fc_hz"] == fc]
                    y.append(st[0][key] if st else np.nan)
                ax.plot(c0, y, marker, alpha=alpha, label=f"l0 = {l0}, fc = {fc:g} Hz")
            ax.set_xlabel("c0 [m/s]")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        sp = [s["oscillation"].get("spatial_noise", {}).get("mean", np.nan) for _, s in members]
        rm = [s["errors"]["P"]["rmse_lowpass"] for _, s in members]
        pk = [s["errors"]["P"]["peak_error_rel"] for _, s in members]
        axes[1, 0].plot(c0, sp, marker, label=f"l0 = {l0}")
        axes[1, 1].plot(c0, rm, marker, label=f"l0 = {l0}")
        axes[1, 2].plot(c0, pk, marker, label=f"l0 = {l0}")
        for d, s in members:
            st = {q["fc_hz"]: q for q in s["oscillation"]["signals"]["P"]["stats"]}
            h, p = read_csv(os.path.join(d, "probes.csv"))
            m = (p[:, 0] >= 0.8) & (p[:, 0] <= 1.4)
            mean_p = float(np.mean(p[m, h.index("P_pressure_Pa")]))
            table.append(
                f"| {l0} | {s['derived']['c0_m_per_s']:.3g} | {s['status']} | "
                f"{st[10.0]['noise_rms']:.3f} | {st[50.0]['noise_rms']:.3f} | "
                f"{st[10.0]['hf_fraction']:.3f} | {st[10.0]['tv_ratio']:.1f} | "
                f"{s['oscillation'].get('spatial_noise', {}).get('mean', float('nan')):.3f} | "
                f"{s['errors']['P']['rmse_lowpass']:.0f} | {s['errors']['P']['peak_error_rel']:+.1%} | "
                f"{mean_p:.0f} | {s['run']['wall_time_s']:.0f} |")
    for ax, label in zip(axes[1], ["spatial noise / (rho0 g H)", "P RMSE, 20 Hz low-passed [Pa]",
                                   "peak pressure error (low-passed)"]):
        ax.set_xlabel("c0 [m/s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes.flat:
        ax.legend(fontsize=7)
    fig.suptitle("Zhou 1999: pressure oscillation against the sound speed")
    fig.tight_layout()
    fig.savefig(os.path.join(a.study, "sound_speed_stats.png"), dpi=110)
    plt.close(fig)
    md = ["# Sound-speed study (Zhou 1999 wall pressure)", "",
          "Runs of `tools/sound_speed_study.sh`; statistics from each run's summary.json "
          "(`engine/analysis/oscillation.cpp`, method.md §6): window from the first rise of "
          "the wall pressure to t = 2 s. c0 = 48.5 m/s is the derived 10 u_max rule.", ""] + table + [
          "", "![pressure](sound_speed_pressure.png)", "", "![statistics](sound_speed_stats.png)", ""]
    with open(os.path.join(a.study, "sound_speed.md"), "w") as f:
        f.write("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
