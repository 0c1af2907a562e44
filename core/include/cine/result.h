#pragma once
// Errors in user input are values, not exceptions or asserts: a Result<T> holds either a T or an
// Error whose message names the file, the line / byte offset / JSON path, and what was expected.
// Programmer errors (broken invariants) CINE_ASSERT instead (cine/assert.h), on in every build.
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "cine/assert.h"

namespace cine {

struct Error {
  std::string message;  // complete, user-facing: "scene.ply: byte 1234: expected ..., found ..."
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { CINE_ASSERT(ok()); return std::get<0>(v_); }
  const T& value() const& { CINE_ASSERT(ok()); return std::get<0>(v_); }
  T&& value() && { CINE_ASSERT(ok()); return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { CINE_ASSERT(!ok()); return std::get<1>(v_); }
  const std::string& message() const { return error().message; }

 private:
  std::variant<T, Error> v_;
};

// For operations that return nothing but can fail.
struct Ok {};
using Status = Result<Ok>;
inline Status ok_status() { return Ok{}; }

// Builds an error message from parts: fail("file.ply", ": byte ", 12, ": expected float").
template <class... Parts>
Error fail(const Parts&... parts) {
  std::string s;
  auto append = [&s](const auto& p) {
    if constexpr (std::is_convertible_v<decltype(p), std::string_view>) s += std::string_view(p);
    else s += std::to_string(p);
  };
  (append(parts), ...);
  return Error{std::move(s)};
}

}  // namespace cine
