#!/usr/bin/env bash
# The full validation (issue 3): every case of the reference paper at every resolution, then the
# report (validation.md and its plots). About 35 minutes on 2 cores for WC-MPS, plus about 7 for
# the comparator methods. Run through `tools/dev.sh validation` (ctest label `validation`) or
# directly:
#   tools/run_validation.sh [OUT_DIR]        (default: out/validation)
# WCMPS_VALIDATION_METHODS (default "mps") names the comparator methods (issue 6) that also run
# every case, at the two coarser resolutions of each: their runs are named <case>__<method>_...
# IISPH is not in the default list: it adds about 10 minutes. Until 2026-12-13 it stopped in 2
# of its 10 runs (LaRocque at l0 = 0.02 m: the SPS push on a film at the bed, README); since
# then all complete. WCMPS_VALIDATION_METHODS="mps iisph" made docs/validation.
# Set WCMPS_VALIDATION_METHODS="" for WC-MPS alone.
# Runs that fail are reported in validation.md and make the script exit non-zero.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${WCMPS_BIN:-$root/build/release/apps}
out=${1:-$root/out/validation}
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
failed=0
log="$out/runs.log"
: > "$log"

run() {  # run NAME APP ARGS...
  local name=$1 app=$2
  shift 2
  local t0=$SECONDS
  if "$bin/$app" "$@" --out "$out/$name" --quiet --no-plots >> "$log" 2>&1; then
    echo "ok     $name ($((SECONDS - t0)) s)" | tee -a "$log"
  else
    echo "FAILED $name ($((SECONDS - t0)) s)" | tee -a "$log"
    failed=1
  fi
}

mm="$root/cases/martin_moyce_1952/case.toml"
for r in 20 40 80; do
  run "martin_moyce_a${r}" dambreak_dry --case "$mm" --set "particles.spacing=$(awk "BEGIN{print 0.05715/$r}")"
done
for l0 in 0.015 0.01 0.005; do
  run "zhou_l0_${l0}" dambreak_dry --set "particles.spacing=$l0"
done
for l0 in 0.02 0.01 0.005; do
  run "larocque_h0.25_l0_${l0}" dambreak_dry --case "$root/cases/larocque_2013/case.toml" --set "particles.spacing=$l0"
done
for l0 in 0.02 0.01; do
  run "larocque_h0.35_l0_${l0}" dambreak_dry --case "$root/cases/larocque_2013/case_h035.toml" --set "particles.spacing=$l0"
done
for l0 in 0.005 0.0025; do
  run "janosi_gate_l0_${l0}" dambreak_wet --set "particles.spacing=$l0"
  run "janosi_instant_l0_${l0}" dambreak_wet --set "particles.spacing=$l0" --set gate.instant=true
done

# The comparator methods on the same particles, walls and probes (solver.method).
for m in ${WCMPS_VALIDATION_METHODS-mps}; do
  ms=(--set "solver.method=$m")
  for r in 20 40; do
    run "martin_moyce__${m}_a${r}" dambreak_dry --case "$mm" "${ms[@]}" --set "particles.spacing=$(awk "BEGIN{print 0.05715/$r}")"
  done
  # The Zhou case ships C = 0.85 for WC-MPS with the quiet preset; the implicit methods were
  # validated at the paper's 0.25 (cases/zhou_1999/case.toml, docs/stability.md).
  for l0 in 0.015 0.01; do
    run "zhou__${m}_l0_${l0}" dambreak_dry "${ms[@]}" --set "particles.spacing=$l0" --set time.courant=0.25
  done
  for l0 in 0.02 0.01; do
    run "larocque_h0.25__${m}_l0_${l0}" dambreak_dry --case "$root/cases/larocque_2013/case.toml" "${ms[@]}" --set "particles.spacing=$l0"
    run "larocque_h0.35__${m}_l0_${l0}" dambreak_dry --case "$root/cases/larocque_2013/case_h035.toml" "${ms[@]}" --set "particles.spacing=$l0"
  done
  run "janosi_gate__${m}_l0_0.005" dambreak_wet "${ms[@]}" --set "particles.spacing=0.005"
  run "janosi_instant__${m}_l0_0.005" dambreak_wet "${ms[@]}" --set "particles.spacing=0.005" --set gate.instant=true
done

/usr/bin/python3 "$root/tools/validation_report.py" "$out" || failed=1
echo "report: $out/validation.md"
exit $failed
