// The simulator with every disturbance off (absent, or present with zero strength) reproduces the
// trajectories it produced before disturbances existed. tests/data/sim_golden_trajectories.txt
// holds those trajectories, summed over the instances at every fifth step, recorded from that
// simulator (tests/data/README.md says how); every build compares with them within a relative
// tolerance of 1e-9, far above the rounding differences between instruction sets (measured on
// 2026-12-21: at most 1.1e-14 between this code built for AVX-512 and for AVX2) and far below a
// change of the model (a wind 1e-6 m/s stronger deviates by 1.6e-5). Where the build's
// fingerprint has exact digests recorded in tests/data/sim_golden.txt, the trajectories must
// also match them bit for bit. Each test records the deviations it measured as properties
// (--gtest_output=xml shows them).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/sim/batch_env.h"

#ifndef TRUAV_BUILD_FINGERPRINT
#define TRUAV_BUILD_FINGERPRINT "unknown"
#endif

namespace truav::sim {
namespace {

std::string Fingerprint() {
  std::string fp = TRUAV_BUILD_FINGERPRINT;
#ifdef __AVX512F__
  fp += "-avx512f";
#endif
#ifdef __AVX2__
  fp += "-avx2";
#endif
#ifdef __FMA__
  fp += "-fma";
#endif
  return fp;
}

class Fnv {
 public:
  void Add(const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001B3ull;
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xCBF29CE484222325ull;
};

constexpr int kInstances = 67;  // two packets and a partial one
constexpr int kSteps = 500;
constexpr int kEvery = 5;  // the trajectories keep every fifth step
// One kept step, summed over the instances: the episodes ended so far (crashes, time limits),
// then the step's reward, every observation component, and the final observations of the
// episodes that ended at the step (all components).
constexpr int kColumns = 2 + 1 + kObsDim + 1;

struct Trajectory {
  uint64_t digest = 0;
  std::vector<std::array<double, kColumns>> rows;  // kSteps / kEvery
};

// Steps the instances for 500 control steps under actions that are a pure function of (step,
// instance, motor), around hover and past the [-1, 1] clip. The digest hashes every observation,
// reward, reward term, flag and final observation.
Trajectory Simulate(const SimParams& p) {
  const int n = kInstances;
  BatchEnv env(p, {.num_envs = n, .seed = 11});
  StepResult r;
  std::vector<double> a(static_cast<size_t>(n) * kActDim);
  Fnv h;
  Trajectory run;
  double crashes = 0, limits = 0;
  for (int t = 0; t < kSteps; ++t) {
    for (int i = 0; i < n; ++i) {
      for (int m = 0; m < kActDim; ++m) {
        a[i * kActDim + m] = p.hover_action() + 0.45 * std::sin(0.37 * t + 1.1 * i + 0.7 * m);
      }
    }
    env.Step(a.data(), &r);
    h.Add(env.observations(), sizeof(double) * n * kObsDim);
    h.Add(r.reward.data(), sizeof(double) * n);
    h.Add(r.reward_terms.data(), sizeof(double) * r.reward_terms.size());
    h.Add(r.terminated.data(), n);
    h.Add(r.truncated.data(), n);
    std::array<double, kColumns> row{};
    for (int i = 0; i < n; ++i) {
      crashes += r.terminated[i];
      limits += r.truncated[i];
      row[2] += r.reward[i];
      for (int k = 0; k < kObsDim; ++k) row[3 + k] += env.observations()[i * kObsDim + k];
      if (r.terminated[i] || r.truncated[i]) {
        h.Add(&r.final_obs[static_cast<size_t>(i) * kObsDim], sizeof(double) * kObsDim);
        for (int k = 0; k < kObsDim; ++k) row[3 + kObsDim] += r.final_obs[i * kObsDim + k];
      }
    }
    row[0] = crashes;
    row[1] = limits;
    if ((t + 1) % kEvery == 0) run.rows.push_back(row);
  }
  run.digest = h.value();
  return run;
}

config::SimConfig Load(const std::string& path) {
  auto c = config::LoadRunConfig(path);
  EXPECT_TRUE(c.ok()) << c.message();
  return c.ok() ? c.value().sim() : config::SimConfig();
}

// Every part of sim.disturbances given, each at zero strength.
config::SimConfig WithZeroDisturbances(config::SimConfig c) {
  config::Disturbances* d = c.mutable_disturbances();
  d->mutable_turbulence()->set_intensity(config::TURBULENCE_BY_WIND_SPEED);
  d->mutable_turbulence()->set_wind_speed_at_6m_m_s(0);
  auto* g = d->mutable_gusts();
  g->set_probability(0);
  g->set_amplitude_m_s(0);
  g->set_duration_min_s(1);
  g->set_duration_max_s(1);
  auto* s = d->mutable_sensor_noise();
  s->set_position_noise_m(0);
  s->set_position_bias_m(0);
  s->set_velocity_noise_m_s(0);
  s->set_velocity_bias_m_s(0);
  s->set_attitude_noise_rad(0);
  s->set_attitude_bias_rad(0);
  s->set_rate_noise_rad_s(0);
  s->set_rate_bias_rad_s(0);
  s->set_delay_steps(0);
  auto* a = d->mutable_actuators();
  a->set_thrust_scatter(0);
  a->set_time_constant_scatter(0);
  a->set_failure_probability(0);
  a->set_failure_efficiency_min(1);
  a->set_failure_efficiency_max(1);
  a->set_throttle_levels(0);
  auto* r = d->mutable_randomisation();
  r->set_mass_scale_min(1);
  r->set_mass_scale_max(1);
  r->set_inertia_scale_min(1);
  r->set_inertia_scale_max(1);
  r->set_wheelbase_scale_min(1);
  r->set_wheelbase_scale_max(1);
  r->set_cg_offset_max_m(0);
  r->set_aero_scale_max_fraction(0);
  r->set_random_tilt_schedule(false);
  return c;
}

// The cases: the paper's config, the default one (truav's reward), the paper's with a steady
// wind, a scaled airframe and another schedule, and with instant motors.
std::map<std::string, Trajectory> Runs(bool zero_disturbances) {
  auto params = [&](const config::SimConfig& c, const Scenario& s = {}) {
    return MakeParams(zero_disturbances ? WithZeroDisturbances(c) : c, s);
  };
  std::map<std::string, Trajectory> d;
  const config::SimConfig paper = Load("configs/paper.pbtxt");
  d["paper"] = Simulate(params(paper));
  // truav's reward with the hold weights of the recording: default.pbtxt's own may be retuned
  // without the simulator changing.
  config::SimConfig truav = Load("configs/default.pbtxt");
  truav.mutable_reward()->set_k_position(0.1);
  truav.mutable_reward()->set_k_speed(0.05);
  truav.mutable_reward()->set_k_attitude(0.05);
  d["default"] = Simulate(params(truav));
  config::SimConfig windy = paper;
  windy.mutable_episode()->set_wind_x_m_s(-3.0);
  windy.mutable_episode()->set_wind_y_m_s(1.0);
  windy.mutable_episode()->set_wind_z_m_s(0.5);
  d["wind_scaled_sine"] = Simulate(params(
      windy, {.mass_scale = 1.1, .wheelbase_scale = 0.8, .tilt_schedule = config::TILT_SINE}));
  config::SimConfig instant = paper;
  instant.mutable_motors()->set_time_constant_s(0.0);
  d["instant_motors"] = Simulate(params(instant));
  return d;
}

const char* const kTrajectories = "tests/data/sim_golden_trajectories.txt";

// The recorded trajectories: case -> rows. Each line: <case> <step> <kColumns numbers>.
std::map<std::string, std::vector<std::array<double, kColumns>>> RecordedTrajectories() {
  std::map<std::string, std::vector<std::array<double, kColumns>>> out;
  std::ifstream in(kTrajectories);
  EXPECT_TRUE(in.good()) << kTrajectories << " is missing";
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name;
    int step = 0;
    std::array<double, kColumns> row;
    fields >> name >> step;
    for (double& v : row) fields >> v;
    if (fields.fail()) {
      ADD_FAILURE() << kTrajectories << ":" << line_no << ": expected a case, a step and "
                    << kColumns << " numbers";
      continue;
    }
    auto& rows = out[name];
    EXPECT_EQ(step, static_cast<int>(rows.size() + 1) * kEvery)
        << kTrajectories << ":" << line_no << ": steps out of order";
    rows.push_back(row);
  }
  return out;
}

// Writes the trajectories in the format RecordedTrajectories reads.
void WriteTrajectories(const std::string& path, const std::map<std::string, Trajectory>& runs) {
  std::ofstream out(path);
  out << "# The simulator's trajectories before sim.disturbances existed (see\n"
         "# tests/common/sim_golden_test.cc): <case> <step> <crashes so far> <time limits so far>\n"
         "# <reward> <observation components 0-11> <final observations>, each summed over the\n"
         "# instances.\n";
  out << std::setprecision(15);
  for (const auto& [name, run] : runs) {
    for (size_t j = 0; j < run.rows.size(); ++j) {
      out << name << ' ' << (j + 1) * kEvery;
      for (double v : run.rows[j]) out << ' ' << v;
      out << '\n';
    }
  }
  EXPECT_TRUE(out.good()) << "cannot write " << path;
}

// The recorded exact digests of this build's fingerprint: case -> digest.
std::map<std::string, uint64_t> RecordedDigests() {
  std::map<std::string, uint64_t> out;
  std::ifstream in("tests/data/sim_golden.txt");
  EXPECT_TRUE(in.good()) << "tests/data/sim_golden.txt is missing";
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string fp, name, hex;
    fields >> fp >> name >> hex;
    if (fp == Fingerprint()) out[name] = std::stoull(hex, nullptr, 16);
  }
  return out;
}

// Relative tolerance of every column, against the largest magnitude the column takes over the
// case's trajectory (see the top of the file); the episode counts must match exactly.
constexpr double kRelTolerance = 1e-9;

// The largest deviation of `run` from `recorded`, relative to each column's scale (infinity when
// an episode count differs or the shapes disagree).
double WorstDeviation(const Trajectory& run,
                      const std::vector<std::array<double, kColumns>>& recorded,
                      std::string* where) {
  if (run.rows.size() != recorded.size()) {
    *where = "number of rows";
    return INFINITY;
  }
  double worst = 0;
  for (int c = 0; c < kColumns; ++c) {
    double scale = 1e-300;
    for (const auto& row : recorded) scale = std::max(scale, std::abs(row[c]));
    for (size_t j = 0; j < recorded.size(); ++j) {
      const double d = c < 2 ? (run.rows[j][c] == recorded[j][c] ? 0.0 : INFINITY)
                             : std::abs(run.rows[j][c] - recorded[j][c]) / scale;
      if (!(d <= worst)) {
        worst = d;
        *where = "step " + std::to_string((j + 1) * kEvery) + " column " + std::to_string(c);
      }
    }
  }
  return worst;
}

std::string Sci(double v) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << v;
  return out.str();
}

