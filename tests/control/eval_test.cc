#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config/load.h"
#include "common/control/pid_controller.h"
#include "common/eval/cli.h"
#include "common/eval/episode_stats.h"
#include "common/eval/evaluate.h"
#include "common/eval/step_csv.h"
#include "common/eval/tables.h"
#include "tests/common/temp_dir.h"
#include "tests/common/test_util.h"

namespace truav::eval {
namespace {

namespace fs = std::filesystem;
using ::truav::testing::kDeg;
using ::truav::testing::PaperParams;

using ::truav::testing::TempDir;

TEST(StatTest, MeanPopulationStdMaxAbs) {
  const Stat s = MakeStat({1.0, -3.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean(), 1.0);
  EXPECT_DOUBLE_EQ(s.std(), std::sqrt((0.0 + 16.0 + 1.0 + 9.0) / 4.0));
  EXPECT_DOUBLE_EQ(s.max_abs(), 4.0);
  const Stat empty = MakeStat({});
  EXPECT_EQ(empty.mean(), 0.0);
  EXPECT_EQ(empty.max_abs(), 0.0);
}

std::vector<EpisodeRecord> HandMadeRecords() {
  EpisodeRecord a, b, c;
  a.episode_id = 0;
  a.success = true;
  a.length_steps = 200;
  a.final_euler_rad = {1.0 * kDeg, -2.0 * kDeg, 0.0};
  a.final_speed_m_s = 10.0;
  a.final_altitude_error_m = 0.5;
  a.rms_attitude_error_rad = 3.0 * kDeg;
  a.mean_abs_action = 0.6;
  a.mean_action_jitter = 0.02;
  b = a;
  b.episode_id = 1;
  b.final_euler_rad = {3.0 * kDeg, 2.0 * kDeg, -6.0 * kDeg};
  b.final_speed_m_s = 8.0;
  b.final_altitude_error_m = -0.5;
  b.success = false;
  c.episode_id = 2;
  c.terminated = true;
  c.length_steps = 50;
  c.final_speed_m_s = 3.0;
  return {a, b, c};
}

TEST(SummarizeTest, HandMadeEpisodes) {
  const Summary s = Summarize(HandMadeRecords());
  EXPECT_EQ(s.episodes(), 3);
  EXPECT_EQ(s.successes(), 1);
  EXPECT_EQ(s.terminated(), 1);
  EXPECT_DOUBLE_EQ(s.success_rate(), 1.0 / 3.0);
  EXPECT_NEAR(s.final_roll_deg().mean(), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.final_roll_deg().max_abs(), 3.0, 1e-12);
  EXPECT_NEAR(s.final_pitch_deg().mean(), 0.0, 1e-12);
  EXPECT_NEAR(s.final_pitch_deg().std(), std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.final_yaw_deg().max_abs(), 6.0, 1e-12);
  EXPECT_NEAR(s.final_speed_m_s().mean(), 7.0, 1e-12);
  EXPECT_NEAR(s.final_speed_m_s().max_abs(), 10.0, 1e-12);
  EXPECT_NEAR(s.final_altitude_error_m().mean(), 0.0, 1e-12);
  EXPECT_NEAR(s.rms_attitude_error_deg().mean(), 2.0, 1e-12);
  EXPECT_NEAR(s.mean_abs_action().mean(), 0.4, 1e-12);
  EXPECT_NEAR(s.episode_length_steps().mean(), 150.0, 1e-12);
  EXPECT_NEAR(s.episode_length_steps().std(), std::sqrt((2500.0 + 2500.0 + 10000.0) / 3.0), 1e-9);
}

// Failure reasons are counted per bound; a simulation that went non-finite is counted and its
// NaN values stay out of the statistics (a summary never reports NaN).
TEST(SummarizeTest, CountsFailureReasonsAndKeepsNonFiniteEpisodesOutOfTheStatistics) {
  std::vector<EpisodeRecord> r = HandMadeRecords();
  r[1].failed_attitude = true;  // yaw -6 deg
  r[0].failed_lateral = true;
  r[0].failed_altitude = true;
  EpisodeRecord nan = r[2];
  nan.episode_id = 3;
  nan.non_finite = true;
  nan.final_euler_rad = {std::nan(""), 0.0, 0.0};
  nan.final_speed_m_s = std::nan("");
  r.push_back(nan);
  const Summary s = Summarize(r);
  EXPECT_EQ(s.failed_attitude(), 1);
  EXPECT_EQ(s.failed_lateral(), 1);
  EXPECT_EQ(s.failed_altitude(), 1);
  EXPECT_EQ(s.failed_speed(), 0);
  EXPECT_EQ(s.non_finite(), 1);
  EXPECT_EQ(s.terminated(), 2);
  EXPECT_NEAR(s.final_speed_m_s().mean(), 7.0, 1e-12);  // the three finite episodes
  EXPECT_NEAR(s.final_roll_deg().mean(), 4.0 / 3.0, 1e-12);
  EXPECT_TRUE(std::isfinite(s.final_roll_deg().std()));
  // The throttle jitter is half the action jitter (u = (a + 1) / 2).
  EXPECT_NEAR(s.mean_throttle_jitter().mean(), 0.5 * s.mean_action_jitter().mean(), 1e-15);
}

TEST(SummarizeTest, JsonRoundTripsThroughProtobufParser) {
  Summary s = Summarize(HandMadeRecords());
  s.set_controller("pid");
  s.set_seed(0xFFFFFFFFFFFFull);
  google::protobuf::util::JsonPrintOptions opt;
  opt.always_print_primitive_fields = true;
  opt.preserve_proto_field_names = true;
  std::string json;
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(s, &json, opt).ok());
  EXPECT_NE(json.find("\"success_rate\""), std::string::npos);
  Summary back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &back).ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(s, back));
}

