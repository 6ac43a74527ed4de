#include "common/config/load.h"
#include <gtest/gtest.h>
TEST(Config, PaperLoads) {
  auto c = truav::config::LoadRunConfig("configs/paper.pbtxt");
  ASSERT_TRUE(c.ok()) << c.message();
}
