// Disturbances and model error (sim.disturbances): the Dryden turbulence against its model,
// ranges of what an episode draws, reproducibility, and what each part does to the simulation.
#include "common/sim/disturbances.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <set>
#include <vector>

#include "common/sim/batch_env.h"
#include "common/sim/tilt.h"
#include "tests/common/all_disturbances.h"
#include "tests/common/test_util.h"

namespace truav::sim {
namespace {

using testing::PaperConfig;

// The paper's sim config with `text` (a `disturbances { ... }` body, text format) merged in.
// `still`: no aerodynamics and no tilt in sight (a 10^4 s schedule), so that a level start at
// the hover throttle stays put for the whole episode.
SimParams WithDisturbances(const std::string& text, double motor_tau_s = -1, bool still = false) {
  config::SimConfig c = PaperConfig().sim();
  EXPECT_TRUE(google::protobuf::TextFormat::MergeFromString("disturbances { " + text + " }", &c))
      << text;
  if (motor_tau_s >= 0) c.mutable_motors()->set_time_constant_s(motor_tau_s);
  if (still) {
    c.mutable_aero()->set_air_density_kg_m3(0);
    c.mutable_episode()->set_tilt_duration_s(1e4);
  }
  return MakeParams(c);
}

const char* const kAllOn = testing::kAllDisturbances;

std::vector<double> Hover(const BatchEnv& env) {
  return std::vector<double>(static_cast<size_t>(env.num_envs()) * kActDim,
                             env.params().hover_action());
}

// ---- Dryden turbulence -----------------------------------------------------------------------

// Moderate turbulence (W20 = 30 kt) at h = 5 m, V = 10 m/s, sampled at 50 Hz.
Dryden Moderate() { return MakeDryden(30 * 0.514444, 5.0, 10.0, 0.02); }

// n samples of axis `ax`, from its stationary distribution on.
std::vector<double> Series(const Dryden& d, int ax, size_t n, uint64_t seed) {
  random::EpisodeRng rng(seed, 0, kStreamTurbulence);
  const DrydenAxis& a = d.axis[ax];
  double x[2];
  const double n0 = rng.Normal(), n1 = rng.Normal();
  x[0] = a.p0[0][0] * n0;
  x[1] = a.p0[1][0] * n0 + a.p0[1][1] * n1;
  std::vector<double> y(n);
  for (size_t k = 0; k < n; ++k) {
    const double m0 = rng.Normal(), m1 = a.order == 2 ? rng.Normal() : 0.0;
    y[k] = DrydenStep(a, x, m0, m1);
  }
  return y;
}

TEST(Dryden, IntensitiesAndScaleLengthsAreMilF8785cLowAltitude) {
  const Dryden d = Moderate();
  // h = 16.40 ft: sigma_w = 0.1 W20 = 1.5433 m/s, sigma_u = sigma_v = sigma_w / 0.19050^0.4,
  // L_u = L_v = 16.40 ft / 0.19050^1.2 = 36.567 m, L_w = h = 5 m.
  EXPECT_NEAR(d.axis[2].sigma, 1.543332, 1e-5);
  EXPECT_NEAR(d.axis[0].sigma, 2.995717, 1e-5);
  EXPECT_NEAR(d.axis[1].sigma, 2.995717, 1e-5);
  EXPECT_NEAR(d.axis[0].length_m, 36.5674, 1e-3);
  EXPECT_NEAR(d.axis[1].length_m, 36.5674, 1e-3);
  EXPECT_NEAR(d.axis[2].length_m, 5.0, 1e-9);
  config::Turbulence t;
  t.set_intensity(config::TURBULENCE_LIGHT);
  EXPECT_NEAR(TurbulenceW20(t), 7.7167, 1e-3);
  t.set_intensity(config::TURBULENCE_SEVERE);
  EXPECT_NEAR(TurbulenceW20(t), 23.150, 1e-3);
  t.set_intensity(config::TURBULENCE_BY_WIND_SPEED);
  t.set_wind_speed_at_6m_m_s(4.5);
  EXPECT_EQ(TurbulenceW20(t), 4.5);
}

// Variance and autocorrelation against the model's, R_u(tau) = sigma^2 exp(-V tau / L) and
// R_v(tau) = sigma^2 (1 - V tau / (2 L)) exp(-V tau / L), over 2^21 samples (11.6 h). The
// tolerances are about four standard errors: u has about N dt / (2 L / V) = 5700 independent
// samples (variance +-1.9 %).
TEST(Dryden, VarianceAndAutocorrelationMatchTheModel) {
  const Dryden d = Moderate();
  const size_t n = size_t{1} << 21;
  for (int ax = 0; ax < 3; ++ax) {
    SCOPED_TRACE("axis " + std::to_string(ax));
    const std::vector<double> y = Series(d, ax, n, 7);
    const DrydenAxis& a = d.axis[ax];
    const double s2 = a.sigma * a.sigma;
    double mean = 0;
    for (double v : y) mean += v;
    mean /= n;
    EXPECT_LT(std::abs(mean), 0.08 * a.sigma);
    for (double tau : {0.0, 0.1, 0.5, 1.0, 2.0}) {
      const size_t lag = static_cast<size_t>(std::lround(tau / d.dt_s));
      double r = 0;
      for (size_t k = 0; k + lag < n; ++k) r += y[k] * y[k + lag];
      r /= static_cast<double>(n - lag);
      const double x = d.airspeed_m_s * tau / a.length_m;
      const double model = a.order == 1 ? s2 * std::exp(-x) : s2 * (1 - x / 2) * std::exp(-x);
      EXPECT_NEAR(r / s2, model / s2, 0.08) << "lag " << tau << " s";
    }
  }
}

// In-place radix-2 FFT.
void Fft(std::vector<std::complex<double>>& a) {
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2 * kPi / static_cast<double>(len));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1;
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
}

// One-sided power spectral densities (per Hz) by Welch's method: Hann-windowed segments of 16384
// samples (328 s), half overlapping, over 2^21 samples, averaged in bands of a third of an octave
// from 0.05 Hz to 5 Hz, against the model's S(f) = 2 pi Phi(2 pi f) averaged over the same bins.
// 255 segments and >= 4 bins per band give a standard error below 4 %; up to 5 Hz aliasing of
// the 50 Hz sampling adds < 3 %.
TEST(Dryden, SpectraMatchTheModel) {
  const Dryden d = Moderate();
  const size_t n = size_t{1} << 21, seg = 16384;
  const double fs = 1.0 / d.dt_s;
  std::vector<double> window(seg);
  double wsum2 = 0;
  for (size_t k = 0; k < seg; ++k) {
    window[k] = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(k) / seg);
    wsum2 += window[k] * window[k];
  }
  for (int ax = 0; ax < 3; ++ax) {
    const std::vector<double> y = Series(d, ax, n, 11);
    std::vector<double> psd(seg / 2 + 1, 0.0);
    int segments = 0;
    for (size_t start = 0; start + seg <= n; start += seg / 2, ++segments) {
      std::vector<std::complex<double>> buf(seg);
      for (size_t k = 0; k < seg; ++k) buf[k] = y[start + k] * window[k];
      Fft(buf);
      for (size_t k = 0; k <= seg / 2; ++k) {
        const double scale = (k == 0 || k == seg / 2) ? 1.0 : 2.0;
        psd[k] += scale * std::norm(buf[k]) / (fs * wsum2);
      }
    }
    for (double& v : psd) v /= segments;
    for (double f_lo = 0.05; f_lo < 5.0; f_lo *= std::pow(2.0, 1.0 / 3)) {
      const double f_hi = f_lo * std::pow(2.0, 1.0 / 3);
      double measured = 0, model = 0;
      int bins = 0;
      for (size_t k = 1; k < seg / 2; ++k) {
        const double f = static_cast<double>(k) * fs / seg;
        if (f < f_lo || f >= f_hi) continue;
        measured += psd[k];
        model += 2 * kPi * DrydenPsd(d.axis[ax], d.airspeed_m_s, 2 * kPi * f);
        ++bins;
      }
      ASSERT_GE(bins, 4);
      EXPECT_NEAR(measured / model, 1.0, 0.12)
          << "axis " << ax << ", " << f_lo << "-" << f_hi << " Hz";
    }
  }
}