sim::Snapshot SnapshotWith(int step, std::array<double, 4> action, Eigen::Vector3d euler) {
  sim::Snapshot s;
  s.step = step;
  s.action = action;
  s.euler_rad = euler;
  s.position_W = {0, 0, 5};
  s.velocity_W = {9, 0, 0};
  return s;
}

TEST(EpisodeAccumulatorTest, EnergyJitterAndRmsByHand) {
  const sim::SimParams p = PaperParams();
  EpisodeAccumulator acc;
  acc.Add(SnapshotWith(1, {0.5, 0.5, -0.5, -0.5}, {0.3, 0, 0}));
  acc.Add(SnapshotWith(2, {0.7, 0.5, -0.5, -0.1}, {0, 0.4, 0}));
  const EpisodeRecord r = acc.Finish(7, true, p);
  EXPECT_EQ(r.episode_id, 7u);
  EXPECT_EQ(r.length_steps, 2);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.success);
  EXPECT_NEAR(r.mean_abs_action, (0.5 + 0.45) / 2, 1e-12);
  EXPECT_NEAR(r.mean_action_jitter, (0.2 + 0.4) / 4, 1e-12);
  EXPECT_NEAR(r.rms_attitude_error_rad, std::sqrt((0.09 + 0.16) / 2), 1e-12);
  EXPECT_NEAR(r.final_euler_rad[1], 0.4, 1e-12);
}

TEST(IsSuccessTest, EachBoundOfTheCriterion) {
  const sim::SimParams p = PaperParams();
  const auto& c = p.success;
  const auto& t = p.episode.target();
  sim::Snapshot ok = SnapshotWith(200, {}, {0.08, -0.08, 0.08});
  EXPECT_TRUE(IsSuccess(c, t, 200, false, ok));
  EXPECT_FALSE(IsSuccess(c, t, 200, true, ok));  // terminated
  sim::Snapshot s = ok;
  s.step = 199;
  EXPECT_FALSE(IsSuccess(c, t, 200, false, s));  // did not survive 200 steps
  s = ok;
  s.euler_rad.y() = 0.09;
  EXPECT_FALSE(IsSuccess(c, t, 200, false, s));  // pitch beyond 5 deg
  s = ok;
  s.position_W.z() = 3.9;
  EXPECT_FALSE(IsSuccess(c, t, 200, false, s));
  s = ok;
  s.position_W.y() = -1.1;
  EXPECT_FALSE(IsSuccess(c, t, 200, false, s));
  s = ok;
  s.velocity_W.x() = 7.9;
  EXPECT_FALSE(IsSuccess(c, t, 200, false, s));
}

