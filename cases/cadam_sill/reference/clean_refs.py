#!/usr/bin/python3
"""Clean the digitised CADAM gauge series for the engine's reference reader.
Drops the UTF-8 BOM, the header, empty fields and lines that are only ',,'; sorts by time
(stable, so equal times keep their listed order); rows of equal time are replaced by ONE row
at that time with the MEAN of their depths (a clicked vertical front: the mean is the middle of
the jump, independent of the order the points were clicked in). Writes t_s,depth_m."""
import csv, io, sys, pathlib
src = pathlib.Path(sys.argv[1]); dst = pathlib.Path(sys.argv[2])
for g in ["G4", "G10", "G13", "G20"]:
    raw = (src / f"{g}_Experimental.csv").read_bytes().decode("utf-8-sig")
    rows = []
    for i, line in enumerate(raw.splitlines()):
        f = [c.strip() for c in line.split(",") if c.strip() != ""]
        if not f: continue
        if i == 0 and f == ["X", "Y"]: continue
        assert len(f) == 2, (g, i, line)
        rows.append((float(f[0]), float(f[1])))
    n_in = len(rows)
    order = sorted(range(n_in), key=lambda k: rows[k][0])  # stable
    dec = sum(1 for k in range(1, n_in) if rows[k][0] < rows[k-1][0])
    out, groups = [], 0
    k = 0
    while k < n_in:
        t = rows[order[k]][0]; vals = []
        while k < n_in and rows[order[k]][0] == t:
            vals.append(rows[order[k]][1]); k += 1
        if len(vals) > 1: groups += 1
        out.append((t, sum(vals) / len(vals)))
    with open(dst / f"{g}.csv", "w") as fh:
        fh.write("t_s,depth_m\n")
        for t, v in out:
            fh.write(f"{t:.2f},{round(v, 4):g}\n")
    print(f"{g}: {n_in} points read, {dec} time decreases, {groups} equal-time groups merged, "
          f"{len(out)} rows written, t {out[0][0]}-{out[-1][0]} s")
