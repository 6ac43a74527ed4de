// Files truav programs read at run time (the DDS configuration, the identity script, the plot
// scripts), found relative to the running program: <dir of the program>/../share/truav/<name>.
// A build keeps that layout (build/bin, build/share/truav) and so does an install (bin/,
// share/truav/), so nothing depends on where the sources were.
#pragma once

#include <string>
#include <string_view>

#include "common/status.h"

namespace truav {

// The folder of the running program ("" if /proc/self/exe cannot be read).
std::string ExecutableDir();

// <ExecutableDir()>/../share/truav/<name>, normalised, whether or not it exists.
std::string DataFilePath(std::string_view name);

// DataFilePath(name); NotFound (naming the path looked at) when
// there is no such file.
StatusOr<std::string> DataFile(std::string_view name);

}  // namespace truav
