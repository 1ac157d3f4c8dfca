// Paths inside an output folder: the only way noisevsl builds a path it will create,
// write or delete from a name that came from a configuration or a result file.
//
// A relative path `rel` is "inside" `root` when it is non-empty, not absolute, and each
// of its '/'-separated components is a safe name (common/text.h) or a fixed name of the
// program such as "runs" — never "", "." or "..". On disk, no component below `root`
// may be a symbolic link: a link planted in a shared output folder cannot redirect a
// write or a deletion elsewhere (docs/errors.md §8, path containment).
#pragma once

#include <string>
#include <string_view>

#include "noisevsl/common/env.h"
#include "noisevsl/common/status.h"

namespace noisevsl {

// "" if `rel` is inside any root (see above), else what is wrong (names the path).
std::string RelativePathProblem(std::string_view rel);

// root + "/" + rel after RelativePathProblem(rel) is empty; InvalidInput otherwise.
Result<std::string> JoinInside(const std::string& root, std::string_view rel);

// Creates root/rel folder by folder (root itself must exist or be creatable): each
// component below root must be absent (created) or a real folder, never a link
// (IoError naming it).
Status CreateDirsInside(const std::string& root, std::string_view rel);

// Deletes root/rel and everything below it, if it exists. Refuses (IoError) when a
// component above the last one is a symbolic link; a link as the last component is
// removed itself, never followed (Env::RemoveTree does not follow links
// inside the tree).
Status RemoveTreeInside(const std::string& root, std::string_view rel, Env* env);

}  // namespace noisevsl
