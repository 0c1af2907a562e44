#!/usr/bin/env bash
# Programmer errors fail the tests: cinesplat's own code checks its invariants with CINE_ASSERT
# (cine/assert.h), which stays on in the Release builds that ./test.sh and CI test. <cassert>'s
# assert() is compiled out there (NDEBUG), so a broken invariant behind it would pass every test;
# this check refuses it in core/ gpu/ ui/ app/ and prints each use as file:line.
#   scripts/check_asserts.sh [ROOT]      check the tree at ROOT (default: this repository)
#   scripts/check_asserts.sh --self-test plant an assert() and an #include <cassert> in a scratch
#                                        tree and check that both are caught (and a clean tree passes)
set -euo pipefail

check() {
  local root="$1" status=0
  while IFS= read -r hit; do
    echo "asserts: $hit: use CINE_ASSERT (cine/assert.h), which stays on in Release, not <cassert>"
    status=1
  done < <(cd "$root" && grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.cc' \
               '(^|[^_[:alnum:]])assert[[:space:]]*\(|#[[:space:]]*include[[:space:]]*<(cassert|assert\.h)>' \
               core gpu ui app 2>/dev/null || true)
  return $status
}

self_test() {
  local tmp
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' RETURN
  mkdir -p "$tmp/core/src" "$tmp/app"
  printf 'static_assert(sizeof(int) == 4);\nCINE_ASSERT(n > 0);\n' > "$tmp/core/src/clean.cpp"
  check "$tmp" > /dev/null || { echo "asserts self-test: a clean tree was refused" >&2; return 1; }
  printf '#include <cassert>\n' > "$tmp/app/a.cpp"
  printf 'void f(int n) { assert(n > 0); }\n' > "$tmp/core/src/b.cpp"
  local out
  out="$(check "$tmp" || true)"
  for expected in "app/a.cpp:1" "core/src/b.cpp:1"; do
    [[ "$out" == *"$expected"* ]] || { echo "asserts self-test: $expected was not caught" >&2; return 1; }
  done
  echo "asserts self-test: both planted uses caught, the clean tree passes"
}

if [[ "${1:-}" == "--self-test" ]]; then
  self_test
else
  check "${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
fi
