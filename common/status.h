// Errors as values at every boundary (config files, checkpoints, messages off the network).
//
// A Status is ok or carries a code and a message that says what went wrong and where (file,
// line, field, ...). Callers decide by code(), never by parsing the message. Both Status and
// StatusOr are [[nodiscard]]: an error cannot be dropped by accident. Messages are fmt format
// strings, checked at compile time:
//
//   return Status::InvalidArgument("{}: learn.gamma must be in (0, 1] (got {})", path, gamma);
//   RETURN_IF_ERROR(WriteFileAtomically(path, text));
//   ASSIGN_OR_RETURN(Policy policy, LoadPolicy(path));
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace truav {

enum class StatusCode {
  kOk = 0,
  // The input (a config, a flag, a value, a message) breaks a rule; fix the input.
  kInvalidArgument,
  // A file, a peer or a topic that was asked for does not exist.
  kNotFound,
  // Stored or received bytes are damaged: truncated, bad checksum, unparsable, wrong kind.
  kCorruption,
  // A resource is not there now (a DDS participant, a network, a writable disk); may pass.
  kUnavailable,
  // A bug or a broken invariant inside truav.
  kInternal,
};

// "invalid argument", "not found", ...
std::string_view StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  // Ok.
  Status() = default;
  static Status Ok() { return Status(); }

  template <class... Args>
  static Status InvalidArgument(fmt::format_string<Args...> f, Args&&... args) {
    return Status(StatusCode::kInvalidArgument, fmt::format(f, std::forward<Args>(args)...));
  }
  template <class... Args>
  static Status NotFound(fmt::format_string<Args...> f, Args&&... args) {
    return Status(StatusCode::kNotFound, fmt::format(f, std::forward<Args>(args)...));
  }
  template <class... Args>
  static Status Corruption(fmt::format_string<Args...> f, Args&&... args) {
    return Status(StatusCode::kCorruption, fmt::format(f, std::forward<Args>(args)...));
  }
  template <class... Args>
  static Status Unavailable(fmt::format_string<Args...> f, Args&&... args) {
    return Status(StatusCode::kUnavailable, fmt::format(f, std::forward<Args>(args)...));
  }
  template <class... Args>
  static Status Internal(fmt::format_string<Args...> f, Args&&... args) {
    return Status(StatusCode::kInternal, fmt::format(f, std::forward<Args>(args)...));
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  // The error message; empty when ok().
  const std::string& message() const { return message_; }
  // The same error with "prefix: " before its message (ok stays ok).
  Status WithPrefix(std::string_view prefix) const {
    return ok() ? *this : Status(code_, fmt::format("{}: {}", prefix, message_));
  }
  // "ok", or "<code name>: <message>".
  std::string ToString() const;

 private:
  Status(StatusCode code, std::string m) : code_(code), message_(std::move(m)) {}
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the error that prevented it. value() must only be called when ok().
template <class T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  // `error` must not be ok (an ok Status here becomes an internal error).
  StatusOr(Status error)  // NOLINT: implicit by design
      : v_(error.ok() ? Status::Internal("StatusOr built from an ok Status") : std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(v_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(v_); }
  StatusCode code() const { return ok() ? StatusCode::kOk : std::get<Status>(v_).code(); }
  const std::string& message() const {
    static const std::string kEmpty;
    return ok() ? kEmpty : std::get<Status>(v_).message();
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }

 private:
  std::variant<T, Status> v_;
};

namespace status_internal {
inline const Status& AsStatus(const Status& s) { return s; }
template <class T>
Status AsStatus(const StatusOr<T>& s) {
  return s.status();
}
}  // namespace status_internal

}  // namespace truav

#define TRUAV_STATUS_CONCAT_INNER(a, b) a##b
#define TRUAV_STATUS_CONCAT(a, b) TRUAV_STATUS_CONCAT_INNER(a, b)

// Returns the error of `expr` (a Status or a StatusOr) from the enclosing function, if any.
#define RETURN_IF_ERROR(expr)                                   \
  do {                                                          \
    if (auto&& truav_status_ = (expr); !truav_status_.ok()) {   \
      return ::truav::status_internal::AsStatus(truav_status_); \
    }                                                           \
  } while (false)

// `lhs = value of expr` (a StatusOr), or returns its error from the enclosing function. `lhs`
// may declare a variable: ASSIGN_OR_RETURN(const Policy p, LoadPolicy(path)).
#define ASSIGN_OR_RETURN(lhs, expr) \
  TRUAV_ASSIGN_OR_RETURN_IMPL(TRUAV_STATUS_CONCAT(truav_statusor_, __LINE__), lhs, expr)
#define TRUAV_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                \
  if (!tmp.ok()) return tmp.status();               \
  lhs = std::move(tmp).value()