TEST(RunEpisodesTest, CsvHasOneRowPerStepOfTheCappedEpisodes) {
  const sim::SimParams p = PaperParams();
  EvalOptions o;
  o.episodes = 5;
  o.batch = 3;
  o.seed = 11;
  o.csv_episodes = 2;
  control::PidController pid(p, control::PidGains{}, BatchSize(o));
  std::stringstream csv;
  const auto records = RunEpisodes(p, pid, o, &csv);
  ASSERT_EQ(records.size(), 5u);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, StepCsvHeader());
  std::map<int, int> rows_per_episode;
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, kStepCsvColumns) << line;
    ++rows_per_episode[std::stoi(line.substr(0, line.find(',')))];
  }
  ASSERT_EQ(rows_per_episode.size(), 2u);
  EXPECT_EQ(rows_per_episode[0], records[0].length_steps);
  EXPECT_EQ(rows_per_episode[1], records[1].length_steps);
  EXPECT_EQ(rows, records[0].length_steps + records[1].length_steps);
}

TEST(RunEpisodesTest, ResultsDoNotDependOnBatchSize) {
  const sim::SimParams p = PaperParams();
  EvalOptions o;
  o.episodes = 10;
  o.seed = 5;
  std::vector<std::vector<EpisodeRecord>> runs;
  for (int batch : {1, 4, 16}) {
    o.batch = batch;
    control::PidController pid(p, control::PidGains{}, BatchSize(o));
    runs.push_back(RunEpisodes(p, pid, o, nullptr));
  }
  for (size_t k = 1; k < runs.size(); ++k) {
    for (size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[k][i].episode_id, i);
      EXPECT_EQ(runs[k][i].length_steps, runs[0][i].length_steps);
      EXPECT_EQ(runs[k][i].final_speed_m_s, runs[0][i].final_speed_m_s);
      EXPECT_EQ(runs[k][i].success, runs[0][i].success);
    }
  }
}

// Validation of each flag: the error names the flag.
TEST(ValidateEvalArgsTest, NamesTheBadFlag) {
  const TempDir tmp("eval_validate");
  EvalArgs good;
  good.out_dir = tmp / "out";
  ASSERT_TRUE(ValidateEvalArgs(good).ok()) << ValidateEvalArgs(good).message();
  struct Case {
    std::function<void(EvalArgs&)> mutate;
    std::string flag;
  };
  const std::vector<Case> cases = {
      {[](EvalArgs& a) { a.controller = "lqr"; }, "--controller"},
      {[](EvalArgs& a) { a.episodes = 0; }, "--episodes"},
      {[](EvalArgs& a) { a.episodes = 2000000000; }, "--episodes"},  // would not fit in memory
      {[](EvalArgs& a) { a.initial = "upside-down"; }, "--initial"},
      {[](EvalArgs& a) { a.mass_scale = 0.0; }, "--mass-scale"},
      {[](EvalArgs& a) { a.mass_scale = std::nan(""); }, "--mass-scale"},
      {[](EvalArgs& a) { a.wheelbase_scale = -1.0; }, "--wheelbase-scale"},
      {[](EvalArgs& a) { a.tilt_schedule = "cubic"; }, "--tilt-schedule"},
      {[](EvalArgs& a) { a.csv_episodes = -1; }, "--csv-episodes"},
      {[](EvalArgs& a) { a.batch = 0; }, "--batch"},
      {[](EvalArgs& a) { a.log_level = "loud"; }, "--log-level"},
      {[](EvalArgs& a) { a.out_dir = ""; }, "--out"},
      {[](EvalArgs& a) {
         a.plot = true;
         a.plot_script = "/nonexistent/plot.py";
       },
       "--plot-script"},
  };
  for (const Case& c : cases) {
    EvalArgs a = good;
    c.mutate(a);
    const Status s = ValidateEvalArgs(a);
    EXPECT_FALSE(s.ok()) << c.flag;
    EXPECT_EQ(s.message().rfind(c.flag + ":", 0), 0u) << s.message();
  }
}

