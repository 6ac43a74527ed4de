// truav-export's header: it computes the policy's throttles (checked on 10,000 recorded
// observations), it compiles alone with no C++ library, no exceptions and no RTTI, and compiled
// into a controller it flies truav's simulator exactly as the policy does under truav-eval.
#include "common/policy/export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/control/controller.h"
#include "common/eval/evaluate.h"
#include "common/policy/policy_controller.h"
#include "common/policy/policy_file.h"
#include "common/sim/params.h"
#include "tests/common/temp_dir.h"
// Generated at build time by truav-export from tests/data/policy.bin.
#include "tests/common/test_util.h"
#include "truav_test_policy.h"

namespace truav::policy {
namespace {

using ::truav::testing::PaperConfig;

// A policy with weights of every sign and size and a normaliser that centres, scales and clips,
// so that every part of the exported computation matters.
Policy VariedPolicy(int width) {
  const MlpShape shape = MlpShape::Make(kObsDim, width, 2, kActDim);
  random::Rng rng(11);
  std::vector<double> p(static_cast<size_t>(shape.num_params()));
  rng.FillNormal(p.data(), shape.num_params());
  std::vector<float> params(p.size());
  for (size_t i = 0; i < p.size(); ++i) params[i] = static_cast<float>(0.4 * p[i]);
  ObsNormalizer norm(kObsDim, true, 3.0);
  Eigen::VectorXd mean(kObsDim), var(kObsDim);
  for (int i = 0; i < kObsDim; ++i) {
    mean[i] = 0.1 * (i - 5);
    var[i] = 0.2 + 0.3 * i;
  }
  mean[1] = 5.0;  // altitude
  norm.Set(1000, mean, var);
  return Policy(shape, std::move(params), std::vector<float>(kActDim, -0.5f), norm, 7);
}

// n observations as the policy meets them: the environment driven by the policy's means.
std::vector<double> RecordObservations(Policy& policy, int n) {
  const config::RunConfig c = PaperConfig();
  const int envs = 50;
  sim::BatchEnv env(sim::MakeParams(c.sim()), {.num_envs = envs, .seed = 3});
  std::vector<double> obs, actions(static_cast<size_t>(envs) * kActDim);
  sim::StepResult r;
  while (static_cast<int>(obs.size()) < n * kObsDim) {
    obs.insert(obs.end(), env.observations(), env.observations() + envs * kObsDim);
    policy.Mean(env.observations(), envs, actions.data());
    env.Step(actions.data(), &r);
  }
  obs.resize(static_cast<size_t>(n) * kObsDim);
  return obs;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// 'path', for a shell command (appended piecewise: GCC 12 warns falsely, -Wrestrict, on
// "'" + std::string).
std::string Q(const std::string& path) {
  std::string q(1, '\'');
  q.append(path);
  q.push_back('\'');
  return q;
}

// Runs a shell command; its exit status, with its output kept in `log`.
int Shell(const std::string& command, const std::string& log) {
  return std::system((command + " > " + Q(log) + " 2>&1").c_str());
}

TEST(Export, StrictlyCompiledHeaderGivesThePolicysThrottlesOn10000Observations) {
  Policy policy = VariedPolicy(64);
  StatusOr<std::string> header =
      ExportHeader(policy, {.name_space = "varied", .source = "test", .max_thrust_n = 0});
  ASSERT_TRUE(header.ok()) << header.message();
  const truav::testing::TempDir tmp("export");
  std::ofstream(tmp / "varied.h") << header.value();
  // The header alone: no standard header of C or C++ at all, freestanding.
  std::ofstream(tmp / "alone.cc")
      << "#include \"varied.h\"\n"
         "static_assert(varied::kObsDim == 12 && varied::kMotors == 4);\n";
  const std::string strict = std::string(TRUAV_C_COMPILER) +
                             " -x c++ -std=c++17 -fno-exceptions -fno-rtti -nostdinc++"
                             " -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror";
  ASSERT_EQ(Shell(strict + " -ffreestanding -nostdinc -fsyntax-only " + Q(tmp / "alone.cc"),
                  tmp / "alone.log"),
            0)
      << ReadText(tmp / "alone.log");
  // A driver linked by the C compiler driver, so without the C++ library: floats in, floats out.
  std::ofstream(tmp / "driver.cc")
      << "#include <stdio.h>\n#include \"varied.h\"\n"
         "int main(int argc, char** argv) {\n"
         "  if (argc != 3) return 2;\n"
         "  FILE* in = fopen(argv[1], \"rb\");\n"
         "  FILE* out = fopen(argv[2], \"wb\");\n"
         "  if (in == nullptr || out == nullptr) return 2;\n"
         "  float obs[12], throttle[4];\n"
         "  while (fread(obs, sizeof obs, 1, in) == 1) {\n"
         "    varied::Throttles(obs, throttle);\n"
         "    if (fwrite(throttle, sizeof throttle, 1, out) != 1) return 3;\n"
         "  }\n"
         "  return fclose(in) != 0 || fclose(out) != 0;\n"
         "}\n";
  ASSERT_EQ(Shell(strict + " -O2 " + Q(tmp / "driver.cc") + " -o " + Q(tmp / "driver"),
                  tmp / "build.log"),
            0)
      << ReadText(tmp / "build.log");

  const int n = 10000;
  const std::vector<double> obs = RecordObservations(policy, n);
  std::vector<float> obs_f(obs.begin(), obs.end());
  {
    std::ofstream f(tmp / "obs.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(obs_f.data()),
            static_cast<std::streamsize>(obs_f.size() * sizeof(float)));
  }
  ASSERT_EQ(Shell(Q(tmp / "driver") + " " + Q(tmp / "obs.bin") + " " + Q(tmp / "throttle.bin"),
                  tmp / "run.log"),
            0)
      << ReadText(tmp / "run.log");
  std::vector<float> throttle(static_cast<size_t>(n) * kActDim);
  std::ifstream f(tmp / "throttle.bin", std::ios::binary);
  f.read(reinterpret_cast<char*>(throttle.data()),
         static_cast<std::streamsize>(throttle.size() * sizeof(float)));
  ASSERT_EQ(f.gcount(), static_cast<std::streamsize>(throttle.size() * sizeof(float)));
  std::vector<double> mean(static_cast<size_t>(n) * kActDim);
  policy.Mean(obs.data(), n, mean.data());
  double worst = 0;
  int saturated = 0;
  for (size_t k = 0; k < mean.size(); ++k) {
    const double u = (mean[k] + 1) / 2;  // the environment's throttle for the action
    worst = std::max(worst, std::abs(u - throttle[k]));
    saturated += (u == 0.0 || u == 1.0);
  }
  EXPECT_LT(worst, 1e-5);
  // The recorded observations exercise the clipping of the actions, not only the linear range.
  EXPECT_GT(saturated, 0);
  EXPECT_LT(saturated, static_cast<int>(mean.size()));
}

TEST(Export, ANamespaceThatIsNotAnIdentifierIsRefused) {
  for (const char* bad : {"", "9lives", "a-b", "a b", "a::b"}) {
    StatusOr<std::string> h =
        ExportHeader(VariedPolicy(4), {.name_space = bad, .source = "", .max_thrust_n = 0});
    ASSERT_FALSE(h.ok()) << bad;
    EXPECT_NE(h.message().find("--namespace"), std::string::npos) << h.message();
  }
  EXPECT_TRUE(
      ExportHeader(VariedPolicy(4), {.name_space = "_p2", .source = "", .max_thrust_n = 0}).ok());
}

// The exported header, compiled into this test, as a controller of the batched environment.
class ExportedController final : public control::Controller {
 public:
  std::string name() const override { return "exported"; }
  void Reset(int) override {}
  void Act(const sim::BatchEnv& env, double* actions) override {
    for (int i = 0; i < env.num_envs(); ++i) {
      float obs[truav_test_policy::kObsDim], throttle[truav_test_policy::kMotors];
      for (int k = 0; k < kObsDim; ++k)
        obs[k] = static_cast<float>(env.observations()[static_cast<size_t>(i) * kObsDim + k]);
      truav_test_policy::Throttles(obs, throttle);
      for (int m = 0; m < kActDim; ++m)
        actions[static_cast<size_t>(i) * kActDim + m] = 2.0 * throttle[m] - 1.0;
    }
  }
};

TEST(Export, TheExportedControllerFliesLikeThePolicyItCameFrom) {
  StatusOr<Policy> policy = LoadAnyPolicy(TRUAV_TEST_POLICY);
  ASSERT_TRUE(policy.ok()) << policy.message();
  const sim::SimParams params = sim::MakeParams(PaperConfig().sim());
  eval::EvalOptions o;
  o.episodes = 1000;
  o.seed = 0;  // truav-eval's default test starts
  PolicyController original(policy.value(), "policy");
  ExportedController exported;
  const std::vector<eval::EpisodeRecord> a = eval::RunEpisodes(params, original, o, nullptr);
  const std::vector<eval::EpisodeRecord> b = eval::RunEpisodes(params, exported, o, nullptr);
  ASSERT_EQ(a.size(), 1000u);
  ASSERT_EQ(b.size(), 1000u);
  int successes = 0, same = 0;
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    successes += a[i].success;
    same += a[i].success == b[i].success && a[i].length_steps == b[i].length_steps;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(a[i].final_euler_rad[k] - b[i].final_euler_rad[k]));
  }
  std::printf(
      "policy: %d of 1000 successes; exported: same outcome and length in %d; largest "
      "final-angle difference %.3g rad\n",
      successes, same, worst);
  EXPECT_GT(successes, 500) << "the committed policy is a trained one";
  EXPECT_EQ(same, 1000);
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace truav::policy
