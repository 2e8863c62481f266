#!/usr/bin/env bash
# Byte-compares the run folders two `rendezvous` binaries write for every shipped
# scenario, on both engines (--engine reference and the default, auto):
#
#   scripts/compare_run_outputs.sh [--keep-going] OLD_BINARY NEW_BINARY [DURATION_S]
#
# Each scenario runs with --no-plots --no-timing (wall_time_s, the only wall-clock field,
# is then null) and, when DURATION_S is given (default 2), --set
# simulation.duration=DURATION_S (in full when the scenario rejects that duration, e.g.
# for an event after it); experiment1 also runs in full. Every file of the two
# folders (timeseries.csv, robots.csv, summary.json, scenario.yaml, whatever else the
# run writes) must be equal byte for byte. Exits 1 on the first difference; with
# --keep-going, compares every run, names each that differs, and exits 1 at the end
# (for a change that is meant to alter some runs and no others).
set -euo pipefail
usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
keep_going=0
args=()
for arg in "$@"; do
  case "$arg" in
    -h|--help) usage; exit 0 ;;
    --keep-going) keep_going=1 ;;
    -*) echo "compare_run_outputs.sh: unknown option '$arg'" >&2; usage >&2; exit 2 ;;
    *) args+=("$arg") ;;
  esac
done
if [ ${#args[@]} -lt 2 ] || [ ${#args[@]} -gt 3 ]; then
  echo "compare_run_outputs.sh: needs OLD_BINARY and NEW_BINARY" >&2; usage >&2; exit 2
fi
old=${args[0]}
new=${args[1]}
duration=${args[2]:-2}
differ=0
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

compare() {  # name, then the run's arguments
  local name=$1
  shift
  "$old" run "$@" --no-plots --no-timing -q --out "$work/old" --force
  "$new" run "$@" --no-plots --no-timing -q --out "$work/new" --force
  if ! diff -r "$work/old" "$work/new" >"$work/diff.txt"; then
    echo "DIFFERENT: $name" >&2
    head -c 2000 "$work/diff.txt" >&2
    echo >&2
    [ $keep_going -eq 1 ] || exit 1
    differ=1
    rm -rf "$work/old" "$work/new"
    return 0
  fi
  echo "same: $name ($(ls "$work/new" | tr '\n' ' '))"
}

for scenario in "$root"/scenarios/*.yaml; do
  base=$(basename "$scenario" .yaml)
  short=(--set "simulation.duration=$duration")
  label="${duration} s"
  if ! "$old" validate "$scenario" "${short[@]}" >/dev/null 2>&1; then
    short=()  # e.g. an event later than DURATION_S: the full run
    label=full
  fi
  for engine in reference auto; do
    compare "$base, $engine, $label" "$scenario" --engine "$engine" "${short[@]}"
  done
done
for engine in reference auto; do
  compare "experiment1, $engine, full" "$root/scenarios/experiment1.yaml" --engine "$engine"
done
exit $differ
