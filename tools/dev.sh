#!/usr/bin/env bash
# One command does the whole set-up on a fresh Debian 12 machine: it installs the Debian
# packages that are missing (apt-get, as root), configures and builds with CMake presets, then
# runs what was asked.
#
#   tools/dev.sh run [app options]   build, then OMP_NUM_THREADS=2 apps/dambreak_dry (Zhou 1999)
#   tools/dev.sh test                build, then the default test suite (ctest --preset release)
#   tools/dev.sh sanitize            build with ASan + UBSan, then the unit tests under them
#   tools/dev.sh validation          build, then the long validation runs (ctest label validation)
#   tools/dev.sh bench [args]        build, then the Google Benchmark suite
#   tools/dev.sh bench-report [DIR]  the whole suite to DIR/bench.json (default out/bench),
#                                    then its table and charts (DIR/bench.md, *.png)
#   tools/dev.sh bench-headline [DIR] the headline benchmarks at 10^5 particles, 2 threads, 3
#                                    repetitions, to DIR/headline.json (default out/bench) and
#                                    its table DIR/headline.md (docs/performance.md)
#   tools/dev.sh fuzz [SECONDS]      libFuzzer on the case loader and --set parser (clang;
#                                    default 120 s), corpus tests/fuzz/corpus, findings in
#                                    build/fuzz/findings
#   tools/dev.sh build               only install and build
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
what=${1:-}
[ $# -gt 0 ] && shift

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libhdf5-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-scipy python3-h5py
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "dev.sh: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {  # $1 = preset, $2... = targets (default: all)
  install_missing
  local preset=$1
  shift
  [ -f "build/$preset/build.ninja" ] || cmake --preset "$preset" >/dev/null
  if [ $# -gt 0 ]; then
    cmake --build --preset "$preset" --target "$@"
  else
    cmake --build --preset "$preset"
  fi
}

case "$what" in
  run)
    build release dambreak_dry
    OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} exec build/release/apps/dambreak_dry "$@"
    ;;
  test)
    build release
    exec ctest --preset release "$@"
    ;;
  sanitize)
    build asan
    exec ctest --preset asan "$@"
    ;;
  fuzz)
    packages+=(clang)
    install_missing
    secs=${1:-120}
    cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
    cmake --build build/fuzz
    mkdir -p build/fuzz/corpus build/fuzz/findings
    # New inputs go to build/fuzz/corpus (the checked-in seeds are read only); bounded time,
    # 10 s per input, 2 GiB of memory: a hang or an unbounded allocation is a finding.
    exec build/fuzz/case_loader_fuzz build/fuzz/corpus tests/fuzz/corpus \
      -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix=build/fuzz/findings/ -print_final_stats=1
    ;;
  validation)
    build release
    exec ctest --preset validation "$@"
    ;;
  bench)
    build release wcmps_bench
    OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} exec build/release/bench/wcmps_bench "$@"
    ;;
  bench-report)
    build release wcmps_bench
    dir=${1:-out/bench}
    mkdir -p "$dir"
    OMP_NUM_THREADS=2 build/release/bench/wcmps_bench --benchmark_out="$dir/bench.json" \
      --benchmark_out_format=json
    exec /usr/bin/python3 tools/bench_report.py "$dir/bench.json" "$dir"
    ;;
  bench-headline)
    build release wcmps_bench
    dir=${1:-out/bench}
    mkdir -p "$dir"
    OMP_NUM_THREADS=2 build/release/bench/wcmps_bench --benchmark_repetitions=3 \
      --benchmark_filter='^BM_(WholeStep|WholeStepQuiet|NumberDensity|NumberDensitySingle|NumberDensityOfWalls|SimplestPass<(double|float)>|NumberDensityMoments|ViscousLaplacianWithSpsGradient|PressureGradientWithCollisionFlags|WallPndRateAndDiffusion|Collision|SortPermuteAndCellList)/100000/2(/[0-9]+)*/real_time$' \
      --benchmark_out="$dir/headline.json" --benchmark_out_format=json >/dev/null
    exec /usr/bin/python3 tools/bench_report.py --headline "$dir/headline.json" --md "$dir/headline.md"
    ;;
  build)
    build release
    ;;
  *)
    sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
