#!/usr/bin/env bash
# Regenerate the README's figures: Experiment 1's paper figures (Figs. 4-7) exactly as
# `rendezvous run scenarios/experiment1.yaml` writes them, copied to
# docs/images/experiment1_<figure>.png. tests/plots/test_readme_images.py checks that
# the README shows these files and that they are what the current code draws.
#   scripts/readme_images.sh [BUILD_DIR]      (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/apps/rendezvous" run "$here/scenarios/experiment1.yaml" --out "$out/run" -q \
  --no-timing >/dev/null
for name in trajectories total_distance linear_velocity rendezvous_flag; do
  cp "$out/run/figures/$name.png" "$here/docs/images/experiment1_$name.png"
done
ls -l "$here"/docs/images/experiment1_*.png
