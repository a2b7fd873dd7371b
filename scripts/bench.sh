#!/usr/bin/env bash
# SPDX-License-Identifier: MPL-2.0
# Builds the Release tree, runs every benchmark binary (build/release/bench/bench_*) with JSON
# output into build/bench-results/, and regenerates docs/benchmarks.md and
# docs/images/bench_*.png from the results (scripts/bench_report.py).
#
# Usage: scripts/bench.sh [--no-build] [--only NAME[,NAME...]] [--report-only] [-- BENCHMARK_ARGS...]
#   --no-build      use the existing build/release tree as it is
#   --only a,b      run only bench_a, bench_b (the report uses whatever JSON files exist)
#   --report-only   do not run anything; regenerate the report from build/bench-results/*.json
#   BENCHMARK_ARGS  passed to every binary (e.g. --benchmark_filter=Paper/ --benchmark_repetitions=3)
# Environment:
#   DESCRY_BENCH_LARGE=1   larger sizes (bench_paper: 1.6M-vertex meshes; ~10 more minutes)
#   BUILD_DIR              default build/release;  RESULTS_DIR  default build/bench-results
#   JOBS                   parallel build jobs, default 2
# Default sizes keep the whole suite under ~10 minutes on a 2-core machine.
# Needs: cmake, a C++20 compiler, Google Benchmark (libbenchmark-dev), python3, and
# python3-matplotlib for the plots (the report is written without plots if it is missing).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${BUILD_DIR:-build/release}"
results="${RESULTS_DIR:-build/bench-results}"
jobs="${JOBS:-2}"
do_build=1
do_run=1
only=""
bench_args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --report-only) do_build=0; do_run=0 ;;
    --only) only="$2"; shift ;;
    --) shift; bench_args=("$@"); break ;;
    -h|--help) sed -n '3,18p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ $do_build == 1 ]]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DDESCRY_WERROR=ON -DDESCRY_BUILD_BENCHMARKS=ON \
        -DDESCRY_UNOPTIMISED_EXTRAS=OFF
  # Only the benchmarks: the report needs nothing else.
  targets=()
  for src in bench/bench_*.cpp; do targets+=(--target "$(basename "$src" .cpp)"); done
  cmake --build "$build_dir" -j"$jobs" "${targets[@]}"
fi

mkdir -p "$results"
if [[ $do_run == 1 ]] && grep -q '^DESCRY_UNOPTIMISED_EXTRAS:BOOL=ON' "$build_dir/CMakeCache.txt" 2>/dev/null; then
  echo "bench.sh: $build_dir was configured by scripts/test.sh with unoptimised benchmarks; run without --no-build" >&2
  exit 2
fi
if [[ $do_run == 1 ]]; then
  {
    echo "date_utc=$(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "uptime_before=$(uptime)"
    echo "large=${DESCRY_BENCH_LARGE:-0}"
    echo "command=scripts/bench.sh ${*:-}"
  } > "$results/run_info.txt"
  start=$(date +%s)
  for exe in "$build_dir"/bench/bench_*; do
    [[ -x "$exe" && -f "$exe" ]] || continue
    name="$(basename "$exe")"
    short="${name#bench_}"
    if [[ -n "$only" && ",$only," != *",$short,"* ]]; then continue; fi
    echo "== $name (load: $(cut -d' ' -f1-3 /proc/loadavg))"
    t0=$(date +%s)
    # A failing binary is reported and skipped: the report marks its module as missing.
    if ! "$exe" --benchmark_format=json --benchmark_out="$results/$name.json" --benchmark_out_format=json \
        "${bench_args[@]}" > "$results/$name.log" 2>&1; then
      echo "   FAILED (see $results/$name.log)" >&2
      echo "failed=$name" >> "$results/run_info.txt"
    fi
    echo "seconds_$name=$(( $(date +%s) - t0 ))" >> "$results/run_info.txt"
    echo "   $(( $(date +%s) - t0 )) s"
  done
  echo "total_seconds=$(( $(date +%s) - start ))" >> "$results/run_info.txt"
  echo "uptime_after=$(uptime)" >> "$results/run_info.txt"
fi

# The Debian python3-matplotlib is installed for /usr/bin/python3, which may not be the first
# python3 on PATH (pyenv); use whichever has matplotlib.
py=python3
if ! python3 -c 'import matplotlib' 2>/dev/null && /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  py=/usr/bin/python3
fi
"$py" scripts/bench_report.py --results "$results" --build "$build_dir" --out docs/benchmarks.md \
  --images docs/images
