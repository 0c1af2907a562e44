#!/usr/bin/env bash
# Builds and runs the tests under sanitizers, each kind in its own build folder:
#   scripts/sanitize.sh asan   # every test with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)
#   scripts/sanitize.sh tsan   # the threaded tests with ThreadSanitizer (build-tsan): core (parallel_for,
#                              # TrainingJob, ...) and ui (the editor's preview and export workers, autosave,
#                              # the editor itself run end to end under Xvfb)
# Extra arguments go to ctest (e.g. -R Ply). Any report fails the test it happens in. The only
# suppressions are for code outside cinesplat (Mesa/llvmpipe, LLVM); see scripts/sanitizers/*.supp.
# These builds keep assert() on (-UNDEBUG) and, for asan, libstdc++'s bounds checks.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
kind="${1:?usage: scripts/sanitize.sh asan|tsan [ctest arguments]}"
shift
supp="$root/scripts/sanitizers"
# -O1: the instrumented build compiles in about half the time of -O3 and still runs the suite fast.
# Unity build (CMake puts 8 sources into one compiler run): the headers (Eigen, nlohmann/json, imgui)
# are parsed once per 8 sources, and these cold builds, which ccache cannot help on a clean clone,
# take less than half the time (cine_core under TSan at -O1, cold: 166 s one by one, 73 s unity).
# The plain build stays one source per compiler run, as the editor's incremental loop wants.
common="-DCINE_BUILD_BENCH=OFF -DCMAKE_UNITY_BUILD=ON -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1"
case "$kind" in
  asan)
    export CINE_BUILD_DIR=build-asan
    export CINE_CMAKE_ARGS="-DCINE_SANITIZE=address,undefined $common"
    export CINE_TARGETS=""
    # All but cli_lab_quick: that is a measurement (`lab --quick`, ~200 s plain) which instrumented
    # passes its 10-minute limit; what it runs (cluster, estimate, simulate, render, the charts' JSON)
    # the core and cli tests run here too.
    # Not ArtistSession.*: it chains what EditorSession, EditorBrush, EditorExport and the autosave
    # tests run here (94 s plain) and ran past ctest's 1200 s under ASan+UBSan on a quiet machine
    # (2026-12-16; the editor tests run 10-15x slower here than plain); plain runs it.
    ctest_filter=(-E '^(cli_lab_quick|ArtistSession[.].*)$')
    ;;
  tsan)
    export CINE_BUILD_DIR=build-tsan
    export CINE_CMAKE_ARGS="-DCINE_SANITIZE=thread $common"
    export CINE_TARGETS="cine_core_tests cine_ui_tests"
    # Not KillDuringWrite.*: they SIGKILL single-threaded writer processes (no thread of ours runs),
    # and forked from a TSan process each takes minutes (the .splat one 313 s); asan runs them.
    # Not ArtistSession.*: it chains what EditorSession, EditorBrush, EditorExport and the autosave
    # tests run here (preview, export and autosave workers) and passed ctest's 1200 s under TSan at
    # load 8 (2026-12-16, the only test of 321 that did not pass); plain and asan run it.
    ctest_filter=(-L '^(core|ui)$' -E '^(KillDuringWrite|ArtistSession)[.]')
    ;;
  *) echo "sanitize: unknown kind '$kind' (expected asan or tsan)" >&2; exit 2 ;;
esac
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:abort_on_error=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
scripts/setup.sh
cd "$CINE_BUILD_DIR"
rm -rf test-tmp
ctest --output-on-failure --parallel "$(nproc)" --timeout 1200 "${ctest_filter[@]}" "$@"
