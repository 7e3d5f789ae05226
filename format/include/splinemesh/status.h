// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// One error type for the whole code base: a Status (code + message) and a
// Result<T> that holds either a value or a non-OK Status. Data errors (anything
// read from a file) are reported through these; programmer errors are asserts.
#ifndef SPLINEMESH_STATUS_H_
#define SPLINEMESH_STATUS_H_

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace splinemesh {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // The caller passed something unusable (bad option, bad mesh).
  kTruncated,           // The stream ended before a declared structure did.
  kCorrupt,             // The stream contradicts itself or the format.
  kLimitExceeded,       // A declared count is absurd for the bytes that remain or a hard cap.
  kUnsupportedVersion,  // Stream version this decoder does not read (bad magic is kCorrupt).
  kUnsupported,         // Valid input using a feature this build does not implement.
  kTrailingData,        // Bytes left over after the last section.
  kIoError,             // File system failure.
  kInternal,            // A bug: an invariant of our own code failed.
};

const char* StatusCodeName(StatusCode code);

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "code name: message", for printing.
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return Status(StatusCode::kInvalidArgument, std::move(m)); }
inline Status Truncated(std::string m) { return Status(StatusCode::kTruncated, std::move(m)); }
inline Status Corrupt(std::string m) { return Status(StatusCode::kCorrupt, std::move(m)); }
inline Status LimitExceeded(std::string m) { return Status(StatusCode::kLimitExceeded, std::move(m)); }
inline Status UnsupportedVersion(std::string m) { return Status(StatusCode::kUnsupportedVersion, std::move(m)); }
inline Status Unsupported(std::string m) { return Status(StatusCode::kUnsupported, std::move(m)); }
inline Status IoError(std::string m) { return Status(StatusCode::kIoError, std::move(m)); }
inline Status Internal(std::string m) { return Status(StatusCode::kInternal, std::move(m)); }

// Holds a T or an error Status. Access the value only when ok().
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design.
  Result(Status status) : v_(std::move(status)) {  // NOLINT
    assert(!std::get<Status>(v_).ok() && "Result built from an OK status");
  }
  bool ok() const { return std::holds_alternative<T>(v_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(v_);
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace splinemesh

#define SPLINEMESH_CONCAT_INNER(a, b) a##b
#define SPLINEMESH_CONCAT(a, b) SPLINEMESH_CONCAT_INNER(a, b)

// Returns the status from the enclosing function if `expr` is not OK.
#define SM_RETURN_IF_ERROR(expr)                   \
  do {                                             \
    ::splinemesh::Status sm_status_ = (expr);      \
    if (!sm_status_.ok()) return sm_status_;       \
  } while (0)

// `SM_ASSIGN_OR_RETURN(auto x, F());` declares x from a Result or returns its error.
#define SM_ASSIGN_OR_RETURN(lhs, expr) \
  SM_ASSIGN_OR_RETURN_IMPL(SPLINEMESH_CONCAT(sm_result_, __LINE__), lhs, expr)
#define SM_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                             \
  if (!tmp.ok()) return tmp.status();            \
  lhs = std::move(tmp).value()

#endif  // SPLINEMESH_STATUS_H_
