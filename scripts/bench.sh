#!/usr/bin/env bash
# Runs the Google Benchmark kernels on one core (see bench/BENCHMARKS.md for the numbers).
#   scripts/bench.sh [extra Google Benchmark flags]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$root/build}"
cmake --build "$build_dir" --target loom_bench
taskset -c 0 "$build_dir/bench/loom_bench" --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true "$@"
