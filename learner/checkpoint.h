// Policy and learner files: a learn::Envelope (kind, format version, payload, FNV-1a checksum)
// around a serialised PolicyState or LearnerState. Loading refuses unreadable, truncated or
// corrupted files, the wrong kind, an unknown version and contents that do not fit (wrong sizes,
// a network that does not match its config), with a message that starts with the path.
#pragma once

#include <string>

#include "common/status.h"
#include "learner/learner.h"
#include "learner/policy.h"

namespace truav::learner {

inline constexpr uint32_t kCheckpointFormatVersion = 1;

inline constexpr char kPolicyKind[] = "truav.policy";
inline constexpr char kLearnerKind[] = "truav.learner";

// A file's bytes: `payload` (a serialised PolicyState or LearnerState) in the envelope of
// `kind` (kPolicyKind or kLearnerKind), with this build's format version and its checksum.
std::string WrapPayload(const std::string& kind, const std::string& payload);
// The bytes of a file holding `policy` / `learner`.
std::string EncodePolicy(const Policy& policy);
std::string EncodeLearner(const Learner& learner);
// Inverse of the above; `name` prefixes error messages.
StatusOr<Policy> DecodePolicy(const std::string& bytes, const std::string& name);
StatusOr<Learner> DecodeLearner(const std::string& bytes, const std::string& name);

// Writes atomically (temporary file, then rename).
Status SavePolicy(const Policy& policy, const std::string& path);
Status SaveLearner(const Learner& learner, const std::string& path);
StatusOr<Policy> LoadPolicy(const std::string& path);
// The policy of a policy file or, failing that, of a learner checkpoint; the error names the
// file and why it was refused as either.
StatusOr<Policy> LoadAnyPolicy(const std::string& path);
// When `expected` is given, the stored networks must have its widths and depths.
StatusOr<Learner> LoadLearner(const std::string& path,
                              const config::LearnConfig* expected = nullptr);

// FNV-1a 64 of the bytes.
uint64_t Fnv1a64(const std::string& bytes);

}  // namespace truav::learner
