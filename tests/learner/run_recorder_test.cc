// The run recorder: the files of a run, valid when a statistic is not finite, and closed on every
// path out (no descriptor left open when opening fails half-way).
#include "learner/run_recorder.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "tests/common/test_support.h"

namespace truav::learner {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

int OpenDescriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

CheckRecord Check(int64_t iteration, double success, bool gave_up, double speed) {
  CheckRecord c;
  c.iteration = iteration;
  c.env_steps = iteration * 100;
  c.wall_s = 1.5 * iteration;
  c.training_s = 2.0 * iteration;
  c.r.episodes = 100;
  c.r.gave_up_early = gave_up;
  c.r.success_rate = success;
  c.r.failures = static_cast<int>(std::lround((1 - success) * 100));
  c.r.mean_abs_final_angle_deg = {1, 2, 3};
  c.r.mean_final_speed_m_s = speed;
  return c;
}

// A criterion.json whose check has a NaN statistic (a policy that flew nothing finite) is still
// JSON, with null there; the rest is the check's.
TEST(RunRecorder, CriterionJsonIsValidJsonForANonFiniteStatistic) {
  TempDir dir("recorder_nan");
  StatusOr<RunRecorder> rec = RunRecorder::Open({dir.path(), 0, true, false});
  ASSERT_TRUE(rec.ok()) << rec.message();
  config::StopAtCriterion c;
  c.set_seed(7);
  c.set_min_success_rate(0.99);
  const CheckRecord check = Check(20, 0.5, false, std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(rec.value().Criterion(c, check, std::nullopt, 3.25, false).ok());
  google::protobuf::Struct json;
  const auto parsed =
      google::protobuf::util::JsonStringToMessage(testing::ReadText(dir / "criterion.json"), &json);
  ASSERT_TRUE(parsed.ok()) << parsed.ToString() << "\n"
                           << testing::ReadText(dir / "criterion.json");
  const auto& f = json.fields();
  EXPECT_FALSE(f.at("met").bool_value());
  EXPECT_EQ(f.at("iteration").number_value(), 20);
  EXPECT_EQ(f.at("check_time_s").number_value(), 3.25);
  EXPECT_TRUE(f.at("best").has_null_value());
  const auto& v = f.at("validation").struct_value().fields();
  EXPECT_TRUE(v.at("mean_final_speed_m_s").has_null_value());
  EXPECT_EQ(v.at("mean_abs_final_pitch_deg").number_value(), 2);
  EXPECT_EQ(v.at("success_rate").number_value(), 0.5);
}

// Rows go to validation.csv; the best completed check is the one with the fewest failures (a
// check that gave up does not count), and a reopened recorder drops the rows past its iteration.
TEST(RunRecorder, KeepsTheBestCompletedCheckAndDropsRowsPastTheResumedIteration) {
  TempDir dir("recorder_best");
  {
    StatusOr<RunRecorder> rec = RunRecorder::Open({dir.path(), 0, true, false});
    ASSERT_TRUE(rec.ok()) << rec.message();
    ASSERT_TRUE(rec.value().Check(Check(10, 0.90, false, 10)).ok());
    ASSERT_TRUE(rec.value().Check(Check(20, 0.97, true, 10)).ok());  // gave up: not a best
    ASSERT_TRUE(rec.value().Check(Check(30, 0.95, false, 10)).ok());
    ASSERT_TRUE(rec.value().Check(Check(40, 0.93, false, 10)).ok());
    const std::optional<CheckRecord> best = rec.value().BestCompletedCheck();
    ASSERT_TRUE(best.has_value());
    EXPECT_EQ(best->iteration, 30);
    EXPECT_EQ(best->r.failures, 5);
  }
  StatusOr<RunRecorder> resumed = RunRecorder::Open({dir.path(), 25, true, false});
  ASSERT_TRUE(resumed.ok()) << resumed.message();
  const auto rows = testing::ReadCsv(dir / "validation.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].at("iteration"), "20");
  EXPECT_EQ(resumed.value().BestCompletedCheck()->iteration, 10);
}

// Opening fails at segments.csv (a directory of that name) after metrics.csv and validation.csv
// were opened: the error names the file and every descriptor opened on the way is closed.
TEST(RunRecorder, AFailedOpenLeavesNoFileOpen) {
  TempDir dir("recorder_fail");
  fs::create_directory(dir / "segments.csv");
  const int before = OpenDescriptors();
  StatusOr<RunRecorder> rec = RunRecorder::Open({dir.path(), 0, true, true});
  ASSERT_FALSE(rec.ok());
  EXPECT_NE(rec.message().find(dir / "segments.csv"), std::string::npos) << rec.message();
  EXPECT_TRUE(fs::exists(dir / "validation.csv"));
  EXPECT_EQ(OpenDescriptors(), before);
}

}  // namespace
}  // namespace truav::learner
