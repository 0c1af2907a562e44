#!/usr/bin/env bash
# libFuzzer on every reader of outside data (tests/fuzz; clang from scripts/packages.txt):
#   scripts/fuzz.sh [SECONDS [TARGET...]]  # builds build-fuzz (ASan+UBSan+libFuzzer) and fuzzes each
#                                          # target for SECONDS (default 60; one per core at a
#                                          # time, $CINE_FUZZ_JOBS to change), seeded from
#                                          # tests/fuzz/corpus/<target>; a crash fails the run and
#                                          # leaves its input in build-fuzz/artifacts/
#   scripts/fuzz.sh --list                 # the targets' names, one line (.ci/run sizes its time by them)
#   scripts/fuzz.sh --coverage             # line coverage of the readers by the seed corpora
#                                          # (build-fuzzcov, llvm-cov; the table in docs/reliability.md)
# New inputs found go to build-fuzz/corpus/<target> (kept between local runs), never into the repo.
# Each target's executions per second are printed at the end (the numbers in docs/reliability.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
targets_all=(ply splat spz ksplat colmap_bin colmap_txt transforms project trajectory image)
[[ "${1:-}" == "--list" ]] && { echo "${targets_all[@]}"; exit 0; }
clang_args="-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCINE_BUILD_BENCH=OFF"

if [[ "${1:-}" == "--coverage" ]]; then
  export CINE_BUILD_DIR=build-fuzzcov CINE_CMAKE_ARGS="$clang_args -DCINE_BUILD_FUZZ=ON -DCINE_COVERAGE=ON"
  export CINE_TARGETS="cine_fuzzers"
  scripts/setup.sh
  out="$root/build-fuzzcov/profiles"
  rm -rf "$out" && mkdir -p "$out"
  objects=()
  for t in "${targets_all[@]}"; do
    bin="build-fuzzcov/fuzz/fuzz_$t"
    corpora=("tests/fuzz/corpus/$t")
    [[ -d "build-fuzz/corpus/$t" ]] && corpora+=("build-fuzz/corpus/$t")
    # -runs=0: executes every input of the corpora once and stops.
    LLVM_PROFILE_FILE="$out/$t.profraw" "$bin" -runs=0 "${corpora[@]}" > "$out/$t.log" 2>&1
    objects+=(-object "$bin")
  done
  llvm-profdata merge -sparse "$out"/*.profraw -o "$out/all.profdata"
  llvm-cov report "${objects[@]:1}" -instr-profile="$out/all.profdata" \
    core/src/io core/src/dataset core/src/project/project.cpp core/src/image.cpp core/src/json_file.cpp
  exit 0
fi

seconds="${1:-60}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=("${targets_all[@]}")
export CINE_BUILD_DIR=build-fuzz
export CINE_CMAKE_ARGS="$clang_args -DCINE_BUILD_FUZZ=ON -DCINE_SANITIZE=address,undefined -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1"
export CINE_TARGETS="cine_fuzzers"
scripts/setup.sh
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p build-fuzz/artifacts build-fuzz/logs
# One fuzzer process per core at a time: libFuzzer runs one thread, so on 2 cores two targets side by
# side take half the wall time at about the same executions per second each.
parallel="${CINE_FUZZ_JOBS:-$(nproc)}"
fuzz_target() {
  local t="$1"
  mkdir -p "build-fuzz/corpus/$t"
  # -malloc_limit_mb: no input of at most 64 KiB may make a reader allocate 512 MiB at once (the
  # bounds of docs/reliability.md); -timeout: one input taking 10 s is a hang.
  "build-fuzz/fuzz/fuzz_$t" "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" \
    -max_total_time="$seconds" -max_len=65536 -malloc_limit_mb=512 -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t-" > "build-fuzz/logs/$t.log" 2>&1
}
declare -A running=()  # pid -> target
failed=()
finish_one() {
  local pid status=0
  wait -n -p pid "${!running[@]}" || status=$?
  ((status == 0)) || failed+=("${running[$pid]}")
  unset "running[$pid]"
}
for t in "${targets[@]}"; do
  ((${#running[@]} < parallel)) || finish_one
  echo "fuzz: $t for ${seconds}s"
  fuzz_target "$t" &
  running[$!]="$t"
done
while ((${#running[@]})); do finish_one; done
if ((${#failed[@]})); then
  for t in "${failed[@]}"; do
    tail -60 "build-fuzz/logs/$t.log"
    echo "fuzz: $t FAILED; the input is in build-fuzz/artifacts/ (make it a regression under tests/data/fuzz/$t)" >&2
  done
  exit 1
fi
for t in "${targets[@]}"; do
  log="build-fuzz/logs/$t.log"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  printf 'fuzz: %-12s %10s runs %8s exec/s  %s\n' "$t" "$runs" "$rate" "$cov"
done
