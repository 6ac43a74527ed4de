// Table 3's learner (configs/paper.pbtxt) with networks of 16 units and a learning rate of 1e-3:
// small and quick enough for hand cases of one or a few updates.
#pragma once

#include <gtest/gtest.h>

#include "common/config/load.h"
#include "truav/learn.pb.h"

namespace truav::learner {

inline config::LearnConfig SmallPaperLearn() {
  auto c = config::LoadRunConfig("configs/paper.pbtxt", {"learn"});
  EXPECT_TRUE(c.ok()) << c.message();
  config::LearnConfig l = c.ok() ? c.value().learn() : config::LearnConfig();
  l.mutable_policy_net()->set_hidden_width(16);
  l.mutable_value_net()->set_hidden_width(16);
  l.set_learning_rate(1e-3);
  return l;
}

}  // namespace truav::learner
