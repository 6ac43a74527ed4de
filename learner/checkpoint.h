// Learner checkpoints: a LearnerState (config, networks, Adam moments, RNG, reward scaler) in the
// envelope of common/policy/policy_file.h (kind "truav.learner"). Loading refuses what that
// unit refuses, and contents that do not fit (wrong sizes, a network that does not match its
// config), with a message that starts with the path.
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