TEST(ValidateEvalArgsTest, RefusesNonEmptyOutUnlessForced) {
  const TempDir tmp("eval_nonempty");
  const fs::path d = tmp.dir() / "out";
  fs::create_directories(d);
  std::ofstream(d / "summary.json") << "{}";
  EvalArgs a;
  a.out_dir = d.string();
  const Status s = ValidateEvalArgs(a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("not empty"), std::string::npos) << s.message();
  a.force = true;
  EXPECT_TRUE(ValidateEvalArgs(a).ok());
  std::ofstream(tmp.dir() / "file") << "x";
  a.out_dir = (tmp.dir() / "file").string();
  EXPECT_FALSE(ValidateEvalArgs(a).ok());  // a file, not a directory
}

TEST(EvalCliTest, ParsesFlagsAndRejectsBadTypes) {
  {
    CLI::App app;
    EvalArgs a;
    AddEvalFlags(app, &a);
    std::vector<std::string> argv = {"--out",        "x",    "--episodes",      "12",
                                     "--mass-scale", "1.3",  "--tilt-schedule", "sine",
                                     "--initial",    "level"};
    std::reverse(argv.begin(), argv.end());  // CLI11 parses a reversed vector
    ASSERT_NO_THROW(app.parse(argv));
    EXPECT_EQ(a.episodes, 12);
    EXPECT_DOUBLE_EQ(a.mass_scale, 1.3);
    EXPECT_EQ(ScenarioFromArgs(a).tilt_schedule, config::TILT_SINE);
    EXPECT_EQ(a.initial, "level");
  }
  {
    CLI::App app;
    EvalArgs a;
    AddEvalFlags(app, &a);
    std::vector<std::string> argv = {"--out", "x", "--episodes", "many"};
    std::reverse(argv.begin(), argv.end());
    EXPECT_THROW(app.parse(argv), CLI::ParseError);
  }
  {
    CLI::App app;
    EvalArgs a;
    AddEvalFlags(app, &a);
    std::vector<std::string> argv = {"--episodes", "3"};  // --out is required
    std::reverse(argv.begin(), argv.end());
    EXPECT_THROW(app.parse(argv), CLI::ParseError);
  }
}

TEST(RunEvalTest, WritesResultsAndRefusesToOverwrite) {
  const TempDir tmp("eval_run");
  EvalArgs a;
  a.out_dir = tmp / "out";
  a.episodes = 3;
  a.csv_episodes = 1;
  a.initial = "level";
  a.log_level = "warn";
  ASSERT_TRUE(RunEval(a).ok());
  const std::string json = ::truav::testing::ReadText(fs::path(a.out_dir) / "summary.json");
  Summary s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok());
  EXPECT_EQ(s.episodes(), 3);
  EXPECT_EQ(s.successes(), 3);  // the level start is the same episode three times
  EXPECT_EQ(s.initial(), "level");
  EXPECT_TRUE(fs::exists(fs::path(a.out_dir) / "config.pbtxt"));
  EXPECT_TRUE(fs::exists(fs::path(a.out_dir) / "steps.csv"));
  const Status again = RunEval(a);
  EXPECT_FALSE(again.ok());
  EXPECT_EQ(again.message().rfind("--out:", 0), 0u);
}

