// Fuzz target: loading policy files and learner checkpoints (common/policy/policy_file.h,
// learner/checkpoint.h). The first byte chooses how the rest is read:
//   even: as a whole file, envelope and all (what a corrupt or hostile file gives the loader);
//   odd:  as the payload of a well-formed envelope with the right kind, version and checksum,
//         so that the fuzzer reaches the checks of the policy and learner state themselves.
// Checked beyond "no crash, no leak": whatever loads acts finitely, and encodes to bytes that
// load to the same parameters.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/policy/policy_file.h"
#include "learner/checkpoint.h"
#include "truav/checkpoint.pb.h"

namespace truav::learner {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_checkpoint: invariant broken: %s\n", what);
    std::abort();
  }
}

void CheckPolicy(policy::Policy& p) {
  // Acting on an ordinary and an extreme observation gives finite actions (the normaliser clips).
  for (double x : {0.0, 1e6}) {
    std::vector<double> obs(policy::kObsDim, x), act(policy::kActDim);
    p.Mean(obs.data(), 1, act.data());
    for (double a : act) Require(std::isfinite(a), "a loaded policy acts non-finitely");
  }
  StatusOr<policy::Policy> again = policy::DecodePolicy(policy::EncodePolicy(p), "again");
  Require(again.ok(), "a loaded policy, saved, does not load");
  Require(again.value().params() == p.params() && again.value().log_std() == p.log_std(),
          "a loaded policy changes when saved and loaded");
}

}  // namespace
}  // namespace truav::learner

// With TRUAV_FUZZ_SEEDS=<dir> set, writes seed inputs there first: a policy file and a learner
// checkpoint of small networks, whole (first byte 0) and as payloads (first byte 1).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using namespace truav;
  const char* dir = std::getenv("TRUAV_FUZZ_SEEDS");
  if (dir == nullptr) return 0;
  StatusOr<config::RunConfig> c = config::LoadRunConfig("configs/paper.pbtxt", {"sim", "learn"});
  if (!c.ok()) {
    std::fprintf(stderr, "fuzz_checkpoint: %s\n", c.message().c_str());
    std::abort();
  }
  config::LearnConfig l = c.value().learn();
  l.mutable_policy_net()->set_hidden_width(3);
  l.mutable_policy_net()->set_hidden_layers(1);
  l.mutable_value_net()->set_hidden_width(2);
  l.mutable_value_net()->set_hidden_layers(1);
  const learner::Learner learner(l);
  const std::string policy = policy::EncodePolicy(learner.policy());
  const std::string state = learner::EncodeLearner(learner);
  const std::pair<const char*, std::string> seeds[] = {
      {"policy_file", std::string(1, '\0') + policy},
      {"learner_file", std::string(1, '\0') + state},
      {"policy_payload", std::string(1, '\1') + learner.policy().ToProto().SerializeAsString()},
      {"learner_payload", std::string(1, '\1') + learner.ToProto().SerializeAsString()}};
  for (const auto& [name, bytes] : seeds) {
    std::ofstream(std::string(dir) + "/seed_" + name, std::ios::binary) << bytes;
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace truav::learner;
  namespace policy = truav::policy;
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data + 1), size - 1);
  const bool payload_only = (data[0] & 1) != 0;
  const std::string policy_bytes =
      payload_only ? policy::WrapPayload(policy::kPolicyKind, rest) : rest;
  const std::string learner_bytes =
      payload_only ? policy::WrapPayload(policy::kLearnerKind, rest) : rest;
  if (truav::StatusOr<policy::Policy> p = policy::DecodePolicy(policy_bytes, "fuzz"); p.ok()) {
    CheckPolicy(p.value());
  }
  if (truav::StatusOr<Learner> l = DecodeLearner(learner_bytes, "fuzz"); l.ok()) {
    policy::Policy acting = l.value().policy();
    CheckPolicy(acting);
    truav::StatusOr<Learner> again = DecodeLearner(EncodeLearner(l.value()), "again");
    Require(again.ok(), "a loaded learner, saved, does not load");
    Require(again.value().params() == l.value().params(),
            "a loaded learner changes when saved and loaded");
  }
  return 0;
}
