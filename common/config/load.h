// Loading and validating truav's Protobuf text-format configuration files.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::config {

// Reads a RunConfig from a text-format file, following its `base` chain (paths relative to the
// file that names them), and validates it. On failure the message names the file, the line and
// column where known, and the field, e.g.
//   "configs/x.pbtxt:12:5: sim.airframe.mass_kg: must be > 0 (got -1)".
// Refused: unreadable files, syntax errors, unknown fields, wrong types, unknown enum values,
// base cycles, missing fields (nothing is defaulted silently) and physically impossible values.
// `required` names the top-level sections the calling program needs ("sim", "learn", ...); a
// section that is present is checked whole, one that is absent and not required is left out.
StatusOr<RunConfig> LoadRunConfig(const std::string& path,
                                  const std::vector<std::string>& required = {"sim"});

// Parses a RunConfig from text, as LoadRunConfig does for one file; `name` is used in messages.
// A `base` field is refused here (there is no directory to resolve it against).
StatusOr<RunConfig> ParseRunConfig(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& required = {"sim"});

// Checks a config built in code as the loader checks a file: required sections present, every
// field of a present section given, finite and physically possible. `where` prefixes messages.
Status ValidateRunConfig(const RunConfig& config, const std::vector<std::string>& required,
                         const std::string& where);

// The whole config as text format, e.g. to store next to a run's results.
std::string ToText(const RunConfig& config);

}  // namespace truav::config
