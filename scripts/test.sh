#!/usr/bin/env bash
# The README's test command: installs what is missing, then builds and runs every test in
# the Release build; the laws', models', simulator's and real-time tests again at
# -O3 -march=native (the benchmarks' flags: wider packets, the 4-lane split of odd sizes,
# fused multiply-adds); every test again under AddressSanitizer + UndefinedBehaviorSanitizer;
# and the scenario-loader fuzzer for a short, bounded time.
# Usage: bash scripts/test.sh [--quick]     (--quick: Release tests only)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

run_preset() {
  local preset="$1"
  echo "== tests: $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
  ctest --preset "$preset" -j "$(nproc)"
}

run_preset release
if [ "${1:-}" != "--quick" ]; then
  run_preset native
  run_preset asan
  if [ -x scripts/fuzz.sh ]; then
    echo "== fuzz: scenario loader (bounded)"
    FUZZ_SECONDS="${FUZZ_SECONDS:-60}" bash scripts/fuzz.sh
  fi
fi
echo "all test stages passed"
