// rhp::core — results that carry a message. Run-time failures (a file, a packet,
// a script) are returned as Expected<T>; the message says what failed, where,
// and what to do. No exceptions cross a module boundary.
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "rhp/core/assert.h"

namespace rhp {

struct Error {
  std::string message;
};

// Builds an Error; reads well at the return site: `return rhp::fail("...")`.
inline Error fail(std::string message) { return Error{std::move(message)}; }

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value)
      : state_(std::in_place_index<0>, std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(Error error)
      : state_(std::in_place_index<1>, std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    RHP_ASSERT(ok(), "Expected::value() on an error: " + error().message);
    return std::get<0>(state_);
  }
  const T& value() const& {
    RHP_ASSERT(ok(), "Expected::value() on an error: " + error().message);
    return std::get<0>(state_);
  }
  T&& value() && {
    RHP_ASSERT(ok(), "Expected::value() on an error: " + error().message);
    return std::get<0>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    RHP_ASSERT(!ok(), "Expected::error() on a value");
    return std::get<1>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    RHP_ASSERT(!ok_, "Expected<void>::error() on success");
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

using Status = Expected<void>;

}  // namespace rhp
