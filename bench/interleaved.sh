#!/usr/bin/env bash
# Whole-process wall time of two `rendezvous` binaries, alternated one process at a
# time (A, B, A, B, ...), N samples each: bench/README.md, "Session 5".
#   bench/interleaved.sh OLD_BIN NEW_BIN N -- run SCENARIO [options]
# Prints one line per sample: "<label> <seconds>".
set -euo pipefail
old=$1 new=$2 n=$3
shift 3
[[ $1 == -- ]] && shift
for ((i = 1; i <= n; ++i)); do
  for label in old new; do
    bin=$old
    [[ $label == new ]] && bin=$new
    out=$(mktemp -d)
    t0=$(date +%s.%N)
    "$bin" "$@" --out "$out" -q >/dev/null 2>&1
    t1=$(date +%s.%N)
    rm -rf "$out"
    echo "$label $(echo "$t1 - $t0" | bc -l | sed 's/^\./0./')"
  done
done