TEST(StdNormal, HasUnitVarianceAndGaussianQuantiles) {
  random::EpisodeRng rng(3, 0);
  const int n = 1 << 20;
  double s1 = 0, s2 = 0, s4 = 0;
  int beyond1 = 0, beyond2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = rng.Normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    beyond1 += std::abs(x) > 1;
    beyond2 += std::abs(x) > 2;
  }
  EXPECT_NEAR(s1 / n, 0, 0.005);
  EXPECT_NEAR(s2 / n, 1, 0.005);
  EXPECT_NEAR(s4 / n, 3, 0.05);  // kurtosis of a Gaussian (the tails stop at 3.7 sigma)
  EXPECT_NEAR(static_cast<double>(beyond1) / n, 0.3173, 0.002);
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.001);
}

// ---- In the simulator ------------------------------------------------------------------------

// The turbulence is fully developed at an episode's first step (stationary start): its spread
// over 4000 episodes is sigma already at step 0, and still at step 100.
TEST(DisturbedEnv, TurbulenceIsStationaryFromTheFirstStep) {
  const SimParams p = WithDisturbances(
      "turbulence { intensity: TURBULENCE_MODERATE wind_speed_at_6m_m_s: 0 }", -1, true);
  BatchEnv env(p,
               {.num_envs = 4000, .seed = 2, .auto_reset = false, .initial = InitialMode::kLevel});
  const Dryden& d = env.disturbances().dryden();
  StepResult r;
  const std::vector<double> a = Hover(env);
  for (int t = 0; t <= 100; ++t) {
    env.Step(a.data(), &r);
    if (t != 0 && t != 100) continue;
    for (int ax = 0; ax < 3; ++ax) {
      double s2 = 0;
      int n = 0;
      for (int i = 0; i < env.num_envs(); ++i) {
        ASSERT_TRUE(env.active(i));
        s2 += env.wind_W(i)[ax] * env.wind_W(i)[ax];
        ++n;
      }
      EXPECT_NEAR(std::sqrt(s2 / n) / d.axis[ax].sigma, 1.0, 0.06)
          << "step " << t << " axis " << ax;
    }
  }
}

