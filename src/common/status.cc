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
      return 0;
    case StatusCode::kInvalidInput:
    case StatusCode::kNotFound:
      return 2;
    case StatusCode::kIoError:
      return 3;
    case StatusCode::kExternal:
      return 4;
    case StatusCode::kCancelled:
      return 130;
    case StatusCode::kInternal:
      break;
  }
  return 70;
}

Status Status::WithContext(std::string_view context) const {
  if (ok()) return *this;
  return {code_, std::string(context) + ": " + message_};
}

}  // namespace noisevsl
