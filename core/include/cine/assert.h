#pragma once
// CINE_ASSERT(condition): a check of a programmer's invariant that stays on in every build type
// (the tests build Release, where <cassert>'s assert is compiled out). On failure it prints
// "file:line: CINE_ASSERT failed: condition" to stderr and aborts, so a broken invariant fails
// the test that reaches it. User-input errors are cine::Result values instead (cine/result.h).
#include <cstdio>
#include <cstdlib>

namespace cine::detail {
[[noreturn]] inline void assert_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: CINE_ASSERT failed: %s\n", file, line, condition);
  std::fflush(stderr);
  std::abort();
}
}  // namespace cine::detail

#define CINE_ASSERT(condition) \
  (static_cast<bool>(condition) ? void(0) : ::cine::detail::assert_failed(#condition, __FILE__, __LINE__))