// The aerodynamics see the air-relative velocity: one step in turbulence is the same step in a
// steady wind equal to the turbulence of that step.
TEST(DisturbedEnv, TurbulenceActsAsTheWindOfItsStep) {
  const SimParams p =
      WithDisturbances("turbulence { intensity: TURBULENCE_SEVERE wind_speed_at_6m_m_s: 0 }");
  BatchEnv env(p, {.num_envs = 5, .seed = 4});
  StepResult r;
  const std::vector<double> a = Hover(env);
  env.Step(a.data(), &r);
  for (int i = 0; i < 5; ++i) {
    const std::array<double, 3> w = env.wind_W(i);
    EXPECT_GT(std::abs(w[0]), 1e-3);
    SimParams steady = MakeParams(PaperConfig().sim());
    steady.wind_W_m_s = {w[0], w[1], w[2]};
    BatchEnv ref(steady, {.num_envs = 5, .seed = 4});
    StepResult r2;
    ref.Step(a.data(), &r2);
    const State<double> x = env.state(i), y = ref.state(i);
    for (int k = 0; k < kStateSize; ++k) EXPECT_NEAR(x[k], y[k], 1e-12) << "state " << k;
  }
}

TEST(DisturbedEnv, RandomisedParametersStayInTheirRangesAndUseThem) {
  const SimParams p = WithDisturbances(kAllOn);
  const int n = 4000;
  BatchEnv env(p, {.num_envs = n, .seed = 9});
  const double m0 = p.mass_kg, lx0 = p.lx_m, ly0 = p.ly_m, tau0 = p.motor_tau_s;
  const double episode_s = p.step_limit * p.dt_s;
  std::set<config::TiltSchedule> schedules;
  double lo_mass = 1e9, hi_mass = 0, lo_wb = 1e9, hi_wb = 0;
  int failures = 0, gusts = 0;
  double bias_s2 = 0;
  const std::array<double, 12> nominal_aero = {p.aero.cl0(),
                                               p.aero.cl_alpha_per_rad(),
                                               p.aero.cl_q(),
                                               p.aero.cd0(),
                                               p.aero.cm0(),
                                               p.aero.cm_alpha_per_rad(),
                                               p.aero.cm_q(),
                                               p.aero.cy_beta_per_rad(),
                                               p.aero.cl_beta_per_rad(),
                                               p.aero.cn_beta_per_rad(),
                                               p.aero.cl_p(),
                                               p.aero.cn_r()};
  for (int i = 0; i < n; ++i) {
    const EpisodeDraw e = env.draw(i);
    ASSERT_GE(e.mass_kg, 0.7 * m0);
    ASSERT_LE(e.mass_kg, 1.3 * m0);
    lo_mass = std::min(lo_mass, e.mass_kg / m0);
    hi_mass = std::max(hi_mass, e.mass_kg / m0);
    for (int k = 0; k < 3; ++k) {
      const double j0 = p.inertia_kg_m2(k, k);
      ASSERT_GE(e.inertia_diag_kg_m2[k], 0.8 * j0 - 1e-15);
      ASSERT_LE(e.inertia_diag_kg_m2[k], 1.2 * j0 + 1e-15);
      ASSERT_LE(std::abs(e.cg_offset_m[k]), 0.02);
    }
    const double wb = e.lx_m / lx0;
    ASSERT_NEAR(e.ly_m / ly0, wb, 1e-12);  // lx and ly scale together
    ASSERT_GE(wb, 0.7 - 1e-12);
    ASSERT_LE(wb, 1.5 + 1e-12);
    lo_wb = std::min(lo_wb, wb);
    hi_wb = std::max(hi_wb, wb);
    for (int k = 0; k < 12; ++k) {
      ASSERT_LE(std::abs(e.aero[k] - nominal_aero[k]), 0.2 * std::abs(nominal_aero[k]) + 1e-15)
          << "coefficient " << k;
    }
    for (int m = 0; m < 4; ++m) {
      ASSERT_GE(e.thrust_gain[m], 0.95);
      ASSERT_LE(e.thrust_gain[m], 1.05);
      ASSERT_GE(e.time_constant_s[m], 0.8 * tau0 - 1e-15);
      ASSERT_LE(e.time_constant_s[m], 1.2 * tau0 + 1e-15);
    }
    if (e.failed_motor >= 0) {
      ++failures;
      ASSERT_LT(e.failed_motor, 4);
      ASSERT_GE(e.failure_efficiency, 0.5);
      ASSERT_LE(e.failure_efficiency, 1.0);
      ASSERT_GE(e.failure_step, 0);
      ASSERT_LT(e.failure_step, p.step_limit);
    }
    if (e.gust) {
      ++gusts;
      ASSERT_GE(e.gust_start_s, 0);
      ASSERT_LT(e.gust_start_s, episode_s);
      ASSERT_GE(e.gust_duration_s, 0.5);
      ASSERT_LE(e.gust_duration_s, 2.0);
      double norm = 0;
      for (double c : e.gust_direction) norm += c * c;
      ASSERT_NEAR(norm, 1.0, 1e-12);
    }
    bias_s2 += e.obs_bias[5] * e.obs_bias[5];
    ASSERT_EQ(e.obs_bias[11], 0.0);  // the tilt angle is known exactly
    schedules.insert(e.tilt_schedule);
  }
  EXPECT_LT(lo_mass, 0.71);
  EXPECT_GT(hi_mass, 1.29);
  EXPECT_LT(lo_wb, 0.71);
  EXPECT_GT(hi_wb, 1.49);
  EXPECT_EQ(schedules.size(), 4u);
  // Binomial(4000, 0.5): standard deviation 32.
  EXPECT_NEAR(failures, 2000, 150);
  EXPECT_NEAR(gusts, 2000, 150);
  EXPECT_NEAR(std::sqrt(bias_s2 / n), 0.01, 0.001);
}

