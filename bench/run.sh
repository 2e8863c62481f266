#!/bin/sh
# Runs the Google Benchmark suite and the whole-program comparison.
#   bench/run.sh [build-dir]      (configure with -DRENDEZVOUS_BUILD_BENCHMARKS=ON)
# Timings are noisy when other jobs share the 2 cores: the load average is printed.
set -e
BUILD=${1:-build-perf}
cmake --build "$BUILD" -j2 --target rendezvous_bench rendezvous_fast_run
echo "load average: $(cat /proc/loadavg)"
"$BUILD/bench/rendezvous_bench" --benchmark_out="$BUILD/bench/results.json" \
  --benchmark_out_format=json ${BENCH_FILTER:+--benchmark_filter=$BENCH_FILTER}
echo "load average: $(cat /proc/loadavg)"
/usr/bin/python3 "$(dirname "$0")/compare.py" --build "$BUILD"
