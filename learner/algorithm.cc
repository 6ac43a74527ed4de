#include "learner/algorithm.h"

namespace truav::learner {
namespace {

// The loss of `kind` with the config's coefficients (the loss ignores what its kind does not use).
LossOptions LossOf(LossKind kind, const config::LearnConfig& c) {
  LossOptions o;
  o.kind = kind;
  o.clip_range = c.clip_range();
  o.value_clip_range = c.value_clip_range();
  o.entropy_coef = c.entropy_coef();
  o.value_coef = c.value_coef();
  return o;
}

class Ppo final : public Algorithm {
 public:
  explicit Ppo(const config::LearnConfig& c) : config_(c) {}
  std::string_view name() const override { return "PPO"; }
  UpdatePlan Plan() const override { return {config_.epochs(), config_.num_minibatches(), true}; }
  LossOptions Loss() const override { return LossOf(LossKind::kPpo, config_); }

 private:
  config::LearnConfig config_;
};

class A2c final : public Algorithm {
 public:
  explicit A2c(const config::LearnConfig& c) : config_(c) {}
  std::string_view name() const override { return "A2C"; }
  UpdatePlan Plan() const override { return {1, 1, false}; }
  LossOptions Loss() const override { return LossOf(LossKind::kA2c, config_); }

 private:
  config::LearnConfig config_;
};

}  // namespace

std::shared_ptr<const Algorithm> MakeAlgorithm(const config::LearnConfig& config) {
  if (config.algorithm() == config::ALGORITHM_A2C) return std::make_shared<A2c>(config);
  return std::make_shared<Ppo>(config);
}

}  // namespace truav::learner