// With everything on, an episode is still a pure function of (seed, episode id): the same
// episode on another instance of another batch size gives the same observations.
TEST(DisturbedEnv, AnEpisodeIsAPureFunctionOfSeedAndEpisodeId) {
  const SimParams p = WithDisturbances(kAllOn);
  BatchEnv big(p, {.num_envs = 40, .seed = 5, .auto_reset = false});
  BatchEnv small(p, {.num_envs = 3, .seed = 5, .auto_reset = false});
  small.Reset(1, 37);  // big's instance 37 starts episode 37
  StepResult r1, r2;
  std::vector<double> a1 = Hover(big), a2 = Hover(small);
  int compared = 0;
  for (int t = 0; t < 150; ++t) {
    for (int m = 0; m < kActDim; ++m) {
      const double v = 0.1 * std::sin(0.2 * t + m);
      a1[37 * kActDim + m] += v;
      a2[1 * kActDim + m] += v;
    }
    big.Step(a1.data(), &r1);
    small.Step(a2.data(), &r2);
    if (!big.active(37)) break;
    for (int k = 0; k < kObsDim; ++k) {
      ASSERT_EQ(big.observations()[37 * kObsDim + k], small.observations()[1 * kObsDim + k])
          << "step " << t << " component " << k;
    }
    ++compared;
  }
  // The episode flies long enough for the comparison to mean something (43 steps under these
  // actions), and both batches end it at the same step.
  EXPECT_GE(compared, 40);
  EXPECT_EQ(big.active(37), small.active(1));
}

