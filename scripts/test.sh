#!/usr/bin/env bash
# Runs the whole test suite of the build made by scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)"
ctest --test-dir build -j"$(nproc)" --output-on-failure --timeout 900
# A short run of each libFuzzer harness (docs/fuzzing.md; label fuzz).
cmake --build build-fuzz -j"$(nproc)" --target fuzzers
ctest --test-dir build-fuzz -j"$(nproc)" --output-on-failure --timeout 900
