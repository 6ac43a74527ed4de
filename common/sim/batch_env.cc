#include "common/sim/batch_env.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "common/random/episode_rng.h"
#include "common/sim/success.h"
#include "common/sim/tilt.h"

namespace truav::sim {
namespace {

template <class T>
Vec3<T> BodyToWorld(const Rotation<T>& R, const T& x, const T& y, const T& z) {
  return {R.r00 * x + R.r01 * y + R.r02 * z, R.r10 * x + R.r11 * y + R.r12 * z,
          R.r20 * x + R.r21 * y + R.r22 * z};
}

}  // namespace

BatchEnv::BatchEnv(const SimParams& params, const Options& options)
    : p_(params),
      opt_(options),
      n_(std::max(1, options.num_envs)),
      cap_((n_ + kLanes - 1) / kLanes * kLanes),
      pool_(HardStartOptions{}, 0),
      dist_(p_, cap_) {
  x_.assign(static_cast<size_t>(kStateSize) * cap_, 0.0);
  prev_action_.assign(static_cast<size_t>(kActDim) * cap_, 0.0);
  step_.assign(cap_, 0);
  active_.assign(cap_, 0);
  episode_id_.assign(cap_, 0);
  missed_.assign(cap_, 0);
  obs_.assign(static_cast<size_t>(n_) * kObsDim, 0.0);
  const int halves = 2 * p_.substeps;
  const size_t len = static_cast<size_t>(p_.step_limit) * halves + 1;
  tilt_len_ = len;
  tilt_offset_.assign(cap_, 0);
  // With random schedules, the tables of Eq. 12's four in the order of their index.
  const std::vector<config::TiltSchedule> schedules =
      dist_.random_tilt() ? std::vector<config::TiltSchedule>(kRandomTiltSchedules.begin(),
                                                              kRandomTiltSchedules.end())
                          : std::vector<config::TiltSchedule>{p_.tilt_schedule};
  tilt_.resize(len * schedules.size());
  tilt_sin_.resize(tilt_.size());
  tilt_cos_.resize(tilt_.size());
  const double half_h = p_.dt_s / halves;
  for (size_t t = 0; t < schedules.size(); ++t) {
    for (size_t k = 0; k < len; ++k) {
      const size_t j = t * len + k;
      tilt_[j] = TiltAngle(schedules[t], static_cast<double>(k) * half_h, p_.tilt_duration_s);
      tilt_sin_[j] = std::sin(tilt_[j]);
      tilt_cos_[j] = std::cos(tilt_[j]);
    }
  }
  // Padding lanes hold a level hover state and are never active.
  for (int i = 0; i < cap_; ++i) {
    x_[kQw * cap_ + i] = 1.0;
    x_[kPz * cap_ + i] = p_.episode.target().z_m();
  }
  ResetAll();
}

void BatchEnv::ResetAll() {
  for (int i = 0; i < n_; ++i) Reset(i, static_cast<uint64_t>(i));
  next_episode_id_ = static_cast<uint64_t>(n_);
}

void BatchEnv::SetHardStarts(const HardStartOptions& options) {
  pool_ = StartPool(options, random::DeriveSeed(opt_.seed, 0x48617264, 0));
}

void BatchEnv::Reset(int i, uint64_t episode_id) {
  const auto& init = p_.episode.initial();
  const auto& target = p_.episode.target();
  double roll = 0, pitch = 0, yaw = 0, y = target.y_m(), z = target.z_m();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  dist_.Reset(i, opt_.seed, episode_id);
  tilt_offset_[i] = static_cast<size_t>(dist_.tilt_index(i)) * tilt_len_;
  if (opt_.initial == InitialMode::kRandom) {
    random::EpisodeRng rng(opt_.seed, episode_id, kStreamInitialState);
    const double c = initial_scale_;
    roll = c * init.euler_max_abs_rad() * rng.UniformSym();
    pitch = c * init.euler_max_abs_rad() * rng.UniformSym();
    yaw = c * init.euler_max_abs_rad() * rng.UniformSym();
    for (int k = 0; k < 3; ++k) v_W[k] = c * init.velocity_max_abs_m_s() * rng.UniformSym();
    y += c * init.y_max_abs_m() * rng.UniformSym();
    z += c * init.z_max_dev_m() * rng.UniformSym();
  }
  const std::array<double, 4> q = QuaternionFromEuler(roll, pitch, yaw);
  const Rotation<double> R = RotationFromQuaternion(q[0], q[1], q[2], q[3]);
  // v_B = R^T v_W.
  const double u = R.r00 * v_W.x() + R.r10 * v_W.y() + R.r20 * v_W.z();
  const double v = R.r01 * v_W.x() + R.r11 * v_W.y() + R.r21 * v_W.z();
  const double w = R.r02 * v_W.x() + R.r12 * v_W.y() + R.r22 * v_W.z();
  const double hover_n = dist_.hover_thrust_n(i);
  const State<double> s = {0.0,  y,   z,   u,   v,       w,       q[0],    q[1],   q[2],
                           q[3], 0.0, 0.0, 0.0, hover_n, hover_n, hover_n, hover_n};
  for (int k = 0; k < kStateSize; ++k) x_[k * cap_ + i] = s[k];
  for (int m = 0; m < kActDim; ++m) prev_action_[m * cap_ + i] = dist_.hover_action(i);
  step_[i] = 0;
  missed_[i] = 0;
  active_[i] = 1;
  episode_id_[i] = episode_id;
  WriteObservation(i);
}

State<double> BatchEnv::state(int i) const {
  State<double> s;
  for (int k = 0; k < kStateSize; ++k) s[k] = x_[k * cap_ + i];
  return s;
}

InstanceState BatchEnv::instance_state(int i) const {
  InstanceState s;
  s.x = state(i);
  s.step = step_[i];
  for (int m = 0; m < kActDim; ++m) s.prev_action[m] = prev_action_[m * cap_ + i];
  return s;
}

void BatchEnv::SetInstanceState(int i, const InstanceState& s) {
  assert(s.step >= 0 && s.step < p_.step_limit);
  for (int k = 0; k < kStateSize; ++k) x_[k * cap_ + i] = s.x[k];
  for (int m = 0; m < kActDim; ++m) prev_action_[m * cap_ + i] = s.prev_action[m];
  step_[i] = s.step;
  active_[i] = 1;
  WriteObservation(i);
}

void BatchEnv::WriteObservation(int i) {
  auto o = Observe(state(i), tilt_[TiltAt(i, static_cast<size_t>(step_[i]) * 2 * p_.substeps)]);
  dist_.Observe(i, o.data(), /*first=*/true);
  std::copy(o.begin(), o.end(), obs_.begin() + static_cast<size_t>(i) * kObsDim);
}

Snapshot BatchEnv::snapshot(int i) const {
  const State<double> x = state(i);
  const Rotation<double> R = RotationFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  const Vec3<double> vw = BodyToWorld(R, x[kVx], x[kVy], x[kVz]);
  const Vec3<double> e = EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  Snapshot s;
  s.step = step_[i];
  s.time_s = step_[i] * p_.dt_s;
  s.tilt_rad = tilt_[TiltAt(i, static_cast<size_t>(step_[i]) * 2 * p_.substeps)];
  s.position_W = {x[kPx], x[kPy], x[kPz]};
  s.velocity_W = {vw.x, vw.y, vw.z};
  s.velocity_B = {x[kVx], x[kVy], x[kVz]};
  s.euler_rad = {e.x, e.y, e.z};
  s.rates_B = {x[kWx], x[kWy], x[kWz]};
  for (int m = 0; m < 4; ++m) {
    s.thrust_n[m] = x[kT1 + m];
    s.action[m] = prev_action_[m * cap_ + i];
  }
  return s;
}

void BatchEnv::Step(const double* actions, StepResult* out) {
  out->reward.assign(n_, 0.0);
  out->reward_terms.assign(static_cast<size_t>(n_) * kRewardTerms, 0.0);
  out->terminated.assign(n_, 0);
  out->truncated.assign(n_, 0);
  out->final_obs.resize(static_cast<size_t>(n_) * kObsDim);
  for (int base = 0; base < cap_; base += kLanes) StepPacket(base, actions, out);
}

void BatchEnv::StepPacket(int base, const double* actions, StepResult* out) {
  const int halves = 2 * p_.substeps;
  const size_t last = tilt_len_ - 1;
  bool lane_active[kLanes];
  int lane_step[kLanes];
  bool any = false;
  for (int l = 0; l < kLanes; ++l) {
    lane_active[l] = base + l < n_ && active_[base + l];
    lane_step[l] = step_[base + l];
    any = any || lane_active[l];
  }
  if (!any) return;

  State<Packet> x;
  for (int k = 0; k < kStateSize; ++k) x[k] = Eigen::Map<const Packet>(&x_[k * cap_ + base]);
  std::array<Packet, 4> a, prev, cmd;
  for (int m = 0; m < kActDim; ++m) {
    prev[m] = Eigen::Map<const Packet>(&prev_action_[m * cap_ + base]);
    for (int l = 0; l < kLanes; ++l) {
      a[m][l] =
          lane_active[l] ? std::clamp(actions[(base + l) * kActDim + m], -1.0, 1.0) : prev[m][l];
    }
  }
  dist_.Commands(base, lane_step, a, &cmd);
  const Model<Packet>& model = dist_.PacketModel(base, lane_step, lane_active);

  const double h = p_.dt_s / p_.substeps;
  for (int j = 0; j < p_.substeps; ++j) {
    StageTilt<Packet> tilt;
    for (int l = 0; l < kLanes; ++l) {
      const size_t k0 = static_cast<size_t>(step_[base + l]) * halves + 2 * j;
      for (int st = 0; st < 3; ++st) {
        const size_t k = TiltAt(base + l, std::min(k0 + st, last));
        tilt.s[st][l] = tilt_sin_[k];
        tilt.c[st][l] = tilt_cos_[k];
      }
    }
    Rk4Step(p_, model, x, cmd, h, tilt);
  }

  // Observation and reward of the new state, vectorised.
  Packet tilt_now;
  for (int l = 0; l < kLanes; ++l) {
    tilt_now[l] =
        tilt_[TiltAt(base + l, std::min(static_cast<size_t>(step_[base + l] + 1) * halves, last))];
  }
  const Rotation<Packet> R = RotationFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  const Vec3<Packet> v_W = BodyToWorld(R, x[kVx], x[kVy], x[kVz]);
  RewardInput<Packet> in;
  in.y = x[kPy];
  in.z = x[kPz];
  in.vx_W = v_W.x;
  in.vy_W = v_W.y;
  in.vz_W = v_W.z;
  in.euler = EulerFromQuaternion(x[kQw], x[kQx], x[kQy], x[kQz]);
  in.p = x[kWx];
  in.q = x[kWy];
  in.r = x[kWz];
  in.tilt = tilt_now;
  in.action = a;
  in.prev_action = prev;
  if (p_.reward.k_transition_success() != 0) {
    for (int l = 0; l < kLanes; ++l) {
      in.transition_end[l] = step_[base + l] + 1 == p_.episode.max_steps() ? 1.0 : 0.0;
    }
  }
  const std::array<Packet, kRewardTerms> terms =
      RewardTerms(p_.reward, p_.episode.target(), p_.success, in);

  const auto& bounds = p_.episode.bounds();
  for (int l = 0; l < kLanes; ++l) {
    if (!lane_active[l]) continue;
    const int i = base + l;
    for (int k = 0; k < kStateSize; ++k) x_[k * cap_ + i] = x[k][l];
    for (int m = 0; m < kActDim; ++m) prev_action_[m * cap_ + i] = a[m][l];
    ++step_[i];
    double total = 0;
    for (int t = 0; t < kRewardTerms; ++t) {
      out->reward_terms[static_cast<size_t>(i) * kRewardTerms + t] = terms[t][l];
      total += terms[t][l];
    }
    double obs[kObsDim];
    sim::WriteObservation(x, in.euler, tilt_now, l, obs);
    dist_.Observe(i, obs, /*first=*/false);
    std::copy(obs, obs + kObsDim, obs_.begin() + static_cast<size_t>(i) * kObsDim);

    bool finite = std::isfinite(total);
    for (int k = 0; k < kStateSize && finite; ++k) finite = std::isfinite(x[k][l]);
    const double rate_max = bounds.body_rate_max_rad_s();
    const bool crashed = !finite || x[kPz][l] <= bounds.z_min_m() || x[kPz][l] > bounds.z_max_m() ||
                         std::abs(x[kPy][l]) > bounds.y_max_abs_m() ||
                         std::abs(in.euler.x[l]) > bounds.roll_pitch_max_abs_rad() ||
                         std::abs(in.euler.y[l]) > bounds.roll_pitch_max_abs_rad() ||
                         std::abs(x[kWx][l]) > rate_max || std::abs(x[kWy][l]) > rate_max ||
                         std::abs(x[kWz][l]) > rate_max;
    if (pool_.enabled() && step_[i] == p_.episode.max_steps()) {
      const Vec3<double> e{in.euler.x[l], in.euler.y[l], in.euler.z[l]};
      missed_[i] =
          MissedSuccessBounds(p_.success, p_.episode.target(), e, x[kPy][l], x[kPz][l], v_W.x[l])
              .any() != 0;
    }
    out->reward[i] = finite ? total : 0.0;
    out->terminated[i] = crashed;
    out->truncated[i] = !crashed && step_[i] >= p_.step_limit;
    if (crashed || out->truncated[i]) {
      std::copy(obs, obs + kObsDim, out->final_obs.begin() + static_cast<size_t>(i) * kObsDim);
      if (opt_.auto_reset) {
        uint64_t id = next_episode_id_;
        if (pool_.enabled()) {
          pool_.Finished(episode_id_[i], crashed || missed_[i] != 0);
          if (!pool_.TakeReplay(&id)) ++next_episode_id_;
        } else {
          ++next_episode_id_;
        }
        Reset(i, id);
      } else {
        active_[i] = 0;
      }
    }
  }
}

}  // namespace truav::sim