// Switching a part on leaves what the other parts draw alone.
TEST(DisturbedEnv, SwitchingOnePartOnChangesNoOtherPartsDraws) {
  const std::string randomisation =
      "randomisation { mass_scale_min: 0.7 mass_scale_max: 1.3 inertia_scale_min: 0.8 "
      "inertia_scale_max: 1.2 wheelbase_scale_min: 0.7 wheelbase_scale_max: 1.5 "
      "cg_offset_max_m: 0.02 aero_scale_max_fraction: 0.2 random_tilt_schedule: true }";
  BatchEnv alone(WithDisturbances(randomisation), {.num_envs = 50, .seed = 8});
  BatchEnv all(WithDisturbances(kAllOn), {.num_envs = 50, .seed = 8});
  for (int i = 0; i < 50; ++i) {
    const EpisodeDraw a = alone.draw(i), b = all.draw(i);
    EXPECT_EQ(a.mass_kg, b.mass_kg);
    EXPECT_EQ(a.lx_m, b.lx_m);
    EXPECT_EQ(a.aero, b.aero);
    EXPECT_EQ(a.cg_offset_m, b.cg_offset_m);
    EXPECT_EQ(a.tilt_schedule, b.tilt_schedule);
    // and the initial state too
    EXPECT_EQ(alone.state(i), all.state(i));
  }
}

