// truav-config run as a program: the values it prints are the loader's (base chains resolved),
// and an unknown or unset field or a refused config is an error naming it, with nothing printed.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "common/config/load.h"
#include "tests/common/test_support.h"

namespace truav {
namespace {

const std::string kSource = TRUAV_TEST_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) { return testing::ReadText(path); }

// Runs truav-config with `args` (already shell-quoted where needed).
Result RunTool(const std::string& args) {
  testing::TempDir tmp("config_tool_io");
  const std::string out = tmp / "out", err = tmp / "err";
  const std::string cmd =
      std::string("'") + TRUAV_CONFIG_BIN + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

config::RunConfig Load(const std::string& path) {
  StatusOr<config::RunConfig> c = config::LoadRunConfig(path, {});
  EXPECT_TRUE(c.ok()) << c.message();
  return c.value();
}

TEST(ConfigToolTest, PrintsTheLoadersValuesOnePerLineInOrder) {
  const std::string path = kSource + "/configs/compare/proposed.pbtxt";
  const config::RunConfig c = Load(path);
  const Result r = RunTool(
      "--get learn.seed --get dist.max_iterations --get sim.airframe.mass_kg "
      "--get learn.algorithm --get learn.anneal_learning_rate "
      "--get dist.keep_policy_every_iterations --get learn.learning_rate '" +
      path + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::istringstream lines(r.out);
  std::string seed, iters, mass, algorithm, anneal, keep, lr, extra;
  ASSERT_TRUE(std::getline(lines, seed) && std::getline(lines, iters) &&
              std::getline(lines, mass) && std::getline(lines, algorithm) &&
              std::getline(lines, anneal) && std::getline(lines, keep) && std::getline(lines, lr))
      << r.out;
  EXPECT_FALSE(std::getline(lines, extra)) << "more lines than --get options: " << r.out;
  EXPECT_EQ(seed, std::to_string(c.learn().seed()));
  // compare/proposed.pbtxt sets neither: they come from its base chain (compare/common.pbtxt).
  EXPECT_EQ(iters, "750");
  EXPECT_EQ(iters, std::to_string(c.dist().max_iterations()));
  EXPECT_EQ(keep, std::to_string(c.dist().keep_policy_every_iterations()));
  // Doubles read back exactly.
  EXPECT_EQ(std::strtod(mass.c_str(), nullptr), c.sim().airframe().mass_kg());
  EXPECT_EQ(std::strtod(lr.c_str(), nullptr), c.learn().learning_rate());
  EXPECT_EQ(algorithm, config::Algorithm_Name(c.learn().algorithm()));
  EXPECT_EQ(anneal, c.learn().anneal_learning_rate() ? "true" : "false");
}

TEST(ConfigToolTest, FollowsTheBaseChainChildWins) {
  testing::TempDir dir("config_tool");
  const std::string child = dir / "child.pbtxt";
  std::ofstream(child) << "base: \"" << kSource << "/configs/default.pbtxt\"\n"
                       << "learn { seed: 4242 }\ndist { max_iterations: 33 }\n";
  const Result r =
      RunTool("--get learn.seed --get dist.max_iterations --get learn.num_envs '" + child + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const config::RunConfig base = Load(kSource + "/configs/default.pbtxt");
  EXPECT_EQ(r.out, "4242\n33\n" + std::to_string(base.learn().num_envs()) + "\n");
}

TEST(ConfigToolTest, MessageFieldPrintsItsTextFormatOnOneLine) {
  const std::string path = kSource + "/configs/default.pbtxt";
  const Result r = RunTool("--get learn.policy_net '" + path + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  config::Network parsed;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(r.out, &parsed)) << r.out;
  EXPECT_EQ(parsed.SerializeAsString(), Load(path).learn().policy_net().SerializeAsString());
}

TEST(ConfigToolTest, UnknownFieldIsAnErrorNamingItAndTheFile) {
  const std::string path = kSource + "/configs/default.pbtxt";
  const Result r = RunTool("--get learn.seed --get learn.sed '" + path + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "") << "a partial answer was printed";
  EXPECT_NE(r.err.find(path + ": learn.sed: no such field 'sed' in learn"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << "the valid names are listed: " << r.err;

  const Result top = RunTool("--get lern.seed '" + path + "'");
  EXPECT_EQ(top.code, 1);
  EXPECT_NE(top.err.find("no such field 'lern' in the config"), std::string::npos) << top.err;

  const Result below = RunTool("--get learn.seed.x '" + path + "'");
  EXPECT_EQ(below.code, 1);
  EXPECT_NE(below.err.find("learn.seed is a value, not a section"), std::string::npos) << below.err;

  const Result base = RunTool("--get base '" + path + "'");
  EXPECT_EQ(base.code, 1);
  EXPECT_NE(base.err.find("no such field 'base'"), std::string::npos) << base.err;
}

TEST(ConfigToolTest, UnsetSectionIsAnErrorNotADefault) {
  // paper.pbtxt leaves sim.disturbances out (documented as: every disturbance off).
  const std::string path = kSource + "/configs/paper.pbtxt";
  ASSERT_FALSE(Load(path).sim().has_disturbances());
  const Result r = RunTool("--get sim.disturbances.turbulence.wind_speed_at_6m_m_s '" + path + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("not set: sim.disturbances is absent"), std::string::npos) << r.err;
}

TEST(ConfigToolTest, RefusedConfigIsAnErrorNamingTheFileAndField) {
  testing::TempDir dir("config_tool_bad");
  const std::string bad = dir / "bad.pbtxt";
  std::ofstream(bad) << "base: \"" << kSource << "/configs/default.pbtxt\"\n"
                     << "sim { airframe { mass_kg: -1 } }\n";
  const Result r = RunTool("--get learn.seed '" + bad + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(bad + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sim.airframe.mass_kg: must be in [0.001, 10000] (got -1)"),
            std::string::npos)
      << r.err;

  const Result missing = RunTool("--get learn.seed '" + dir / "absent.pbtxt" + "'");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find(dir / "absent.pbtxt"), std::string::npos) << missing.err;

  const Result no_get = RunTool("'" + bad + "'");
  EXPECT_NE(no_get.code, 0);
  EXPECT_NE(no_get.err.find("--get"), std::string::npos) << no_get.err;
}

}  // namespace
}  // namespace truav
