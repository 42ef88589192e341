#!/usr/bin/python3
"""Ensembles of one case: the run-to-run scatter of its errors, and two ensembles side by side.

A run of a dam break is chaotic past the first impact: a change of the sound speed c0 by
1e-4 m/s (the same physics, other rounding) moves the late gauges by centimetres. The scatter of
such runs is the yardstick a change of the code is measured against (issue 24: "within the
scatter of a ten-run ensemble of today's code").

  tools/ensemble.py run OUT_DIR [--bin BUILD/apps] [--runs 10] [--jobs 2] [--threads 1]
                    [--c0 35] [-- app arguments...]
      runs apps/dambreak_dry --runs times with eos.sound_speed = c0 + offsets (0, +1e-4, -1e-4,
      +2e-4, ... m/s), --jobs at once with OMP_NUM_THREADS=--threads each, into OUT_DIR/c0_<v>/,
      then writes OUT_DIR/ensemble.json (every metric: values, mean, sd, min, max).
      Runs whose summary.json exists are kept (a stopped ensemble resumes).
  tools/ensemble.py compare A_DIR B_DIR [--labels A B] [--md FILE]
      the two ensembles' metrics side by side (mean +- sd [min, max]) and, for every error (all
      are magnitudes: smaller is better), Welch's t of B's mean over A's. B is within A's
      scatter where it is not worse beyond it: t <= 2 (B's mean at most two standard errors of
      the difference above A's). Exit status 1 if some error is not.

Metrics (summary.json): H1, H2 depth RMSE [m]; wall pressure RMSE low-passed at 20 Hz [Pa];
the first-impact peak error and the arrival error (absolute values); noise RMS at 10 and 50 Hz / (rho0 g H);
peak density error [1] (the spatial noise needs snapshots, which ensembles leave off); the
RMSE and first-peak error of another case's series probes (Martin & Moyce's front and height); every
error a case reports at given times (LaRocque's surface and velocity profiles, the Jánosi bore:
"surface RMSE, t = 1 s"); wall time [s] and particle-steps/s (not judged: ensembles run two at a
time). Another case: pass its file and its sound speed, e.g.
  tools/ensemble.py run OUT --c0 31.32091952673165 -- --case cases/larocque_2013/case.toml
(a case without eos.sound_speed derives c0: summary.json's derived.c0_m_per_s gives it).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

# name -> (getter, unit, kind): kind "error" (smaller is better) or "info" (not judged)
def _stat(d, fc):
    for s in d["oscillation"]["signals"]["P"]["stats"]:
        if abs(s["fc_hz"] - fc) < 1e-9:
            return s["noise_rms"]
    return None


def _num(x):
    return None if x is None else float(x)


METRICS = {
    "H1 RMSE [m]": (lambda d: _num(d["errors"]["H1"]["rmse"]), "error"),
    "H2 RMSE [m]": (lambda d: _num(d["errors"]["H2"]["rmse"]), "error"),
    "P RMSE 20 Hz [Pa]": (lambda d: _num(d["errors"]["P"]["rmse_lowpass"]), "error"),
    "first-peak error, absolute [1]": (lambda d: abs(d["errors"]["P"]["first_peak_error_rel"]), "error"),
    "arrival error, absolute [s]": (
        lambda d: None if d["errors"]["P"]["arrival_error_s"] is None
        else abs(d["errors"]["P"]["arrival_error_s"]), "error"),
    "noise 10 Hz [1]": (lambda d: _stat(d, 10.0), "error"),
    "noise 50 Hz [1]": (lambda d: _stat(d, 50.0), "error"),
    "peak density error [1]": (lambda d: _num(d["run"]["peak_density_error"]), "error"),
    "wall time [s]": (lambda d: _num(d["run"]["wall_time_s"]), "info"),
    "M particle-steps/s": (lambda d: d["run"]["particle_steps_per_s"] / 1e6, "info"),
}


def offsets(n):
    out = [0.0]
    k = 1
    while len(out) < n:
        out.append(k * 1e-4)
        if len(out) < n:
            out.append(-k * 1e-4)
        k += 1
    return out


def run_one(args, c0, extra):
    folder = os.path.join(args.out, f"c0_{c0:.4f}")
    if os.path.exists(os.path.join(folder, "summary.json")):
        return folder
    cmd = [os.path.join(args.bin, "dambreak_dry"), "--quiet", "--no-plots", "--out", folder,
           "--set", "output.snapshots=false", "--set", f"eos.sound_speed={c0:.4f}"] + extra
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    res = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if res.returncode != 0 and not os.path.exists(os.path.join(folder, "summary.json")):
        sys.stderr.write(f"ensemble: run c0 = {c0:.4f} failed ({res.returncode}): {res.stderr}\n")
    return folder


def summarise(values):
    vals = [v for v in values if v is not None and math.isfinite(v)]
    if not vals:
        return {"values": values, "n": 0}
    mean = sum(vals) / len(vals)
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1)) if len(vals) > 1 else 0.0
    return {"values": values, "n": len(vals), "mean": mean, "sd": sd, "min": min(vals),
            "max": max(vals)}


def collect(folders):
    rows = []
    for f in folders:
        p = os.path.join(f, "summary.json")
        if not os.path.exists(p):
            continue
        with open(p) as fh:
            d = json.load(fh)
        row = {"folder": os.path.basename(f), "status": d.get("status")}
        for name, (get, _) in METRICS.items():
            try:
                row[name] = get(d)
            except (KeyError, TypeError):
                row[name] = None
        # The other cases' series probes (Martin & Moyce's front and column height): their RMSE
        # and absolute first-peak error, in the probe's unit.
        for key, e in d.get("errors", {}).items():
            if key in ("H1", "H2", "P") or not isinstance(e, dict) or "rmse" not in e:
                continue
            unit = "Pa" if "Pa" in str(e.get("unit", "")) else "m"
            row[f"{key} RMSE [{unit}]"] = _num(e["rmse"])
            if e.get("first_peak_error_rel") is not None:
                row[f"{key} first-peak error, absolute [1]"] = abs(float(e["first_peak_error_rel"]))
        # The other cases' errors at given times (profiles of LaRocque, the Jánosi bore).
        for key, e in d.get("errors", {}).items():
            for t in e.get("times", []) if isinstance(e, dict) else []:
                if t.get("valid", True) and t.get("rmse") is not None:
                    row[f"{key} RMSE, t = {t['t_s']:g} s"] = float(t["rmse"])
        rows.append(row)
    return rows


def metric_kinds(rows):
    """METRICS and, in order of appearance, the per-time errors the rows carry: name -> kind."""
    kinds = {name: kind for name, (_, kind) in METRICS.items()}
    for r in rows:
        for name in r:
            if (name.endswith(" s") and " RMSE, t = " in name) or name.endswith(
                    (" RMSE [m]", " RMSE [Pa]", " first-peak error, absolute [1]")):
                kinds.setdefault(name, "error")
    return kinds


def cmd_run(args, extra):
    os.makedirs(args.out, exist_ok=True)
    c0s = [args.c0 + o for o in offsets(args.runs)]
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        folders = list(pool.map(lambda c: run_one(args, c, extra), c0s))
    rows = collect(folders)
    stats = {name: summarise([r.get(name) for r in rows]) for name in metric_kinds(rows)}
    doc = {"app_args": extra, "threads_per_run": args.threads, "runs": rows, "stats": stats}
    with open(os.path.join(args.out, "ensemble.json"), "w") as fh:
        json.dump(doc, fh, indent=1)
    print(f"ensemble: {len(rows)} of {len(c0s)} runs in {args.out}/ensemble.json")
    return 0 if len(rows) == len(c0s) else 1


def fmt(s, name):
    if s.get("n", 0) == 0:
        return "not measured"
    digits = 3 if "Pa" in name or "wall" in name or "M particle" in name else 4
    f = lambda v: f"{v:.{digits}g}"  # noqa: E731
    return f"{f(s['mean'])} +- {f(s['sd'])} [{f(s['min'])}, {f(s['max'])}]"


def cmd_compare(args):
    docs = []
    for d in (args.a, args.b):
        # The statistics again from the runs' summaries (the metric list may have grown since
        # the ensemble was run); runs that stopped (a .failed folder) are not members.
        folders = sorted(os.path.join(d, f) for f in os.listdir(d)
                         if re.fullmatch(r"c0_[0-9.]+", f))
        rows = collect(folders)
        stopped = [f for f in os.listdir(d) if re.fullmatch(r"c0_[0-9.]+\.failed", f)]
        if stopped:
            print(f"ensemble: {d}: {len(stopped)} runs stopped (blow-up or failure), not members")
        kinds = metric_kinds(rows)
        docs.append({"runs": rows, "kinds": kinds,
                     "stats": {name: summarise([r.get(name) for r in rows]) for name in kinds}})
    la, lb = args.labels
    lines = [f"| metric | {la} (n = {len(docs[0]['runs'])}) | {lb} (n = {len(docs[1]['runs'])}) "
             "| within the scatter of " + la + " |", "|---|---|---|---|"]
    all_ok = True
    kinds = dict(docs[0]["kinds"])
    for name, kind in docs[1]["kinds"].items():
        kinds.setdefault(name, kind)
    for name, kind in kinds.items():
        a, b = docs[0]["stats"].get(name, {"n": 0}), docs[1]["stats"].get(name, {"n": 0})
        if a.get("n", 0) == 0 and b.get("n", 0) == 0:
            continue  # a metric of another case (the Zhou gauges on LaRocque, say)
        verdict = ""
        if kind == "error":
            if a.get("n", 0) < 2 or b.get("n", 0) < 2:
                verdict = "not measured (fewer than two completed runs)"
                all_ok = False
            else:
                se = math.sqrt(a["sd"] ** 2 / a["n"] + b["sd"] ** 2 / b["n"])
                t = (b["mean"] - a["mean"]) / se if se > 0 else 0.0
                ok = t <= 2
                all_ok &= ok
                verdict = f"{'yes' if ok else 'NO'} (t = {t:+.1f})"
        elif a.get("n") and b.get("n"):
            verdict = f"ratio {b['mean'] / a['mean']:.2f}"
        lines.append(f"| {name} | {fmt(a, name)} | {fmt(b, name)} | {verdict} |")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.md:
        with open(args.md, "w") as fh:
            fh.write(text)
    return 0 if all_ok else 1


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("out")
    r.add_argument("--bin", default="build/release/apps")
    r.add_argument("--runs", type=int, default=10)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--c0", type=float, default=35.0, help="the case's sound speed [m/s]")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--labels", nargs=2, default=["A", "B"])
    c.add_argument("--md")
    args = ap.parse_args(argv)
    if args.cmd == "run":
        return cmd_run(args, extra)
    return cmd_compare(args)


if __name__ == "__main__":
    sys.exit(main())
