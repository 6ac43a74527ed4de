// Shared fixtures for the simulator tests: the paper's configuration, loaded once.
#pragma once

#include <gtest/gtest.h>

#include "common/config/load.h"
#include "common/sim/params.h"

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

inline sim::SimParams PaperParams(const sim::Scenario& scenario = {}) {
  return sim::MakeParams(PaperConfig().sim(), scenario);
}

}  // namespace truav::testing
