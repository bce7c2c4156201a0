// octaray: error values for caller mistakes and bad input (never exceptions
// across the API, never a crash). Internal invariants use assert.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace octaray {

// What went wrong, in words that name the file, field or argument.
struct Error {
  std::string message;
};

// `text` fit to quote in a message (a scene name, a key from a file): each
// control byte (NUL, newline, a terminal escape) and DEL as \xNN, so a
// message is never cut short at a NUL nor drawn by a terminal as commands.
inline std::string printable(std::string_view text) {
  static constexpr char k_hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    auto b = static_cast<unsigned char>(c);
    if (b >= 0x20 && b != 0x7f) {
      out.push_back(c);
    } else {
      out += {'\\', 'x', k_hex[b >> 4], k_hex[b & 15]};
    }
  }
  return out;
}

// A value or an Error. Test with `if (!r)`, read with `*r` / `r->`, and the
// error with `r.error()`. Thread-safety: a plain value.
template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  explicit operator bool() const { return state_.index() == 0; }
  bool ok() const { return state_.index() == 0; }
  T& operator*() { return std::get<0>(state_); }
  const T& operator*() const { return std::get<0>(state_); }
  T* operator->() { return &std::get<0>(state_); }
  const T* operator->() const { return &std::get<0>(state_); }
  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// Success or an Error, for operations with no value.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error.message)), failed_(true) {}
  explicit operator bool() const { return !failed_; }
  bool ok() const { return !failed_; }
  Error error() const { return {error_}; }

 private:
  std::string error_;
  bool failed_ = false;
};

}  // namespace octaray
