#!/usr/bin/python3
"""Turn the Google Benchmark JSON of `tools/dev.sh bench-json` into a table and charts (issue 5).

Usage: tools/bench_report.py BENCH.json OUT_DIR
       tools/bench_report.py --headline BENCH.json [--n 100000] [--threads 2] [--md FILE]

--headline prints only the table of issue 24 at one size and thread count: the whole step
(plain WC-MPS and the quiet preset) in particle-steps/s and in passes of the number density, every
kernel's time and pair rate against the number density (the engine's simplest pass, double
precision) of the same run, and beside them the simplest pass itself in double and in single
precision over the engine's Morton cells and over row-major cells (BM_SimplestPass). With
--benchmark_repetitions the median of the repetitions is used.

Writes OUT_DIR/bench.md (one row per kernel and size: time per particle [ns], particles/s,
neighbour pairs/s, the rate relative to the number-density pass at the same size and thread
count, 1 and 2 threads, and the 2-thread speed-up), OUT_DIR/bench_cost.png (time per particle-step against N,
2 threads, log-x: a flat line means the cost per particle does not grow with N) and
OUT_DIR/bench_speedup.png (2-thread over 1-thread speed-up per kernel and size). The flatness
check (cost from 1e4 to 1e6 within +-20 % of its mean) is printed per kernel.

Benchmark names are BM_<Kernel>/<N>/<threads>[/<variant>]/real_time; the variant is shown by
the benchmark's label (gradient form, cell order).
"""
import argparse
import collections
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REFERENCE = "NumberDensity"  # the simplest neighbour pass
# A kernel that visits only some targets is compared with the simplest pass over the same
# targets (the same candidates and pairs): the walls' continuity-PND pass visits the wall layer.
REFERENCES = {"WallPndRateAndDiffusion": "NumberDensityOfWalls"}


def load(path):
    with open(path) as f:
        data = json.load(f)
    rows = []
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration" or "error_occurred" in b:
            continue
        parts = b["name"].split("/")
        kernel = parts[0].removeprefix("BM_")
        nums = [int(p) for p in parts[1:] if p.isdigit()]
        if len(nums) < 2:
            continue
        n, threads = nums[0], nums[1]
        label = b.get("label", "")
        name = f"{kernel} [{label}]" if label else kernel
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        t = b["real_time"] * scale  # seconds per iteration (one pass over all particles)
        rows.append(dict(kernel=name, n=n, threads=threads, t=t,
                         ns_per_particle=t / n * 1e9,
                         particles_per_s=b.get("particles_per_s", n / t),
                         pairs_per_s=b.get("pairs_per_s", float("nan"))))
    return data.get("context", {}), rows


def load_medians(path):
    """name -> benchmark row, the median of repetitions where there are any."""
    with open(path) as f:
        data = json.load(f)
    rows, medians = {}, {}
    for b in data["benchmarks"]:
        if "error_occurred" in b:
            continue
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[b["run_name"]] = b
        elif b.get("run_type", "iteration") == "iteration":
            rows.setdefault(b.get("run_name", b["name"]), b)
    rows.update(medians)
    return data.get("context", {}), rows