void ExpectRecorded(bool zero_disturbances) {
  const std::map<std::string, Trajectory> runs = Runs(zero_disturbances);
  if (const char* path = std::getenv("TRUAV_SIM_GOLDEN_RECORD")) WriteTrajectories(path, runs);
  const auto recorded = RecordedTrajectories();
  ASSERT_EQ(recorded.size(), runs.size()) << kTrajectories << " must hold every case";
  for (const auto& [name, run] : runs) {
    ASSERT_TRUE(recorded.count(name)) << "no recorded trajectory for the case " << name;
    std::string where;
    const double worst = WorstDeviation(run, recorded.at(name), &where);
    ::testing::Test::RecordProperty("deviation_" + name, Sci(worst));
    EXPECT_LE(worst, kRelTolerance)
        << name << ": the trajectories differ from the recorded simulator at " << where
        << " (relative deviation " << worst << ")";
  }
  // The exact digests, where this build's fingerprint has them.
  const std::map<std::string, uint64_t> digests = RecordedDigests();
  ::testing::Test::RecordProperty("exact_digests", digests.empty() ? "none" : Fingerprint());
  for (const auto& [name, digest] : digests) {
    ASSERT_TRUE(runs.count(name)) << "a recorded digest of no case: " << name;
    EXPECT_EQ(runs.at(name).digest, digest)
        << name << ": the trajectories differ from the recorded simulator (digest " << std::hex
        << runs.at(name).digest << ")";
  }
}

