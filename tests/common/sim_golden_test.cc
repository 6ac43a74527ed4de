// The simulator with every disturbance off (absent, or present with zero strength) reproduces,
// bit for bit, the trajectories it produced before disturbances existed. The digests in
// tests/data/sim_golden.txt were recorded from that simulator; floating-point results depend on
// the compiler, its optimisation and the CPU's instruction set, so they are kept per build
// fingerprint, and a build without recorded digests skips with the fingerprint it has.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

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

// Steps 67 instances (two packets and a partial one) for 500 control steps under actions that
// are a pure function of (step, instance, motor), around hover and past the [-1, 1] clip, and
// hashes every observation, reward, reward term, flag and final observation.
uint64_t Digest(const SimParams& p) {
  const int n = 67;
  BatchEnv env(p, {.num_envs = n, .seed = 11});
  StepResult r;
  std::vector<double> a(static_cast<size_t>(n) * kActDim);
  Fnv h;
  for (int t = 0; t < 500; ++t) {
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
    for (int i = 0; i < n; ++i) {
      if (r.terminated[i] || r.truncated[i]) {
        h.Add(&r.final_obs[static_cast<size_t>(i) * kObsDim], sizeof(double) * kObsDim);
      }
    }
  }
  return h.value();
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
std::map<std::string, uint64_t> Digests(bool zero_disturbances) {
  auto params = [&](const config::SimConfig& c, const Scenario& s = {}) {
    return MakeParams(zero_disturbances ? WithZeroDisturbances(c) : c, s);
  };
  std::map<std::string, uint64_t> d;
  const config::SimConfig paper = Load("configs/paper.pbtxt");
  d["paper"] = Digest(params(paper));
  d["default"] = Digest(params(Load("configs/default.pbtxt")));
  config::SimConfig windy = paper;
  windy.mutable_episode()->set_wind_x_m_s(-3.0);
  windy.mutable_episode()->set_wind_y_m_s(1.0);
  windy.mutable_episode()->set_wind_z_m_s(0.5);
  d["wind_scaled_sine"] = Digest(params(
      windy, {.mass_scale = 1.1, .wheelbase_scale = 0.8, .tilt_schedule = config::TILT_SINE}));
  config::SimConfig instant = paper;
  instant.mutable_motors()->set_time_constant_s(0.0);
  d["instant_motors"] = Digest(params(instant));
  return d;
}

// The recorded digests of this build's fingerprint: case -> digest.
std::map<std::string, uint64_t> Recorded() {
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

void ExpectRecorded(bool zero_disturbances) {
  const std::map<std::string, uint64_t> recorded = Recorded();
  if (recorded.empty()) {
    GTEST_SKIP() << "no digests recorded for the build " << Fingerprint()
                 << " in tests/data/sim_golden.txt";
  }
  for (const auto& [name, digest] : Digests(zero_disturbances)) {
    ASSERT_TRUE(recorded.count(name)) << "no recorded digest for the case " << name;
    EXPECT_EQ(digest, recorded.at(name))
        << name << ": the trajectories differ from the recorded simulator (digest " << std::hex
        << digest << ")";
  }
}

TEST(SimGolden, WithoutDisturbancesTheSimulatorIsTheRecordedOne) { ExpectRecorded(false); }

TEST(SimGolden, EveryDisturbanceAtZeroStrengthIsTheRecordedSimulator) { ExpectRecorded(true); }

// The digest sees a change of one bit: the same cases with a wind 1e-12 m/s stronger differ.
TEST(SimGolden, TheDigestSeesTheSmallestChange) {
  config::SimConfig c = Load("configs/paper.pbtxt");
  const uint64_t a = Digest(MakeParams(c));
  c.mutable_episode()->set_wind_x_m_s(c.episode().wind_x_m_s() + 1e-12);
  EXPECT_NE(a, Digest(MakeParams(c)));
}

}  // namespace
}  // namespace truav::sim
