// Loading and validating truav's Protobuf text-format configuration files.
//
// Versions and defaults (the rule is stated in common/proto/truav/config.proto's header): a file
// may declare `format_version: N`, the version of the config schema it was written for; a file
// without one is version 1. The loader reads every version from 1 to kConfigFormatVersion and
// upgrades an older one in memory: each missing field whose schema declares a default
// (default_value) gets it, and the config returned is of this build's version (format_version
// set, ToText writes it). A newer version is refused, naming both versions. A missing field
// without a default is refused. A file that sets a field added in version N (since_version) must
// declare format_version >= N.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::config {

// The config format version this build reads (1 to this) and writes. Version 2 added
// RunConfig.format_version itself and learn.final_learning_rate_fraction; version 3 the control
// section (control.proto), the hard starts and the start curriculum (learn.hard_start_*,
// learn.start_curriculum_*) and the KL-adaptive learning rate (learn.desired_kl,
// learning_rate_min, learning_rate_max); version 4 the share of nominal episodes
// (sim.disturbances.nominal_episode_fraction).
inline constexpr uint32_t kConfigFormatVersion = 4;

// Reads a RunConfig from a text-format file, following its `base` chain (paths relative to the
// file that names them), and validates it. On failure the message names the file, the line and
// column where known, and the field, e.g.
//   "configs/x.pbtxt:12:5: sim.airframe.mass_kg: must be in [0.001, 10000] (got -1)".
// Refused: unreadable files, syntax errors, unknown fields, wrong types, unknown enum values,
// base cycles, a format version newer than kConfigFormatVersion (in any file of the chain),
// missing fields that have no default in the schema (nothing is defaulted silently) and
// physically impossible values: outside the field's range in the schema ((range),
// common/config/ranges.h) or against a rule across fields (common/config/rules.h). A broken
// schema range or a rule naming no field of the config is an Internal error, on every load. The
// defaults are filled after the chain is merged, so a field that any file of the chain gives
// keeps that value.
// `required` names the top-level sections the calling program needs ("sim", "learn", ...); a
// section that is present is checked whole, one that is absent and not required is left out.
StatusOr<RunConfig> LoadRunConfig(const std::string& path,
                                  const std::vector<std::string>& required = {"sim"});

// Parses a RunConfig from text, as LoadRunConfig does for one file; `name` is used in messages.
// A `base` field is refused here (there is no directory to resolve it against).
StatusOr<RunConfig> ParseRunConfig(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& required = {"sim"});

// Checks a config built in code as the loader checks a file: required sections present, every
// field of a present section given (defaults are not filled here: a field missing is refused,
// whether or not it has a default), finite and physically possible. `where` prefixes messages.
Status ValidateRunConfig(const RunConfig& config, const std::vector<std::string>& required,
                         const std::string& where);

// A config that was not read from text (the one a learner checkpoint stores, say), of any
// version up to kConfigFormatVersion, brought to this build's format as the loader brings a
// file: refuses a newer format_version, fills every missing field that has a default in the
// sections present, sets format_version and validates as ValidateRunConfig does.
StatusOr<RunConfig> UpgradeRunConfig(RunConfig config, const std::vector<std::string>& required,
                                     const std::string& where);

// The control section of `config` with every field it leaves out at its schema default (all of
// them when the section is left out), validated; an error naming `where` and the field.
StatusOr<ControlConfig> ControlSection(const RunConfig& config, const std::string& where);

// The whole config as text format, e.g. to store next to a run's results; its first line is
// `format_version: <kConfigFormatVersion>` (a config in memory is of this build's version).
std::string ToText(const RunConfig& config);

}  // namespace truav::config
