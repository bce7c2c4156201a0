// octaray: error values for caller mistakes and bad input (never exceptions
// across the API, never a crash). Internal invariants use assert.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace octaray {

// What went wrong, in words that name the file, field or argument.
struct Error {
  std::string message;
};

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
