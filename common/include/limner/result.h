// Errors as values: a stable error code plus a message, and a small Result<T>.
// Shared by format/, baker/ and runtime/. No exceptions cross these boundaries.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace limner {

// Stable numeric values: they are part of the C API and of tool exit codes. Append only.
enum class Errc : int32_t {
  ok = 0,
  io_error = 1,             // file missing, unreadable, unwritable
  not_a_pack = 2,           // identifier bytes do not match
  truncated = 3,            // file shorter than a header or section claims
  corrupt = 4,              // structurally invalid (bounds, overlaps, alignment, counts, shapes)
  checksum_mismatch = 5,    // xxHash64 of header, table or a section differs
  unsupported_version = 6,  // newer major version
  unsupported_feature = 7,  // a required feature bit this reader does not know
  out_of_memory = 8,
  invalid_argument = 9,  // a caller passed something unusable (bad option, bad shape)
  not_found = 10,        // a requested section, object or label does not exist
  bad_input = 11,        // an input file (volume, image, recipe) is unusable; message says why
  gl_error = 12,         // GL/EGL context or shader failure (runtime)
  cancelled = 13,        // interrupted (Ctrl-C)
};

const char* errc_name(Errc e) noexcept;

struct Error {
  Errc code = Errc::ok;
  std::string message;
};

inline Error make_error(Errc code, std::string message) { return Error{code, std::move(message)}; }

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}
  Result(Error error) : v_(std::in_place_index<1>, std::move(error)) {}

  bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &std::get<0>(v_); }
  const T* operator->() const { return &std::get<0>(v_); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const& { return std::get<1>(v_); }
  Error&& error() && { return std::get<1>(std::move(v_)); }

 private:
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : err_(std::move(error)) {}
  bool ok() const noexcept { return err_.code == Errc::ok; }
  explicit operator bool() const noexcept { return ok(); }
  const Error& error() const& { return err_; }
  Error&& error() && { return std::move(err_); }

 private:
  Error err_{};
};

using Status = Result<void>;

}  // namespace limner
