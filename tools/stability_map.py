#!/usr/bin/python3
"""Stability maps: run each method over a grid of two control parameters (issue 6).

Usage: tools/stability_map.py SPEC.toml OUT_DIR [--bin BUILD/apps] [--resume] [--report-only]
                             [--map NAME ...]

SPEC (TOML):
  title = "..."
  app = "dambreak_dry"
  args = ["--set", "particles.spacing=0.02"]      # for every run
  [[map]]
  name = "wcmps"                                  # folder and PNG name
  label = "WC-MPS"
  args = ["--set", "solver.method=wcmps"]
  x = { key = "time.courant", label = "Courant number C", values = [0.1, 0.25, 0.5] }
  y = { key = "eos.sound_speed", label = "c0 [m/s]", values = [5, 10, 35] }
  refused_from = 0.7                              # optional: x values the loader must refuse
                                                  # (checked by tests/engine/case/loader_test.cpp)

Every (x, y) pair is one run (OUT_DIR/<name>/<x>_<y>/). Its outcome comes from its summary.json:
"stable" when it reached time.end, or the failure kind that stopped it, with the time: blow-up
(nan, density, velocity), wall penetration (escape), solver divergence (solver), or "refused"
when the case loader turned the setting down before the run (exit status 2: a setting the
engine knows to be unstable, such as an explicit PND diffusion past its limit; its message is
kept in OUT_DIR/<name>/<x>_<y>.refused). --map runs and reports only the named maps. OUT_DIR/
stability.md gets a table per map; OUT_DIR/<name>.png shows the map (one marker per run, its
colour the outcome, the failure time written beside it).
"""
import argparse
import json
import os
import subprocess
import time
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Outcome classes, the failure kinds of engine/simulation.hpp grouped as the issue names them.
CLASSES = {
    "stable": ("stable", "tab:green", "o"),
    "nan": ("blow-up", "tab:red", "X"),
    "density": ("blow-up", "tab:red", "X"),
    "velocity": ("blow-up", "tab:red", "X"),
    "escape": ("wall penetration", "tab:purple", "s"),
    "solver": ("solver divergence", "tab:orange", "D"),
    "refused": ("refused before the run", "lightgrey", "P"),
}


def outcome(run_dir):
    if os.path.exists(run_dir + ".refused"):
        with open(run_dir + ".refused") as fh:
            return "refused", 0.0, fh.read().strip(), 0.0
    for f, failed in ((os.path.join(run_dir, "summary.json"), False),
                      (run_dir + ".failed/summary.json", True)):
        if os.path.exists(f):
            with open(f) as fh:
                s = json.load(fh)
            if not failed:
                return "stable", s["run"]["simulated_time_s"], "", s["run"]["wall_time_s"]
            fl = s.get("failure", {})
            return fl.get("kind", "nan"), fl.get("t_s", 0.0), fl.get("message", ""), \
                s["run"]["wall_time_s"]
    return None


def fmt(v):
    return f"{v:g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("spec")
    ap.add_argument("out")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "..", "build", "release", "apps"))
    ap.add_argument("--resume", action="store_true", help="skip runs that have a summary")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--map", nargs="+", help="only these maps (their names)")
    a = ap.parse_args()
    with open(a.spec, "rb") as f:
        spec = tomllib.load(f)
    os.makedirs(a.out, exist_ok=True)
    md = [f"# {spec.get('title', 'stability maps')}", "",
          f"`tools/stability_map.py {os.path.relpath(a.spec)} OUT"
          f"{' --map ' + ' '.join(a.map) if a.map else ''}`. Outcome of each run: stable (reached "
          "time.end) or the failure that stopped it, with its time.", ""]
    for m in spec["map"]:
        if a.map and m["name"] not in a.map:
            continue
        xs, ys = m["x"], m["y"]
        results = {}
        for xv in xs["values"]:
            for yv in ys["values"]:
                d = os.path.join(a.out, m["name"], f"{fmt(xv)}_{fmt(yv)}")
                if not a.report_only and not (a.resume and outcome(d)):
                    cmd = [os.path.join(a.bin, spec.get("app", "dambreak_dry"))] + \
                        spec.get("args", []) + m.get("args", []) + \
                        ["--set", f"{xs['key']}={xv}", "--set", f"{ys['key']}={yv}",
                         "--out", d, "--quiet", "--no-plots"]
                    t0 = time.time()
                    res = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                         text=True)
                    rc = res.returncode
                    if rc == 2:  # bad case: refused before the run, nothing written
                        os.makedirs(os.path.dirname(d), exist_ok=True)
                        with open(d + ".refused", "w") as fh:
                            fh.write(res.stderr.strip() + "\n")
                    print(f"{m['name']} {xs['key']}={xv} {ys['key']}={yv}: exit {rc} "
                          f"({time.time() - t0:.0f} s)", flush=True)
                results[(xv, yv)] = outcome(d)
        # Table: rows y, columns x.
        md += [f"## {m['label']}", "",
               f"Rows: {ys['label']}; columns: {xs['label']}. Cells: outcome (time reached or "
               "time of failure [s]).", "",
               "| " + ys["label"] + " \\ " + xs["label"] + " | " +
               " | ".join(fmt(v) for v in xs["values"]) + " |",
               "|---|" + "---|" * len(xs["values"])]
        for yv in ys["values"]:
            cells = []
            for xv in xs["values"]:
                o = results.get((xv, yv))
                if not o:
                    cells.append("not run")
                    continue
                kind, t, _, _ = o
                cells.append("refused" if kind == "refused" else
                             f"{CLASSES.get(kind, (kind,))[0]} ({t:.3g} s)")
            md.append(f"| {fmt(yv)} | " + " | ".join(cells) + " |")
        md += [""]
        fails = [(k, o) for k, o in results.items() if o and o[0] != "stable"]
        if fails:
            md += ["Failure messages:", ""]
            for (xv, yv), o in fails:
                md.append(f"- {xs['key']} = {fmt(xv)}, {ys['key']} = {fmt(yv)}: {o[2]}")
            md.append("")
        # Map.
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        seen = set()
        for (xv, yv), o in results.items():
            if not o:
                continue
            name, colour, marker = CLASSES.get(o[0], (o[0], "grey", "?"))
            ax.scatter([xv], [yv], c=colour, marker=marker, s=120,
                       label=name if name not in seen else None, edgecolors="k")
            seen.add(name)
            if o[0] not in ("stable", "refused"):
                ax.annotate(f"{o[1]:.2g} s", (xv, yv), textcoords="offset points", xytext=(7, 5),
                            fontsize=7)
        ax.set_xscale(xs.get("scale", "linear"))
        ax.set_yscale(ys.get("scale", "linear"))
        ax.set_xlabel(xs["label"])
        ax.set_ylabel(ys["label"])
        ax.set_title(f"{m['label']}: {spec.get('subtitle', '')}".rstrip(": "))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        fig.tight_layout()
        png = os.path.join(a.out, f"{m['name']}.png")
        fig.savefig(png, dpi=110)
        plt.close(fig)
        md += [f"![{m['label']}]({m['name']}.png)", ""]
    with open(os.path.join(a.out, "stability.md"), "w") as fh:
        fh.write("\n".join(md) + "\n")
    print(f"report: {os.path.join(a.out, 'stability.md')}")


if __name__ == "__main__":
    main()
