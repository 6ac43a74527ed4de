// Learner checkpoints: a LearnerState (config, networks, Adam moments, RNG, reward scaler) in the
// envelope of common/policy/policy_file.h (kind "truav.learner"). Loading refuses what that
// unit refuses (a format version newer than policy::kLearnerFormatVersion among it), and
// contents that do not fit (wrong sizes, a network that does not match its config, a config
// field missing that has no default), with a message that starts with the path.
//
// Every older version is read and upgraded in memory. Version 1 lacks what version 2 added:
// training_time_s (read as 0: no time recorded) and the config fields of config format 2, which
// Learner::FromProto fills with their schema defaults (config::UpgradeRunConfig), so a version 1
// checkpoint resumes as the build that wrote it would have resumed it. Saving writes the current
// version. A later version that changes more than adding fields with defaults adds its upgrade
// step to DecodeLearner, by the envelope's format_version (policy::Unwrap).
#pragma once

#include <string>

#include "common/status.h"
#include "learner/learner.h"
#include "truav/config.pb.h"

namespace truav::learner {

// The bytes of a checkpoint holding `learner`, and their inverse; `name` prefixes errors.
std::string EncodeLearner(const Learner& learner);
StatusOr<Learner> DecodeLearner(const std::string& bytes, const std::string& name);

// Writes atomically (temporary file, then rename).
Status SaveLearner(const Learner& learner, const std::string& path);
// When `expected` is given, the stored networks must have its widths and depths.
StatusOr<Learner> LoadLearner(const std::string& path,
                              const config::LearnConfig* expected = nullptr);

}  // namespace truav::learner
