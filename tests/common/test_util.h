// Shared fixtures of the tests that read the paper's configuration (configs/paper.pbtxt, loaded
// once): the whole config, the simulator's parameters and the learner's section; with everything
// of tests/common/test_support.h.
#pragma once

#include <gtest/gtest.h>

#include "common/config/load.h"
#include "common/sim/params.h"
#include "tests/common/test_support.h"

namespace truav::testing {

inline const config::RunConfig& PaperConfig() {
  static const config::RunConfig config = [] {
    auto c = config::LoadRunConfig("configs/paper.pbtxt");
    if (!c.ok()) {
      ADD_FAILURE() << c.message();
      return config::RunConfig();
    }
    return c.value();
  }();
  return config;
}

inline const config::LearnConfig& PaperLearn() { return PaperConfig().learn(); }

inline sim::SimParams PaperParams(const sim::Scenario& scenario = {}) {
  return sim::MakeParams(PaperConfig().sim(), scenario);
}

}  // namespace truav::testing