// A nominal episode (nominal_episode_fraction) flies as the simulation without disturbances flies
// the same episode, and the other episodes draw what they draw without the share.
TEST(DisturbedEnv, ANominalEpisodeFliesAsWithoutDisturbances) {
  const std::string share = " nominal_episode_fraction: 0.4";
  BatchEnv mixed(WithDisturbances(kAllOn + share),
                 {.num_envs = 64, .seed = 11, .auto_reset = false});
  BatchEnv all(WithDisturbances(kAllOn), {.num_envs = 64, .seed = 11, .auto_reset = false});
  BatchEnv none(MakeParams(PaperConfig().sim()), {.num_envs = 64, .seed = 11, .auto_reset = false});
  int nominal = 0;
  for (int i = 0; i < 64; ++i) {
    const EpisodeDraw m = mixed.draw(i), a = all.draw(i);
    if (m.nominal) {
      ++nominal;
      EXPECT_EQ(m.mass_kg, none.draw(i).mass_kg) << i;
      EXPECT_EQ(m.failed_motor, -1) << i;
      EXPECT_FALSE(m.gust) << i;
      EXPECT_EQ(m.tilt_schedule, config::TILT_LINEAR) << i;
      for (double b : m.obs_bias) EXPECT_EQ(b, 0.0) << i;
      EXPECT_EQ(mixed.state(i), none.state(i)) << i;  // the motors at the nominal hover thrust
    } else {
      EXPECT_EQ(m.mass_kg, a.mass_kg) << i;
      EXPECT_EQ(m.failed_motor, a.failed_motor) << i;
      EXPECT_EQ(m.failure_step, a.failure_step) << i;
      EXPECT_EQ(m.gust, a.gust) << i;
      EXPECT_EQ(m.obs_bias, a.obs_bias) << i;
      EXPECT_EQ(m.tilt_schedule, a.tilt_schedule) << i;
      EXPECT_EQ(mixed.state(i), all.state(i)) << i;
    }
  }
  // A share of 0.4 of 64 episodes: 25.6 expected, 3.9 standard deviations either side.
  EXPECT_GE(nominal, 10);
  EXPECT_LE(nominal, 41);
  std::vector<double> am = Hover(mixed), an = Hover(none), aa = Hover(all);
  StepResult rm, rn, ra;
  int compared = 0, differed = 0;
  for (int t = 0; t < 200; ++t) {
    for (int i = 0; i < 64; ++i) {
      for (int m = 0; m < kActDim; ++m) {
        const double v = 0.05 * std::sin(0.1 * t + m + i);
        am[i * kActDim + m] = an[i * kActDim + m] = aa[i * kActDim + m] =
            mixed.params().hover_action() + v;
      }
    }
    mixed.Step(am.data(), &rm);
    none.Step(an.data(), &rn);
    all.Step(aa.data(), &ra);
    for (int i = 0; i < 64; ++i) {
      if (!mixed.draw(i).nominal) continue;
      ASSERT_EQ(mixed.active(i), none.active(i)) << "step " << t << " instance " << i;
      if (!mixed.active(i)) continue;
      for (int k = 0; k < kObsDim; ++k) {
        ASSERT_EQ(mixed.observations()[i * kObsDim + k], none.observations()[i * kObsDim + k])
            << "step " << t << " instance " << i << " component " << k;
      }
      ASSERT_EQ(rm.reward[i], rn.reward[i]) << "step " << t << " instance " << i;
      differed += all.active(i) &&
                  all.observations()[i * kObsDim + 4] != mixed.observations()[i * kObsDim + 4];
      ++compared;
    }
  }
  EXPECT_GE(compared, 20 * nominal);
  // The same episodes without the share are disturbed: the comparison can tell.
  EXPECT_GE(differed, compared / 4);
}

// Sensor noise: the observation minus the true one has the bias as its mean over an episode and
// the noise's standard deviation; with a delay it is the true observation of k steps ago.
TEST(DisturbedEnv, SensorNoiseHasItsBiasSpreadAndDelay) {
  {
    const SimParams p = WithDisturbances(
        "sensor_noise { position_noise_m: 0 position_bias_m: 0 velocity_noise_m_s: 0 "
        "velocity_bias_m_s: 0 attitude_noise_rad: 0.02 attitude_bias_rad: 0.05 "
        "rate_noise_rad_s: 0 rate_bias_rad_s: 0 delay_steps: 0 }",
        -1, true);
    BatchEnv env(p,
                 {.num_envs = 1, .seed = 3, .auto_reset = false, .initial = InitialMode::kLevel});
    const double bias = env.draw(0).obs_bias[6];
    EXPECT_NE(bias, 0.0);
    StepResult r;
    const std::vector<double> a = Hover(env);
    double s1 = 0, s2 = 0;
    int n = 0;
    for (int t = 0; t < 150 && env.active(0); ++t) {
      env.Step(a.data(), &r);
      const double err = env.observations()[6] - env.snapshot(0).euler_rad.y();
      s1 += err;
      s2 += err * err;
      ++n;
      EXPECT_EQ(env.observations()[0], env.snapshot(0).position_W.y());  // no position noise
    }
    ASSERT_EQ(n, 150);
    const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
    EXPECT_NEAR(mean, bias, 4 * 0.02 / std::sqrt(n));
    EXPECT_NEAR(sd, 0.02, 0.004);
  }
  {
    const SimParams p = WithDisturbances(
        "sensor_noise { position_noise_m: 0 position_bias_m: 0 velocity_noise_m_s: 0 "
        "velocity_bias_m_s: 0 attitude_noise_rad: 0 attitude_bias_rad: 0 "
        "rate_noise_rad_s: 0 rate_bias_rad_s: 0 delay_steps: 3 }");
    BatchEnv env(p, {.num_envs = 1, .seed = 3, .auto_reset = false});
    // The same episode without the sensor section: its observations are the true ones.
    BatchEnv twin(MakeParams(PaperConfig().sim()), {.num_envs = 1, .seed = 3, .auto_reset = false});
    std::vector<std::vector<double>> truth;
    truth.emplace_back(twin.observations(), twin.observations() + kObsDim);
    StepResult r, r2;
    const std::vector<double> a = Hover(env);
    for (int t = 1; t <= 30 && env.active(0); ++t) {
      env.Step(a.data(), &r);
      twin.Step(a.data(), &r2);
      truth.emplace_back(twin.observations(), twin.observations() + kObsDim);
      const auto& expected = truth[std::max(0, t - 3)];
      for (int k = 0; k < kObsDim; ++k) ASSERT_EQ(env.observations()[k], expected[k]) << t;
    }
    EXPECT_NE(truth[30][6], truth[27][6]);  // the delay is seen
  }
}