TEST(SimGolden, WithoutDisturbancesTheSimulatorIsTheRecordedOne) { ExpectRecorded(false); }

TEST(SimGolden, EveryDisturbanceAtZeroStrengthIsTheRecordedSimulator) { ExpectRecorded(true); }

// The tolerance sees a small change of the model: the same cases with a wind 1e-6 m/s stronger
// deviate beyond it; and the digest sees a change of one bit (1e-12 m/s).
TEST(SimGolden, TheToleranceSeesASmallChangeAndTheDigestTheSmallest) {
  const auto recorded = RecordedTrajectories();
  ASSERT_TRUE(recorded.count("paper"));
  config::SimConfig c = Load("configs/paper.pbtxt");
  const double wind = c.episode().wind_x_m_s();
  const Trajectory base = Simulate(MakeParams(c));
  std::string where;
  EXPECT_LE(WorstDeviation(base, recorded.at("paper"), &where), kRelTolerance) << where;
  c.mutable_episode()->set_wind_x_m_s(wind + 1e-6);
  const double windier = WorstDeviation(Simulate(MakeParams(c)), recorded.at("paper"), &where);
  ::testing::Test::RecordProperty("deviation_of_the_wind", Sci(windier));
  EXPECT_GT(windier, kRelTolerance);
  c.mutable_episode()->set_wind_x_m_s(wind + 1e-12);
  EXPECT_NE(base.digest, Simulate(MakeParams(c)).digest);
}

}  // namespace
}  // namespace truav::sim
