// Writing a file so that a crash, a full disk or a power loss leaves either the old file or the
// new one, never a torn one: write a temporary file beside it, fsync it, rename it over the
// target, fsync the directory.
#pragma once

#include <string>

#include "common/status.h"

namespace truav {

// Replaces `path` with `bytes`. On error the target is unchanged and the temporary file removed;
// the message names the path and the failing step.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace truav
