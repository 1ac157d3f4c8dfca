// Status and Result<T>: how every noisevsl operation that can fail reports it.
//
// A Status is either OK or carries a code and one human-readable message that names
// the offending file, line or key (LevelDB style). Result<T> holds a value or a
// non-OK Status. Nothing in noisevsl prints an error and carries on: callers decide.
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace noisevsl {

// The process exit codes of the CLI (Status::ExitCode and every command).
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kUsage = 2;        // user error: configuration, data file, argument, record
inline constexpr int kIo = 3;           // reading or writing failed (a closed pipe included)
inline constexpr int kExternal = 4;     // a tool or a run failed (SUMO, netconvert, gnuplot)
inline constexpr int kInternal = 70;    // a bug (EX_SOFTWARE)
inline constexpr int kCancelled = 130;  // stopped by SIGINT / SIGTERM (128 + 2)
}  // namespace exit_code

enum class StatusCode : int {
  kOk = 0,
  kInvalidInput = 1,  // user error: bad config, data file, CLI argument, stream record
  kNotFound = 2,      // a named file or item does not exist
  kIoError = 3,       // the OS refused a read or write (disk full, permissions)
  kExternal = 4,      // an external tool (SUMO, netconvert, gnuplot) failed
  kInternal = 5,      // a bug in noisevsl
  kCancelled = 6,     // interrupted by a signal
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status Ok() { return {}; }
  static Status InvalidInput(std::string msg) {
    return {StatusCode::kInvalidInput, std::move(msg)};
  }
  static Status NotFound(std::string msg) { return {StatusCode::kNotFound, std::move(msg)}; }
  static Status IoError(std::string msg) { return {StatusCode::kIoError, std::move(msg)}; }
  static Status External(std::string msg) { return {StatusCode::kExternal, std::move(msg)}; }
  static Status Internal(std::string msg) { return {StatusCode::kInternal, std::move(msg)}; }
  static Status Cancelled(std::string msg) { return {StatusCode::kCancelled, std::move(msg)}; }

  [[nodiscard]] bool ok() const { return code_ == StatusCode::kOk; }
  [[nodiscard]] StatusCode code() const { return code_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  // "invalid input: <message>" etc.; "OK" when ok.
  [[nodiscard]] std::string ToString() const;
  // Exit code convention for the CLI: 0 ok, 2 user error, 3 I/O, 4 external, 70 internal, 130
  // cancelled.
  [[nodiscard]] int ExitCode() const;

  // Returns a copy whose message is prefixed with `context: `.
  [[nodiscard]] Status WithContext(std::string_view context) const;

 private:
  Status(StatusCode code, std::string msg) : code_(code), message_(std::move(msg)) {}
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value of type T or a non-OK Status.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Result(Status status) : data_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    assert(!std::get<Status>(data_).ok() && "Result from an OK status");
  }

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(data_); }
  [[nodiscard]] const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(data_);
  }
  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace noisevsl

// Propagates a non-OK Status from an expression returning Status.
#define NOISEVSL_RETURN_IF_ERROR(expr)                   \
  do {                                                   \
    ::noisevsl::Status noisevsl_status_ = (expr);        \
    if (!noisevsl_status_.ok()) return noisevsl_status_; \
  } while (false)
