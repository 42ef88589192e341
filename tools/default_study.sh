#!/bin/bash
# The study behind the engine's default remedies (docs/defaults.md): every shipped case at its
# own resolution, plain WC-MPS (remedies.preset = "none") and the quiet preset, one OpenMP thread
# per run, one run at a time. Writes <out>/out_<case>_<preset>/ and prints the table
# (tools/default_table.py). About 50 minutes on one core.
# Usage: tools/default_study.sh OUT_DIR [BUILD_DIR]   (BUILD_DIR default: build/release)
set -euo pipefail
out=${1:?usage: tools/default_study.sh OUT_DIR [BUILD_DIR]}
build=${2:-build/release}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
export OMP_NUM_THREADS=1
run() {  # name app case [--set ...]
    local name=$1 app=$2 case=$3
    shift 3
    for p in none quiet; do
        local o="$out/out_${name}_$p"
        [ -f "$o/summary.json" ] && continue
        "$build/apps/$app" --case "$root/$case" --out "$o" --no-plots --quiet \
            --set remedies.preset=$p "$@"
    done
}
run zhou dambreak_dry cases/zhou_1999/case.toml
run mm dambreak_dry cases/martin_moyce_1952/case.toml
run lr25 dambreak_dry cases/larocque_2013/case.toml
run lr35 dambreak_dry cases/larocque_2013/case_h035.toml
run still dambreak_dry cases/still_tank/case.toml --set time.end=5
run janosi dambreak_wet cases/janosi_2004/case.toml
/usr/bin/python3 "$root/tools/default_table.py" "$out"