// --controller mpc flies with the config's control.mpc options: one it refuses is named with its
// file, field and limit, before anything is flown; the section itself needs format version 3.
TEST(RunEvalTest, MpcOptionsComeFromTheConfigAndBadOnesAreRefused) {
  const TempDir tmp("eval_mpc");
  const std::string paper = fs::absolute("configs/paper.pbtxt").string();
  const std::string bad = tmp / "bad.pbtxt";
  std::ofstream(bad) << "format_version: 3\nbase: \"" << paper
                     << "\"\ncontrol { mpc { samples: 1 } }\n";
  EvalArgs a;
  a.controller = "mpc";
  a.config_path = bad;
  a.out_dir = tmp / "out";
  a.episodes = 1;
  a.log_level = "warn";
  Status s = RunEval(a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(bad + ":3:"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("control.mpc.samples: must be in [2, 65536] (got 1)"),
            std::string::npos)
      << s.message();
  EXPECT_FALSE(fs::exists(fs::path(a.out_dir) / "summary.json"));
  const std::string old = tmp / "old.pbtxt";
  std::ofstream(old) << "format_version: 2\nbase: \"" << paper
                     << "\"\ncontrol { mpc { samples: 64 } }\n";
  a.config_path = old;
  s = RunEval(a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("control: added in config format version 3"), std::string::npos)
      << s.message();
  EvalArgs unknown;
  unknown.controller = "mppi";
  unknown.out_dir = tmp / "u";
  s = ValidateEvalArgs(unknown);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("(known: pid, mpc)"), std::string::npos) << s.message();
}

// The options used are recorded in the results' config.pbtxt, the defaults filled.
TEST(RunEvalTest, MpcRecordsTheOptionsItFlewWith) {
  const TempDir tmp("eval_mpc_run");
  const std::string cfg = tmp / "mpc.pbtxt";
  std::ofstream(cfg) << "format_version: 3\nbase: \""
                     << fs::absolute("configs/paper.pbtxt").string()
                     << "\"\ncontrol { mpc { samples: 16 horizon_steps: 5 knot_steps: 5 } }\n";
  EvalArgs a;
  a.controller = "mpc";
  a.config_path = cfg;
  a.out_dir = tmp / "out";
  a.episodes = 1;
  a.initial = "level";
  a.log_level = "warn";
  ASSERT_TRUE(RunEval(a).ok());
  auto written = config::LoadRunConfig((fs::path(a.out_dir) / "config.pbtxt").string());
  ASSERT_TRUE(written.ok()) << written.message();
  EXPECT_EQ(written.value().control().mpc().samples(), 16);
  EXPECT_EQ(written.value().control().mpc().horizon_steps(), 5);
  EXPECT_EQ(written.value().control().mpc().iterations(), 1);  // its default
  std::ifstream f(fs::path(a.out_dir) / "summary.json");
  std::stringstream json;
  json << f.rdbuf();
  EXPECT_NE(json.str().find("\"controller\": \"mpc\""), std::string::npos) << json.str();
}

// A CSV file the evaluation wrote, with a header, as rows of column -> text.
std::vector<std::map<std::string, std::string>> ReadCsvFile(const fs::path& path) {
  return ::truav::testing::ReadCsv(path.string(), /*complete=*/true);
}

double Num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  EXPECT_NE(it, row.end()) << "column " << col << " missing";
  return it == row.end() ? std::nan("") : std::stod(it->second);
}

// steps.csv holds 6 significant digits; the tables are computed from the unrounded values.
void ExpectNear(double expected, double actual, const std::string& what) {
  EXPECT_NEAR(actual, expected, 2e-5 * std::max(1.0, std::abs(expected))) << what;
}

