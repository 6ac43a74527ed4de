#include "learner/checkpoint.h"

#include "common/atomic_file.h"
#include "common/policy/policy_file.h"

namespace truav::learner {

std::string EncodeLearner(const Learner& learner) {
  return policy::WrapPayload(policy::kLearnerKind, learner.ToProto().SerializeAsString());
}

StatusOr<Learner> DecodeLearner(const std::string& bytes, const std::string& name) {
  ASSIGN_OR_RETURN(const std::string payload,
                   policy::UnwrapKind(bytes, policy::kLearnerKind, name));
  learn::LearnerState p;
  if (!p.ParseFromString(payload)) return Status::Corruption("{}: bad learner payload", name);
  StatusOr<Learner> learner = Learner::FromProto(p);
  if (!learner.ok()) return learner.status().WithPrefix(name);
  return learner;
}

Status SaveLearner(const Learner& learner, const std::string& path) {
  return WriteFileAtomically(path, EncodeLearner(learner));
}

StatusOr<Learner> LoadLearner(const std::string& path, const config::LearnConfig* expected) {
  ASSIGN_OR_RETURN(const std::string bytes, policy::ReadFileBytes(path));
  StatusOr<Learner> learner = DecodeLearner(bytes, path);
  if (!learner.ok() || expected == nullptr) return learner;
  const config::LearnConfig& c = learner.value().config();
  auto same = [](const config::Network& a, const config::Network& b) {
    return a.hidden_width() == b.hidden_width() && a.hidden_layers() == b.hidden_layers();
  };
  if (!same(c.policy_net(), expected->policy_net()) ||
      !same(c.value_net(), expected->value_net())) {
    return Status::InvalidArgument(
        "{}: networks (policy {}x{}, value {}x{}) do not match the config's", path,
        c.policy_net().hidden_layers(), c.policy_net().hidden_width(),
        c.value_net().hidden_layers(), c.value_net().hidden_width());
  }
  return learner;
}

}  // namespace truav::learner
