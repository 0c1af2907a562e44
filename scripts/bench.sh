#!/usr/bin/env bash
# Builds and runs the benchmarks in tests/bench (never run by ctest: they measure, tests check).
#   scripts/bench.sh              every benchmark whose name does not start with bench_long_
#   scripts/bench.sh render       only benchmarks whose name contains "render"
# Each benchmark prints medians and ratios measured in one run; results are also written as
# JSON under out/bench/. Absolute times on a shared 2-core machine are noisy: compare ratios.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup.sh
mkdir -p out/bench
filter="${1:-}"
for b in build/bench/bench_*; do
  name="$(basename "$b")"
  if [[ -z "$filter" ]]; then
    [[ "$name" == bench_long_* ]] && continue
  else
    [[ "$name" == *"$filter"* ]] || continue
  fi
  echo "=== $name"
  "$b" --json "out/bench/$name.json"
done