// With instant motors the thrust is the command: a failed motor's drops to the efficiency's
// share at its step; a quantised throttle is rounded to its levels; a scattered motor's is scaled.
TEST(DisturbedEnv, ActuatorsFailQuantiseAndScatter) {
  {
    const SimParams p = WithDisturbances(
        "actuators { thrust_scatter: 0 time_constant_scatter: 0 failure_probability: 1 "
        "failure_efficiency_min: 0.6 failure_efficiency_max: 0.6 throttle_levels: 0 }",
        0.0);
    BatchEnv env(p,
                 {.num_envs = 1, .seed = 12, .auto_reset = false, .initial = InitialMode::kLevel});
    const EpisodeDraw e = env.draw(0);
    ASSERT_GE(e.failed_motor, 0);
    const std::vector<double> a(kActDim, 0.2);
    const double cmd = 1.2 * 0.5 * p.max_thrust_n;
    StepResult r;
    for (int t = 0; t < p.step_limit && env.active(0); ++t) {
      env.Step(a.data(), &r);
      const Snapshot s = env.snapshot(0);
      for (int m = 0; m < 4; ++m) {
        const double expected = (m == e.failed_motor && t >= e.failure_step) ? 0.6 * cmd : cmd;
        ASSERT_NEAR(s.thrust_n[m], expected, 1e-12) << "step " << t << " motor " << m;
      }
    }
  }
  {
    const SimParams p = WithDisturbances(
        "actuators { thrust_scatter: 0 time_constant_scatter: 0 failure_probability: 0 "
        "failure_efficiency_min: 1 failure_efficiency_max: 1 throttle_levels: 5 }",
        0.0);
    BatchEnv env(p, {.num_envs = 1, .seed = 1});
    const std::vector<double> a = {0.1, 0.3, -0.8, 0.74};  // throttles 0.55, 0.65, 0.1, 0.87
    StepResult r;
    env.Step(a.data(), &r);
    const Snapshot s = env.snapshot(0);
    const double expected[4] = {0.5, 0.75, 0.0, 0.75};
    for (int m = 0; m < 4; ++m) EXPECT_NEAR(s.thrust_n[m], expected[m] * p.max_thrust_n, 1e-12);
    EXPECT_EQ(s.action[0], 0.1);  // the reward sees the policy's action
  }
  {
    const SimParams p = WithDisturbances(
        "actuators { thrust_scatter: 0.1 time_constant_scatter: 0 failure_probability: 0 "
        "failure_efficiency_min: 1 failure_efficiency_max: 1 throttle_levels: 0 }",
        0.0);
    BatchEnv env(p, {.num_envs = 1, .seed = 1});
    const std::vector<double> a(kActDim, 0.0);
    StepResult r;
    env.Step(a.data(), &r);
    const EpisodeDraw e = env.draw(0);
    for (int m = 0; m < 4; ++m) {
      EXPECT_NE(e.thrust_gain[m], 1.0);
      EXPECT_NEAR(env.snapshot(0).thrust_n[m], 0.5 * p.max_thrust_n * e.thrust_gain[m], 1e-12);
    }
  }
}

