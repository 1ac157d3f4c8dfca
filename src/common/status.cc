#include "noisevsl/common/status.h"

namespace noisevsl {

std::string Status::ToString() const {
  const char* prefix = "OK";
  switch (code_) {
    case StatusCode::kOk:
      return "OK";
    case StatusCode::kInvalidInput:
      prefix = "invalid input";
      break;
    case StatusCode::kNotFound:
      prefix = "not found";
      break;
    case StatusCode::kIoError:
      prefix = "I/O error";
      break;
    case StatusCode::kExternal:
      prefix = "external tool failed";
      break;
    case StatusCode::kInternal:
      prefix = "internal error";
      break;
    case StatusCode::kCancelled:
      prefix = "cancelled";
      break;
  }
  return std::string(prefix) + ": " + message_;
}

int Status::ExitCode() const {
  switch (code_) {
    case StatusCode::kOk:
      return exit_code::kOk;
    case StatusCode::kInvalidInput:
    case StatusCode::kNotFound:
      return exit_code::kUsage;
    case StatusCode::kIoError:
      return exit_code::kIo;
    case StatusCode::kExternal:
      return exit_code::kExternal;
    case StatusCode::kCancelled:
      return exit_code::kCancelled;
    case StatusCode::kInternal:
      break;
  }
  return exit_code::kInternal;
}

Status Status::WithContext(std::string_view context) const {
  if (ok()) return *this;
  return {code_, std::string(context) + ": " + message_};
}

}  // namespace noisevsl
