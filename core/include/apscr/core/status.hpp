#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace apscr::core {

/// What went wrong, for the caller to act on; the message says what and where.
enum class ErrorCode {
  Ok,
  InvalidArgument,  ///< the caller passed something out of range or malformed
  NotFound,         ///< a file, key or entity is missing
  Unavailable,      ///< a resource (the link, a device) cannot serve now
  Timeout,          ///< a bounded wait ran out
  Refused,          ///< a command or request was refused by policy (with the reason)
  Internal,         ///< a library we call failed
};

/// Result of an operation that returns nothing. Hot paths return it instead of throwing.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status okStatus() { return {}; }

  [[nodiscard]] bool ok() const { return code_ == ErrorCode::Ok; }
  [[nodiscard]] ErrorCode code() const { return code_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  ErrorCode code_ = ErrorCode::Ok;
  std::string message_;
};

/// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}       // NOLINT(google-explicit-constructor)
  Expected(Status error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }

  [[nodiscard]] T& value() & { return std::get<T>(data_); }
  [[nodiscard]] const T& value() const& { return std::get<T>(data_); }
  [[nodiscard]] T&& value() && { return std::get<T>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  /// The error; an Ok Status when a value is held.
  [[nodiscard]] Status status() const { return ok() ? Status{} : std::get<Status>(data_); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace apscr::core
