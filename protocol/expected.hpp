// A value or the reason there is none: the return type of operations that fail on bad input
// (decoding, verification) where an exception would be the wrong tool (LCM handlers, hot paths).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace aerie {

struct Error {
  std::string message;
};

template <class T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // @throws std::logic_error when there is no value.
  const T& value() const& {
    if (!ok()) throw std::logic_error("Expected::value() on an error: " + error().message);
    return std::get<0>(v_);
  }
  T&& value() && {
    if (!ok()) throw std::logic_error("Expected::value() on an error: " + error().message);
    return std::get<0>(std::move(v_));
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  // @pre !ok()
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace aerie
