#!/usr/bin/env bash
# The reference paper's sound-speed study on the Zhou case (issue 4): c0 = 10, 25, 35 and 50 m/s
# and the derived 10 u_max rule (c0 = 20 sqrt(gH) = 48.5 m/s), at l0 = 0.02 and 0.01 m, then
# the chart of every oscillation statistic and the pressure errors against c0.
#   tools/sound_speed_study.sh [OUT_DIR] [extra --set options for every run]
# About 5 minutes on 2 cores. Writes OUT_DIR/sound_speed.md and OUT_DIR/sound_speed_*.png.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${WCMPS_BIN:-$root/build/release/apps}
out=${1:-$root/out/sound_speed}
[ $# -gt 0 ] && shift
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
failed=0
for l0 in 0.02 0.01; do
  for c0 in 10 25 35 50 rule; do
    name="c0_${c0}_l0_${l0}"
    # The 10 u_max rule with u_max = 2 sqrt(gH), H = 0.6 m (method.md §1.8): 48.52 m/s, what
    # the engine derives when a case gives no sound speed.
    value=$c0
    [ "$c0" = rule ] && value=$(awk 'BEGIN{print 20*sqrt(9.81*0.6)}')
    set_c0=(--set "eos.sound_speed=$value")
    t0=$SECONDS
    # Plain WC-MPS, the paper's scheme (the Zhou case ships with remedies.preset = "quiet");
    # extra options come after, so --set remedies.preset=quiet studies the cure.
    if "$bin/dambreak_dry" --set "particles.spacing=$l0" "${set_c0[@]}" --set remedies.preset=none "$@" \
         --out "$out/$name" --quiet --no-plots >> "$out/runs.log" 2>&1; then
      echo "ok     $name ($((SECONDS - t0)) s)"
    else
      echo "FAILED $name ($((SECONDS - t0)) s): see $out/$name.failed/summary.json"
    fi
  done
done
/usr/bin/python3 "$root/tools/sound_speed_report.py" "$out" || failed=1
exit $failed
