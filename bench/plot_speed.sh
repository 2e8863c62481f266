#!/usr/bin/env bash
# Time of `rendezvous plot` on Experiment 1 for two `rendezvous` binaries (each plots
# with the python/ of its own tree), alternated one process at a time: bench/README.md,
# "Session 6". Two cases per sample: everything (figures in PNG and SVG, the
# animation, report.html) and PNG figures alone (--formats png --no-animation --no-report).
#   bench/plot_speed.sh OLD_BIN NEW_BIN N
# Prints one line per sample: "<case> <label> wall <s> cpu <s> (user+sys, children included) load <1-min load average>".
set -euo pipefail
old=$1 new=$2 n=$3
here=$(cd "$(dirname "$0")/.." && pwd)
unset RENDEZVOUS_PLOT_PYTHONPATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$new" run "$here/scenarios/experiment1_ideal.yaml" --out "$work/run" --no-plots -q >/dev/null
sample() {  # case label binary plot-options...
  local case=$1 label=$2 bin=$3
  shift 3
  rm -rf "$work/dir"
  mkdir "$work/dir"
  cp "$work"/run/*.csv "$work"/run/*.json "$work"/run/*.yaml "$work/dir/"
  local load
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$bin" plot "$work/dir" -q "$@" >/dev/null
  read -r wall user sys <"$work/time"
  echo "$case $label wall $wall cpu $(echo "$user + $sys" | bc) load $load"
}
for ((i = 1; i <= n; ++i)); do
  for label in old new; do
    bin=$old
    [[ $label == new ]] && bin=$new
    sample all "$label" "$bin"
    sample png "$label" "$bin" --formats png --no-animation --no-report
  done
done