// A gust is 1 - cosine along its direction: the air's velocity at each step is
// U / 2 (1 - cos(2 pi (t - t0) / d)) times the direction, U at the middle and 0 outside.
TEST(DisturbedEnv, GustFollowsTheOneMinusCosineShape) {
  const SimParams p = WithDisturbances(
      "gusts { probability: 1 amplitude_m_s: 4 duration_min_s: 1 duration_max_s: 1.5 }");
  BatchEnv env(p, {.num_envs = 64, .seed = 6, .auto_reset = false, .initial = InitialMode::kLevel});
  StepResult r;
  const std::vector<double> a = Hover(env);
  double peak = 0;
  for (int t = 0; t < 60; ++t) {
    env.Step(a.data(), &r);
    for (int i = 0; i < env.num_envs(); ++i) {
      if (!env.active(i)) continue;
      const EpisodeDraw e = env.draw(i);
      const double s = t * p.dt_s - e.gust_start_s;
      const double v = (s >= 0 && s <= e.gust_duration_s)
                           ? 2.0 * (1 - std::cos(2 * kPi * s / e.gust_duration_s))
                           : 0.0;
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(env.wind_W(i)[k], v * e.gust_direction[k], 1e-12) << i << " " << t;
      }
      peak = std::max(peak, v);
    }
  }
  EXPECT_GT(peak, 3.9);
}

// A CoM offset d adds -d x F of the rotor and aerodynamic forces to the moment.
TEST(DisturbedEnv, CgOffsetAddsTheMomentOfTheForces) {
  const SimParams p = MakeParams(PaperConfig().sim());
  Model<double> m = NominalModel(p, 0.0);
  State<double> x{};
  x[kQw] = 1;
  x[kVx] = 6;
  x[kVz] = -0.5;
  for (int k = 0; k < 4; ++k) x[kT1 + k] = 4.0 + k;
  const Rotation<double> R = RotationFromQuaternion(1.0, 0.0, 0.0, 0.0);
  const double s = std::sin(0.3), c = std::cos(0.3);
  const Wrench<double> w0 = TotalWrench(p, m, x, R, s, c);
  m.has_cg_offset = true;
  m.cg_x = 0.01;
  m.cg_y = -0.02;
  m.cg_z = 0.005;
  const Wrench<double> w1 = TotalWrench(p, m, x, R, s, c);
  // Force without gravity (level: gravity is (0, 0, -m g) in B).
  const double fx = w0.force_B.x, fy = w0.force_B.y, fz = w0.force_B.z + p.mass_kg * p.gravity_m_s2;
  EXPECT_NEAR(w1.moment_B.x - w0.moment_B.x, -(m.cg_y * fz - m.cg_z * fy), 1e-12);
  EXPECT_NEAR(w1.moment_B.y - w0.moment_B.y, -(m.cg_z * fx - m.cg_x * fz), 1e-12);
  EXPECT_NEAR(w1.moment_B.z - w0.moment_B.z, -(m.cg_x * fy - m.cg_y * fx), 1e-12);
  EXPECT_EQ(w1.force_B.x, w0.force_B.x);
}

// Random schedules: each episode follows its own, and its observation's tilt is that schedule's.
TEST(DisturbedEnv, EachEpisodeFollowsItsTiltSchedule) {
  const SimParams p = WithDisturbances(
      "randomisation { mass_scale_min: 1 mass_scale_max: 1 inertia_scale_min: 1 "
      "inertia_scale_max: 1 wheelbase_scale_min: 1 wheelbase_scale_max: 1 cg_offset_max_m: 0 "
      "aero_scale_max_fraction: 0 random_tilt_schedule: true }");
  BatchEnv env(p, {.num_envs = 40, .seed = 2, .auto_reset = false, .initial = InitialMode::kLevel});
  StepResult r;
  const std::vector<double> a = Hover(env);
  for (int t = 1; t <= 60; ++t) {
    env.Step(a.data(), &r);
    for (int i = 0; i < 40; ++i) {
      if (!env.active(i)) continue;
      const double expected = TiltAngle(env.draw(i).tilt_schedule, t * p.dt_s, p.tilt_duration_s);
      ASSERT_NEAR(env.observations()[i * kObsDim + 11], expected, 1e-12);
    }
  }
}

}  // namespace
}  // namespace truav::sim
