// Errors at the user-input boundary (URDF, YAML, CLI flags, DDS requests) are
// returned as a Status whose message names the file or field, the value and
// what was expected. Nothing in the library throws past its public API.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace vertebra {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,   // a user-supplied value is malformed or out of range
  kNotFound,          // a named file, robot, link or joint does not exist
  kFailedPrecondition,// input is well-formed but inconsistent (e.g. not a tree)
  kInternal,          // a bug: an invariant did not hold
  kUnavailable,       // a needed peer (e.g. a DDS service server) is not reachable
  kDeadlineExceeded,  // the operation did not complete within its timeout
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // Returns a copy whose message is prefixed with `context: `.
  Status WithContext(const std::string& context) const {
    if (ok()) return *this;
    return Status(code_, context + ": " + message_);
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status FailedPrecondition(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status DeadlineExceeded(std::string m) { return {StatusCode::kDeadlineExceeded, std::move(m)}; }

// A value or the Status that explains why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}             // NOLINT(implicit)
  Result(Status status) : status_(std::move(status)) {}     // NOLINT(implicit)

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

#define VERTEBRA_RETURN_IF_ERROR(expr)              \
  do {                                              \
    ::vertebra::Status _vertebra_status = (expr);   \
    if (!_vertebra_status.ok()) return _vertebra_status; \
  } while (0)

}  // namespace vertebra