def headline(path, n, threads, md_path):
    ctx, rows = load_medians(path)
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

    def find(prefix, extra=""):
        key = f"BM_{prefix}/{n}/{threads}{extra}/real_time"
        return rows.get(key)

    def secs(b):
        return b["real_time"] * scale[b.get("time_unit", "ns")]
    ref = find("NumberDensity")
    if ref is None:
        sys.exit(f"bench_report: no BM_NumberDensity/{n}/{threads} in {path}")
    t_ref = secs(ref)
    ref_single = find("NumberDensitySingle")
    out = [f"At N = {n:,} particles, {threads} threads ({ctx.get('date', '')}; "
           f"{ctx.get('num_cpus', '?')} CPUs). `x ND` is the time over that of the number "
           "density (the engine's simplest pass, double precision) in the same run; pairs "
           "vs ND is the pair rate over its pair rate; `x ND of its precision` divides a "
           "single-precision row by the single-precision number density instead.", "",
           "| benchmark | time [ms] | M particle(-step)s/s | G pairs/s | x ND | pairs vs ND | "
           "x ND of its precision |",
           "|---|---|---|---|---|---|---|"]
    order = [("WholeStep", "/0", "whole WC-MPS step, plain"),
             ("WholeStep", "/1", "whole WC-MPS step, plain, single"),
             ("WholeStepQuiet", "/0", "whole WC-MPS step, quiet preset"),
             ("WholeStepQuiet", "/1", "whole WC-MPS step, quiet preset, single"),
             ("NumberDensity", "", "number density (the reference)"),
             ("NumberDensitySingle", "", "number density, single"),
             ("SimplestPass<double>", "/1", "simplest pass, double, Morton cells"),
             ("SimplestPass<float>", "/1", "simplest pass, single, Morton cells"),
             ("SimplestPass<double>", "/2", "simplest pass, double, row-major cells"),
             ("SimplestPass<float>", "/2", "simplest pass, single, row-major cells"),
             ("NumberDensityMoments", "/1/0", "density moments + continuity rate (quiet)"),
             ("NumberDensityMoments", "/1/1", "density moments + continuity rate, single"),
             ("ViscousLaplacianWithSpsGradient", "/0", "viscous + grad u + grad nu_t"),
             ("ViscousLaplacianWithSpsGradient", "/1", "viscous + grad u + grad nu_t, single"),
             ("PressureGradientWithCollisionFlags", "/0", "pressure gradient + collision flags"),
             ("PressureGradientWithCollisionFlags", "/1",
              "pressure gradient + collision flags, single"),
             ("WallPndRateAndDiffusion", "", "walls' continuity PND (wall targets; pairs vs "
              "the walls' number density)"),
             ("Collision", "", "collision, every particle"),
             ("SortPermuteAndCellList", "", "sort + permutation + cell list (shuffled)")]
    for prefix, extra, label in order:
        b = find(prefix, extra)
        if b is None:
            out.append(f"| {label} | not in this run | | | | | |")
            continue
        t = secs(b)
        pps = b.get("particles_per_s", n / t) / 1e6
        pairs = b.get("pairs_per_s")
        pr = f"{pairs / 1e9:.2f}" if pairs else ""
        # A pass over some targets only is compared with the simplest pass over the same ones.
        rb = find(REFERENCES[prefix]) if prefix in REFERENCES else ref
        vs = f"{pairs / rb['pairs_per_s']:.2f}" if pairs and rb and rb.get("pairs_per_s") else ""
        single = ", single" in label
        same = ref_single if single else ref
        own = f"{t / secs(same):.2f}" if same is not None and prefix not in REFERENCES else ""
        out.append(f"| {label} | {t * 1e3:.2f} | {pps:.2f} | {pr} | {t / t_ref:.2f} | {vs} | "
                   f"{own} |")
    text = "\n".join(out) + "\n"
    print(text, end="")
    if md_path:
        with open(md_path, "w") as f:
            f.write(text)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--headline":
        hp = argparse.ArgumentParser(description="the headline table of one size")
        hp.add_argument("--headline", dest="json", required=True)
        hp.add_argument("--n", type=int, default=100000)
        hp.add_argument("--threads", type=int, default=2)
        hp.add_argument("--md")
        h = hp.parse_args()
        headline(h.json, h.n, h.threads, h.md)
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json")
    ap.add_argument("out")
    a = ap.parse_args()
    ctx, rows = load(a.json)
    if not rows:
        sys.exit(f"bench_report: no benchmark rows in {a.json}")
    os.makedirs(a.out, exist_ok=True)
    by = {(r["kernel"], r["n"], r["threads"]): r for r in rows}
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    sizes = sorted({r["n"] for r in rows})

    md = ["# Benchmark results", "",
          f"From `{os.path.basename(a.json)}` ({ctx.get('date', '')}, "
          f"{ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
          f"build {ctx.get('library_build_type', '?')}). Time per particle is the wall time of "
          "one pass over all particles divided by N; `vs ND` is the pair rate relative to the "
          "number-density pass (the simplest neighbour pass) at the same N and thread count, "
          "over the same targets (the walls' pass against the number density of the wall "
          "layer, NumberDensityOfWalls); speed-up is 1-thread time over 2-thread time.", "",
          "| kernel | N | ns/particle (1 thr) | ns/particle (2 thr) | M particles/s (2 thr) "
          "| G pairs/s (2 thr) | vs ND (1 thr) | vs ND (2 thr) | speed-up |",
          "|---|---|---|---|---|---|---|---|---|"]
    flat = []
    for k in kernels:
        for n in sizes:
            r1, r2 = by.get((k, n, 1)), by.get((k, n, 2))
            if not (r1 or r2):
                continue
            refk = REFERENCES.get(k.split(" [")[0], REFERENCE)

            def vs_ref(r, threads):
                ref = by.get((refk, n, threads))
                if r and ref and r["pairs_per_s"] == r["pairs_per_s"]:
                    return f"{r['pairs_per_s'] / ref['pairs_per_s']:.2f}"
                return ""
            vs1, vs = vs_ref(r1, 1), vs_ref(r2, 2)
            fmt = lambda r, key, s=1.0, p=2: f"{r[key] * s:.{p}f}" if r else ""  # noqa: E731
            sp = f"{r1['t'] / r2['t']:.2f}" if (r1 and r2) else ""
            pairs = fmt(r2, "pairs_per_s", 1e-9) if r2 and r2["pairs_per_s"] == r2[
                "pairs_per_s"] else ""
            md.append(f"| {k} | {n:.0e} | {fmt(r1, 'ns_per_particle', 1, 1)} | "
                      f"{fmt(r2, 'ns_per_particle', 1, 1)} | {fmt(r2, 'particles_per_s', 1e-6)} | "
                      f"{pairs} | {vs1} | {vs} | {sp} |")
        costs = [by[(k, n, 2)]["ns_per_particle"] for n in sizes
                 if 1e4 <= n <= 1e6 and (k, n, 2) in by]
        if len(costs) >= 2:
            mean = sum(costs) / len(costs)
            dev = max(abs(c / mean - 1) for c in costs)
            flat.append((k, dev))
    md += ["", "Flatness of the 2-thread cost per particle from 1e4 to 1e6 (largest departure "
           "from the mean; the target is 20 %):", "",
           "| kernel | largest departure | within 20 % |", "|---|---|---|"]
    for k, dev in flat:
        md.append(f"| {k} | {100 * dev:.0f} % | {'yes' if dev <= 0.2 else 'NO'} |")
    md += ["", "![cost](bench_cost.png)", "", "![speed-up](bench_speedup.png)", ""]
    with open(os.path.join(a.out, "bench.md"), "w") as f:
        f.write("\n".join(md))

    # Cost per particle against N, 2 threads.
    fig, ax = plt.subplots(figsize=(9, 6))
    for k in kernels:
        pts = [(n, by[(k, n, 2)]["ns_per_particle"]) for n in sizes if (k, n, 2) in by]
        if pts:
            ax.plot(*zip(*pts), marker="o", label=k)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles N")
    ax.set_ylabel("wall time per particle and pass, 2 threads [ns]")
    ax.set_title("Cost per particle-step against problem size (flat = no growth with N)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "bench_cost.png"), dpi=120)
    plt.close(fig)

    # Speed-up 2 threads over 1 thread.
    fig, ax = plt.subplots(figsize=(10, 5))
    groups = collections.OrderedDict()
    for k in kernels:
        groups[k] = [by[(k, n, 1)]["t"] / by[(k, n, 2)]["t"] if (k, n, 1) in by and (k, n, 2) in by
                     else 0.0 for n in sizes]
    width = 0.8 / max(1, len(sizes))
    for s_i, n in enumerate(sizes):
        ax.bar([i + s_i * width for i in range(len(kernels))], [groups[k][s_i] for k in kernels],
               width, label=f"N = {n:.0e}")
    ax.axhline(2.0, color="k", lw=0.8, ls="--")
    ax.axhline(1.8, color="r", lw=0.8, ls=":")
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(kernels))])
    ax.set_xticklabels(kernels, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("speed-up, 2 threads over 1")
    ax.set_title("Thread speed-up (dashed: ideal 2; dotted: the 1.8 target of the whole step)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "bench_speedup.png"), dpi=120)
    plt.close(fig)
    for k, dev in flat:
        print(f"{k:55s} cost departure {100 * dev:5.1f} %  {'ok' if dev <= 0.2 else 'NOT FLAT'}")
    print(f"report: {os.path.join(a.out, 'bench.md')}")


if __name__ == "__main__":
    main()
