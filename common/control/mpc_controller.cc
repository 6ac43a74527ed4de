#include "common/control/mpc_controller.h"

#include <algorithm>
#include <cmath>

#include "common/random/rng.h"
#include "common/sim/success.h"

namespace truav::control {
namespace {

// The cost's scales and weights. Errors are divided by a scale and squared.
// Running attitude: a looser scale than the success bound (5 deg), so that the planner may bank
// or pitch to correct the position and speed, which it must do to meet the bound at the end.
constexpr double kRunningAttitudeScaleRad = 15.0 * 3.14159265358979323846 / 180.0;
// Position errors are taken this far ahead at the current velocity (y + tau vy, z + tau vz): a
// drift costs before it is a distance, and a correction counts while it starts.
constexpr double kLookAheadS = 1.0;
constexpr double kSpeedWeight = 10.0;          // shortfall below the speed profile (see below)
constexpr double kRateWeight = 0.01;           // per (rad/s)^2 of body rates
constexpr double kHorizonEndWeight = 5.0;      // the running cost at the horizon's last step
constexpr double kEpisodeEndWeight = 20.0;     // the errors at the episode's last step
constexpr double kMissedBoundCost = 200.0;     // per success bound missed there
constexpr double kCrashCost = 1e5;             // a crash ...
constexpr double kCrashCostPerStepLeft = 1e3;  // ... and each step it leaves unflown
// The forward speed the running cost asks for at a share s of the episode: the target speed x
// s^1, a steady ramp. A transition that falls behind it has too little wing lift once the rotors
// are down and ends nose-down in the ground (every crash of the ramp s^1.5 with weight 3); the
// tilt schedule, not the throttle, sets how fast it can follow early on.
constexpr double kSpeedProfileExponent = 1.0;

}  // namespace

MpcOptions MpcOptionsFromConfig(const config::Mpc& m) {
  MpcOptions o;
  o.samples = m.samples();
  o.horizon_steps = m.horizon_steps();
  o.iterations = m.iterations();
  o.temperature = m.temperature();
  o.noise_std = m.noise_std();
  o.knot_steps = m.knot_steps();
  o.replan_steps = m.replan_steps();
  o.seed = m.seed();
  return o;
}

MpcCost::MpcCost(const sim::SimParams& params) : p_(params) {}

MpcCost::Errors MpcCost::Measure(const sim::BatchEnv& env, int i, int step) const {
  const double* o = env.observations() + static_cast<size_t>(i) * sim::kObsDim;
  const sim::State<double> x = env.state(i);
  const sim::Rotation<double> R =
      sim::RotationFromQuaternion(x[sim::kQw], x[sim::kQx], x[sim::kQy], x[sim::kQz]);
  // v_W = R v_B.
  const double vx = R.r00 * x[sim::kVx] + R.r01 * x[sim::kVy] + R.r02 * x[sim::kVz];
  const double vy = R.r10 * x[sim::kVx] + R.r11 * x[sim::kVy] + R.r12 * x[sim::kVz];
  const double vz = R.r20 * x[sim::kVx] + R.r21 * x[sim::kVy] + R.r22 * x[sim::kVz];
  const auto& c = p_.success;
  const auto& target = p_.episode.target();
  const double y = o[0], z = o[1];
  const sim::Vec3<double> euler{o[5], o[6], o[7]};
  const double angle2 = euler.x * euler.x + euler.y * euler.y + euler.z * euler.z;
  const double speed_room = std::max(target.speed_m_s() - c.speed_min_m_s(), 0.1);
  auto sq = [](double v) { return v * v; };
  Errors e;
  e.attitude_end = angle2 / sq(c.euler_max_abs_rad());
  e.altitude_end = sq((z - target.z_m()) / c.z_max_dev_m());
  e.lateral_end = sq((y - target.y_m()) / c.y_max_abs_m());
  e.speed_end = sq(std::max(0.0, target.speed_m_s() - vx) / speed_room);
  e.attitude = angle2 / sq(kRunningAttitudeScaleRad);
  e.altitude = sq((z + kLookAheadS * vz - target.z_m()) / c.z_max_dev_m());
  e.lateral = sq((y + kLookAheadS * vy - target.y_m()) / c.y_max_abs_m());
  const double share = std::min(1.0, static_cast<double>(step) / p_.step_limit);
  const double v_ref = target.speed_m_s() * std::pow(share, kSpeedProfileExponent);
  e.speed = sq(std::max(0.0, v_ref - vx) / speed_room);
  e.rates = o[8] * o[8] + o[9] * o[9] + o[10] * o[10];
  const sim::SuccessMisses<double> miss = sim::MissedSuccessBounds(c, target, euler, y, z, vx);
  e.missed = static_cast<int>(miss.attitude + miss.altitude + miss.lateral + miss.speed);
  return e;
}

double MpcCost::Running(const sim::BatchEnv& env, int i, int step) const {
  const Errors e = Measure(env, i, step);
  return e.attitude + e.altitude + e.lateral + kSpeedWeight * e.speed + kRateWeight * e.rates;
}

double MpcCost::EpisodeEnd(const sim::BatchEnv& env, int i) const {
  const Errors e = Measure(env, i, p_.step_limit);
  return kEpisodeEndWeight * (e.attitude_end + e.altitude_end + e.lateral_end + e.speed_end) +
         kMissedBoundCost * e.missed;
}

double MpcCost::Crash(int steps_left) const {
  return kCrashCost + kCrashCostPerStepLeft * steps_left;
}

MpcController::MpcController(const sim::SimParams& params, const MpcOptions& options, int num_envs)
    : p_(params), o_(options), cost_(params) {
  p_.disturbances.Clear();
  cost_ = MpcCost(p_);
  sim::BatchEnv::Options env;
  env.num_envs = o_.samples;
  env.auto_reset = false;
  env.initial = sim::InitialMode::kLevel;
  model_ = std::make_unique<sim::BatchEnv>(p_, env);
  const int n = std::max(1, num_envs);
  plan_.assign(n, std::vector<double>(static_cast<size_t>(o_.horizon_steps) * sim::kActDim));
  flown_.assign(n, -1);
  candidates_.resize(static_cast<size_t>(o_.samples) * o_.horizon_steps * sim::kActDim);
  cost_sum_.resize(o_.samples);
  weights_.resize(o_.samples);
  step_actions_.resize(static_cast<size_t>(o_.samples) * sim::kActDim);
  was_active_.resize(o_.samples);
}

MpcController::~MpcController() = default;

void MpcController::Reset(int i) { flown_[i] = -1; }

void MpcController::Act(const sim::BatchEnv& env, double* actions) {
  const bool sensed = env.disturbances().changes_observations();
  for (int i = 0; i < env.num_envs(); ++i) {
    double* a = actions + static_cast<size_t>(i) * sim::kActDim;
    if (!env.active(i)) {
      std::fill(a, a + sim::kActDim, p_.hover_action());
      continue;
    }
    sim::InstanceState s = env.instance_state(i);
    if (sensed) {
      // With sensor noise the planner starts from what it observes, as the PID baseline flies
      // on it: position, velocity, attitude and rates (the motor thrusts stay the true ones).
      const double* o = env.observations() + static_cast<size_t>(i) * sim::kObsDim;
      s.x[sim::kPy] = o[0];
      s.x[sim::kPz] = o[1];
      s.x[sim::kVx] = o[2];
      s.x[sim::kVy] = o[3];
      s.x[sim::kVz] = o[4];
      const std::array<double, 4> q = sim::QuaternionFromEuler(o[5], o[6], o[7]);
      for (int k = 0; k < 4; ++k) s.x[sim::kQw + k] = q[k];
      s.x[sim::kWx] = o[8];
      s.x[sim::kWy] = o[9];
      s.x[sim::kWz] = o[10];
    }
    const auto act = ActOne(i, env.episode_id(i), s);
    std::copy(act.begin(), act.end(), a);
  }
}

std::array<double, sim::kActDim> MpcController::ActOne(int i, uint64_t episode_id,
                                                       const sim::InstanceState& start) {
  std::vector<double>& plan = plan_[i];
  const int H = o_.horizon_steps;
  if (flown_[i] < 0) {
    std::fill(plan.begin(), plan.end(), p_.hover_action());
    Plan(i, episode_id, start);
    flown_[i] = 0;
  } else if (flown_[i] >= o_.replan_steps) {
    // Warm start: the old plan shifted by the steps flown, its last action held.
    const int shift = flown_[i];
    for (int t = 0; t < H; ++t) {
      const int from = std::min(t + shift, H - 1);
      for (int m = 0; m < sim::kActDim; ++m) {
        plan[static_cast<size_t>(t) * sim::kActDim + m] =
            plan[static_cast<size_t>(from) * sim::kActDim + m];
      }
    }
    Plan(i, episode_id, start);
    flown_[i] = 0;
  }
  std::array<double, sim::kActDim> a;
  for (int m = 0; m < sim::kActDim; ++m) {
    a[m] = plan[static_cast<size_t>(flown_[i]) * sim::kActDim + m];
  }
  ++flown_[i];
  return a;
}

void MpcController::Plan(int i, uint64_t episode_id, const sim::InstanceState& start) {
  std::vector<double>& plan = plan_[i];
  const int n = o_.samples, A = sim::kActDim;
  const int h = std::min(o_.horizon_steps, p_.step_limit - start.step);
  if (h <= 0) return;
  const int ks = o_.knot_steps;
  const int knots = (h - 1) / ks + 2;  // knot j at step j * ks; the last at or beyond h - 1
  knots_.resize(static_cast<size_t>(knots) * A);
  random::Rng rng(random::DeriveSeed(o_.seed, episode_id, static_cast<uint64_t>(start.step)));
  for (int iter = 0; iter < o_.iterations; ++iter) {
    // Candidates: candidate 0 is the plan itself, the others the plan plus knot noise.
    for (int k = 0; k < n; ++k) {
      if (k == 0) {
        std::fill(knots_.begin(), knots_.end(), 0.0);
      } else {
        rng.FillNormal(knots_.data(), static_cast<int>(knots_.size()));
        for (double& v : knots_) v *= o_.noise_std;
      }
      for (int t = 0; t < h; ++t) {
        const int j = t / ks;
        const double f = static_cast<double>(t - j * ks) / ks;
        for (int m = 0; m < A; ++m) {
          const double noise = (1 - f) * knots_[j * A + m] + f * knots_[(j + 1) * A + m];
          candidates_[(static_cast<size_t>(k) * h + t) * A + m] =
              std::clamp(plan[static_cast<size_t>(t) * A + m] + noise, -1.0, 1.0);
        }
      }
    }
    // Rollouts on the nominal model.
    for (int k = 0; k < n; ++k) {
      model_->SetInstanceState(k, start);
      cost_sum_[k] = 0;
    }
    for (int t = 0; t < h; ++t) {
      for (int k = 0; k < n; ++k) {
        std::copy_n(&candidates_[(static_cast<size_t>(k) * h + t) * A], A, &step_actions_[k * A]);
        was_active_[k] = model_->active(k);
      }
      model_->Step(step_actions_.data(), &result_);
      for (int k = 0; k < n; ++k) {
        if (!was_active_[k]) continue;
        if (result_.terminated[k]) {
          cost_sum_[k] += cost_.Crash(p_.step_limit - start.step - t - 1);
          continue;
        }
        const double running = cost_.Running(*model_, k, start.step + t + 1);
        cost_sum_[k] += running;
        if (result_.truncated[k]) {
          cost_sum_[k] += cost_.EpisodeEnd(*model_, k);
        } else if (t == h - 1) {
          cost_sum_[k] += kHorizonEndWeight * running;
        }
      }
    }
    rollout_steps_ += static_cast<uint64_t>(n) * h;
    // MPPI: the plan moves to the candidates' mean weighted by exp(-(J - J_min) / lambda), lambda
    // the temperature in units of the costs' spread (median - min, robust to crashes).
    std::copy(cost_sum_.begin(), cost_sum_.end(), weights_.begin());
    std::nth_element(weights_.begin(), weights_.begin() + n / 2, weights_.end());
    const double median = weights_[n / 2];
    const double best = *std::min_element(cost_sum_.begin(), cost_sum_.end());
    const double lambda = o_.temperature * std::max(median - best, 1e-9);
    double total = 0;
    for (int k = 0; k < n; ++k) {
      weights_[k] = std::exp(-(cost_sum_[k] - best) / lambda);
      total += weights_[k];
    }
    for (int t = 0; t < h; ++t) {
      for (int m = 0; m < A; ++m) {
        double mean = 0;
        for (int k = 0; k < n; ++k) {
          mean += weights_[k] * candidates_[(static_cast<size_t>(k) * h + t) * A + m];
        }
        plan[static_cast<size_t>(t) * A + m] = mean / total;
      }
    }
  }
}

}  // namespace truav::control