TEST(StepAggregatesTest, MomentsJitterAndNonFiniteByHand) {
  StepAggregates agg;
  auto snap = [](int step, double vx, std::array<double, 4> a) {
    sim::Snapshot s;
    s.step = step;
    s.position_W = Eigen::Vector3d(0.0, 1.0, 5.0);
    s.velocity_W = Eigen::Vector3d(vx, 0.0, 0.0);
    s.velocity_B = Eigen::Vector3d::Zero();
    s.euler_rad = Eigen::Vector3d(0.1, 0.0, 0.0);
    s.rates_B = Eigen::Vector3d::Zero();
    s.action = a;
    return s;
  };
  // Instance 0: a 2-step episode, then a 1-step one; instance 1: a 2-step episode.
  agg.Add(0, snap(1, 1.0, {-1, -1, -1, -1}));
  agg.Add(1, snap(1, 3.0, {1, 1, 1, 1}));
  agg.Add(0, snap(2, 2.0, {0, -1, -1, -1}));
  agg.Add(1, snap(2, std::nan(""), {1, 0, 1, 1}));
  agg.EndEpisode(0);
  agg.Add(0, snap(1, 8.0, {0, 0, 0, 0}));
  ASSERT_EQ(agg.steps(), 2);
  EXPECT_EQ(agg.episodes_at(1), 3);
  EXPECT_EQ(agg.episodes_at(2), 2);
  const int vx = 0, roll = 3, thr1 = 6, thr2 = 7, thr_mean = 10, dthr1 = 11, dthr2 = 12;
  EXPECT_DOUBLE_EQ(agg.mean(2, thr2), (0.0 + 0.5) / 2.0);
  EXPECT_DOUBLE_EQ(agg.mean(1, vx), 4.0);
  EXPECT_DOUBLE_EQ(agg.stddev(1, vx), std::sqrt((9.0 + 1.0 + 16.0) / 3.0));  // population
  EXPECT_EQ(agg.min(1, vx), 1.0);
  EXPECT_EQ(agg.max(1, vx), 8.0);
  // The NaN of instance 1 at step 2 is left out of that step's statistics.
  EXPECT_DOUBLE_EQ(agg.mean(2, vx), 2.0);
  EXPECT_DOUBLE_EQ(agg.stddev(2, vx), 0.0);
  EXPECT_NEAR(agg.mean(1, roll), 0.1 / kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(agg.mean(1, thr1), (0.0 + 1.0 + 0.5) / 3.0);
  EXPECT_DOUBLE_EQ(agg.mean(2, thr_mean), (0.125 + 0.875) / 2.0);
  // Throttle change: 0 at every episode's first step, even after EndEpisode on instance 0.
  EXPECT_EQ(agg.max(1, dthr1), 0.0);
  EXPECT_DOUBLE_EQ(agg.mean(2, dthr1), (0.5 + 0.0) / 2.0);
  EXPECT_DOUBLE_EQ(agg.mean(2, dthr2), (0.0 + 0.5) / 2.0);
  std::stringstream out;
  agg.Write(out);
  std::string header, row1;
  ASSERT_TRUE(std::getline(out, header) && std::getline(out, row1));
  EXPECT_EQ(header, StepAggregates::Header());
  EXPECT_EQ(header.substr(0, 34), "step,n,vx_mean,vx_std,vx_min,vx_ma");
  EXPECT_EQ(row1.substr(0, 10), "1,3,4,2.94");
}

TEST(FinalsCsvTest, FailureReasonOfEachOutcome) {
  EpisodeRecord r;
  r.success = true;
  EXPECT_EQ(FailureReason(r), "none");
  r.success = false;
  r.terminated = true;
  EXPECT_EQ(FailureReason(r), "crash");
  r.non_finite = true;
  EXPECT_EQ(FailureReason(r), "non_finite");
  r = EpisodeRecord();
  r.failed_attitude = r.failed_speed = true;
  EXPECT_EQ(FailureReason(r), "attitude+speed");
  r = EpisodeRecord();
  r.failed_altitude = true;
  EXPECT_EQ(FailureReason(r), "altitude");
}

// finals.csv and steps_agg.csv against the same quantities computed here from the full
// steps.csv of the same run (every episode written), with a batch that interleaves episodes.
TEST(RunEvalTest, FinalsAndStepAggregatesAgreeWithTheFullStepsCsv) {
  const TempDir tmp("eval_tables");
  EvalArgs a;
  a.out_dir = tmp / "out";
  a.episodes = 30;
  a.csv_episodes = 30;
  a.batch = 7;
  a.seed = 3;
  // Of these PID episodes some succeed, some crash and some miss the altitude bound.
  a.log_level = "warn";
  ASSERT_TRUE(RunEval(a).ok());
  const fs::path out(a.out_dir);
  const auto steps = ReadCsvFile(out / "steps.csv");
  const auto finals = ReadCsvFile(out / "finals.csv");
  const auto agg = ReadCsvFile(out / "steps_agg.csv");
  std::ifstream f(out / "summary.json");
  std::stringstream json;
  json << f.rdbuf();
  Summary summary;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json.str(), &summary).ok());

  // Episodes from steps.csv, each as its rows in step order.
  std::map<int, std::map<int, std::map<std::string, std::string>>> episodes;
  for (const auto& r : steps) episodes[std::stoi(r.at("episode"))][std::stoi(r.at("step"))] = r;
  ASSERT_EQ(episodes.size(), 30u);
  ASSERT_EQ(finals.size(), 30u);
  const int max_steps = PaperParams().step_limit;
  int successes = 0, crashes = 0, survivors = 0, missed_attitude = 0, missed_speed = 0,
      missed_altitude = 0;
  for (size_t e = 0; e < finals.size(); ++e) {
    const auto& fin = finals[e];
    const auto& rows = episodes.at(static_cast<int>(e));
    const std::string what = "episode " + std::to_string(static_cast<int>(e));
    EXPECT_EQ(Num(fin, "episode"), static_cast<double>(e));
    ASSERT_EQ(Num(fin, "steps"), static_cast<double>(rows.size())) << what;
    ASSERT_EQ(rows.rbegin()->first, static_cast<int>(rows.size())) << "steps 1..n: " << what;
    const auto& last = rows.rbegin()->second;
    const bool survived = static_cast<int>(rows.size()) == max_steps;
    EXPECT_EQ(Num(fin, "survived"), survived ? 1.0 : 0.0) << what;
    ExpectNear(Num(last, "roll_rad") / kDeg, Num(fin, "roll_deg"), what + " roll");
    ExpectNear(Num(last, "pitch_rad") / kDeg, Num(fin, "pitch_deg"), what + " pitch");
    ExpectNear(Num(last, "yaw_rad") / kDeg, Num(fin, "yaw_deg"), what + " yaw");
    ExpectNear(Num(last, "vx_w_m_s"), Num(fin, "vx_m_s"), what + " vx");
    ExpectNear(Num(last, "y_m"), Num(fin, "y_m"), what + " y");
    ExpectNear(Num(last, "z_m"), Num(fin, "z_m"), what + " z");
    double thr = 0, jitter = 0;
    for (const auto& [step, r] : rows) {
      for (const char* c : {"a1", "a2", "a3", "a4"}) {
        thr += (Num(r, c) + 1) / 2;
        if (step > 1) jitter += std::abs(Num(r, c) - Num(rows.at(step - 1), c)) / 2;
      }
    }
    ExpectNear(thr / (4.0 * rows.size()), Num(fin, "throttle_mean"), what + " throttle");
    ExpectNear(rows.size() > 1 ? jitter / (4.0 * (rows.size() - 1)) : 0.0,
               Num(fin, "throttle_jitter"), what + " jitter");
    const std::string failure = fin.at("failure");
    successes += Num(fin, "success") == 1.0;
    EXPECT_EQ(failure == "none", Num(fin, "success") == 1.0) << what;
    crashes += failure == "crash";
    survivors += survived;
    EXPECT_EQ(failure == "crash", !survived) << what;
    missed_attitude += failure.find("attitude") != std::string::npos;
    missed_speed += failure.find("speed") != std::string::npos;
    missed_altitude += failure.find("altitude") != std::string::npos;
  }
  EXPECT_EQ(successes, summary.successes());
  EXPECT_EQ(crashes, summary.terminated());
  EXPECT_EQ(missed_attitude, summary.failed_attitude());
  EXPECT_EQ(missed_speed, summary.failed_speed());
  EXPECT_EQ(missed_altitude, summary.failed_altitude());
  // The run has every kind of outcome, so that each column above is checked.
  EXPECT_GT(successes, 0);
  EXPECT_GT(crashes, 0);
  EXPECT_GT(missed_altitude, 0);
  EXPECT_GT(survivors, crashes);

  // Per step index: the episodes flying and each signal's mean, population std, min and max.
  const std::vector<std::pair<std::string, std::function<double(int, int)>>> signals = {
      {"vx", [&](int e, int s) { return Num(episodes.at(e).at(s), "vx_w_m_s"); }},
      {"z", [&](int e, int s) { return Num(episodes.at(e).at(s), "z_m"); }},
      {"pitch", [&](int e, int s) { return Num(episodes.at(e).at(s), "pitch_rad") / kDeg; }},
      {"thr3", [&](int e, int s) { return (Num(episodes.at(e).at(s), "a3") + 1) / 2; }},
      {"thr_mean",
       [&](int e, int s) {
         double t = 0;
         for (const char* c : {"a1", "a2", "a3", "a4"}) t += (Num(episodes.at(e).at(s), c) + 1) / 8;
         return t;
       }},
      {"dthr2",
       [&](int e, int s) {
         if (s == 1) return 0.0;
         return std::abs(Num(episodes.at(e).at(s), "a2") - Num(episodes.at(e).at(s - 1), "a2")) / 2;
       }},
  };
  size_t longest = 0;
  for (const auto& [e, rows] : episodes) longest = std::max(longest, rows.size());
  ASSERT_EQ(agg.size(), longest);
  for (size_t i = 0; i < agg.size(); ++i) {
    const int step = static_cast<int>(i) + 1;
    std::vector<int> flying;
    for (const auto& [e, rows] : episodes) {
      if (rows.count(step)) flying.push_back(e);
    }
    EXPECT_EQ(Num(agg[i], "step"), step);
    ASSERT_EQ(Num(agg[i], "n"), static_cast<double>(flying.size())) << "step " << step;
    for (const auto& [name, value] : signals) {
      double sum = 0, lo = 1e300, hi = -1e300;
      for (int e : flying) {
        const double v = value(e, step);
        sum += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const double mean = sum / flying.size();
      double var = 0;
      for (int e : flying) var += (value(e, step) - mean) * (value(e, step) - mean);
      const std::string what = name + " at step " + std::to_string(step);
      ExpectNear(mean, Num(agg[i], name + "_mean"), what + " mean");
      ExpectNear(std::sqrt(var / flying.size()), Num(agg[i], name + "_std"), what + " std");
      ExpectNear(lo, Num(agg[i], name + "_min"), what + " min");
      ExpectNear(hi, Num(agg[i], name + "_max"), what + " max");
    }
  }
}

