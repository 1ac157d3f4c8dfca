// ProblemsStatus: a layer's validation problems as one InvalidInput status.
#include "noisevsl/common/problems.h"

namespace noisevsl {

Status ProblemsStatus(const Problems& problems, std::string_view prefix) {
  if (problems.empty()) return Status::Ok();
  std::string text;
  for (const Problem& p : problems) {
    if (!text.empty()) text += '\n';
    text += prefix;
    text += p.key;
    text += ": ";
    text += p.message;
  }
  return Status::InvalidInput(std::move(text));
}

}  // namespace noisevsl
