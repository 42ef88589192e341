#!/usr/bin/python3
"""Draw a scene's preview (dambreak_dry --preview): its particles by kind, each body's name, the
wall-pressure sensors with their normals, the depth gauges and the solids whose loads are
measured (with the point their moment is taken about), and the counts.

Usage: tools/preview_scene.py DIR   (DIR: the <out>.preview folder with particles.csv and
scene.json; writes DIR/scene.png)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KINDS = {0: ("water", "#2b7bba", 1.0), 1: ("wall layer", "#111111", 1.6), 2: ("dummy", "#b0b0b0", 1.0)}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    scene = json.load(open(os.path.join(d, "scene.json")))
    data = np.genfromtxt(os.path.join(d, "particles.csv"), delimiter=",", names=True)
    x, y, kind = data["x_m"], data["y_m"], data["kind"].astype(int)
    L, H = scene["tank_m"]
    # A long flume drawn to scale is a line: its heights are then exaggerated (said in the
    # title) so that the picture is about four times wider than high.
    stretch = max(1, round(L / (4 * H))) if L > 6 * H else 1
    width = 12.0
    height = min(9.0, max(3.0, width * stretch * 1.2 * H / (1.1 * L)))
    fig, ax = plt.subplots(figsize=(width, height))
    n = len(x)
    size = max(0.05, min(4.0, 2.0e4 / max(n, 1)))  # marker area by the particle count
    for k, (label, colour, scale) in KINDS.items():
        m = kind == k
        if m.any():
            ax.scatter(x[m], y[m], s=size * scale, c=colour, lw=0, label=f"{label} ({m.sum()})",
                       rasterized=True)
    for b in scene["bodies"]:
        lx, ly = b["label_m"]
        ly += 0.03 * H  # above the moment point, drawn at the centroid
        text = b["name"] + (" (moving)" if b["moving"] else "")
        ax.annotate(text, (lx, ly), color="#7a1f00", fontsize=9, ha="center", va="center",
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="#7a1f00", alpha=0.8))
        if b["loads"]:
            mx, my = b["moment_about_m"]
            ax.plot([mx], [my], marker="+", ms=12, mew=2, color="#d62728")
    reach = 0.04 * max(L, H)
    for p in scene["probes"]:
        if "point_m" in p:
            px, py = p["point_m"]
            nx, ny = p["normal"]
            ax.plot([px], [py], "o", color="#d62728", ms=6)
            ax.annotate("", (px + nx * reach, py + ny * reach), (px, py),
                        arrowprops=dict(arrowstyle="->", color="#d62728"))
            ax.annotate(p["name"], (px - nx * reach, py), color="#d62728", fontsize=9,
                        ha="center")
        elif "x_m" in p:
            ax.axvline(p["x_m"], color="#2ca02c", ls="--", lw=1)
            ax.annotate(p["name"], (p["x_m"], H), color="#2ca02c", fontsize=9, ha="center",
                        va="bottom")
    c = scene["counts"]
    ax.set_title(f"{scene['case']}: {c['fluid']} water, {c['wall']} wall, {c['dummy']} dummy "
                 f"particles, l0 = {scene['l0_m']} m"
                 + (f", heights exaggerated x{stretch}" if stretch > 1 else "")
                 + "\n(+: the point a solid's moment is taken about; red: pressure sensors and "
                 "their normals; green: gauges)", fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect(stretch)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.3),
              ncol=3, fontsize=8, markerscale=4)
    tmp = os.path.join(d, "scene.png.tmp")
    fig.savefig(tmp, dpi=150, bbox_inches="tight", format="png")
    os.replace(tmp, os.path.join(d, "scene.png"))


if __name__ == "__main__":
    main()