TEST(RunEvalTest, TablesCoverEveryEpisodeWithoutStepsCsv) {
  const TempDir tmp("eval_tables_nocsv");
  EvalArgs a;
  a.out_dir = tmp / "out";
  a.episodes = 9;
  a.csv_episodes = 0;
  a.initial = "level";
  a.log_level = "warn";
  ASSERT_TRUE(RunEval(a).ok());
  const fs::path out(a.out_dir);
  EXPECT_FALSE(fs::exists(out / "steps.csv"));
  const auto finals = ReadCsvFile(out / "finals.csv");
  const auto agg = ReadCsvFile(out / "steps_agg.csv");
  ASSERT_EQ(finals.size(), 9u);
  const int max_steps = PaperParams().step_limit;
  ASSERT_EQ(agg.size(), static_cast<size_t>(max_steps));
  // The level start is the same episode nine times: every step has all nine, no spread.
  for (const auto& r : agg) {
    EXPECT_EQ(Num(r, "n"), 9.0);
    EXPECT_EQ(Num(r, "pitch_std"), 0.0);
    EXPECT_EQ(Num(r, "pitch_min"), Num(r, "pitch_max"));
  }
  for (const auto& f : finals) {
    EXPECT_EQ(f.at("failure"), "none");
    EXPECT_EQ(Num(f, "steps"), max_steps);
    EXPECT_EQ(f.at("pitch_deg"), finals[0].at("pitch_deg"));
  }
}

TEST(RunEvalTest, BadConfigIsAnErrorNotACrash) {
  const TempDir tmp("eval_badcfg");
  EvalArgs a;
  a.out_dir = tmp / "out";
  a.config_path = "/nonexistent/config.pbtxt";
  const Status s = RunEval(a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/config.pbtxt"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace truav::eval
