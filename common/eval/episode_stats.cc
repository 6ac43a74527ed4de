#include "common/eval/episode_stats.h"

#include <algorithm>
#include <cmath>

#include "common/sim/success.h"

namespace truav::eval {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

sim::SuccessMisses<double> Misses(const config::Success& c, const config::Target& target,
                                  const sim::Snapshot& last) {
  const sim::Vec3<double> e{last.euler_rad.x(), last.euler_rad.y(), last.euler_rad.z()};
  return sim::MissedSuccessBounds(c, target, e, last.position_W.y(), last.position_W.z(),
                                  last.velocity_W.x());
}

}  // namespace

bool IsSuccess(const config::Success& c, const config::Target& target, int max_steps,
               bool terminated, const sim::Snapshot& last) {
  if (terminated || last.step < max_steps) return false;
  return Misses(c, target, last).any() == 0;
}

void EpisodeAccumulator::Clear() { *this = EpisodeAccumulator(); }

void EpisodeAccumulator::Add(const sim::Snapshot& s) {
  sum_euler2_ += s.euler_rad.squaredNorm();
  double abs_a = 0, jitter = 0, throttle = 0;
  for (int m = 0; m < sim::kActDim; ++m) {
    abs_a += std::abs(s.action[m]);
    throttle += 0.5 * (s.action[m] + 1.0);
    jitter += std::abs(s.action[m] - prev_a_[m]);
  }
  sum_abs_a_ += abs_a / sim::kActDim;
  sum_throttle_ += throttle / sim::kActDim;
  if (steps_ > 0) sum_jitter_ += jitter / sim::kActDim;
  prev_a_ = s.action;
  last_ = s;
  ++steps_;
}

EpisodeRecord EpisodeAccumulator::Finish(uint64_t episode_id, bool terminated,
                                         const sim::SimParams& p) const {
  EpisodeRecord r;
  r.episode_id = episode_id;
  r.terminated = terminated;
  r.length_steps = steps_;
  r.success = IsSuccess(p.success, p.episode.target(), p.step_limit, terminated, last_);
  for (int k = 0; k < 3; ++k) {
    r.final_euler_rad[k] = last_.euler_rad[k];
    r.final_position_m[k] = last_.position_W[k];
  }
  if (!terminated && last_.step >= p.step_limit) {
    const sim::SuccessMisses<double> m = Misses(p.success, p.episode.target(), last_);
    r.failed_attitude = m.attitude != 0;
    r.failed_altitude = m.altitude != 0;
    r.failed_lateral = m.lateral != 0;
    r.failed_speed = m.speed != 0;
  }
  r.final_speed_m_s = last_.velocity_W.x();
  r.final_altitude_error_m = last_.position_W.z() - p.episode.target().z_m();
  r.final_lateral_error_m = last_.position_W.y() - p.episode.target().y_m();
  const int n = std::max(steps_, 1);
  r.rms_attitude_error_rad = std::sqrt(sum_euler2_ / n);
  r.non_finite = !(last_.position_W.allFinite() && last_.velocity_W.allFinite() &&
                   last_.euler_rad.allFinite() && last_.rates_B.allFinite());
  r.mean_abs_action = sum_abs_a_ / n;
  r.mean_throttle = sum_throttle_ / n;
  r.mean_action_jitter = steps_ > 1 ? sum_jitter_ / (steps_ - 1) : 0.0;
  return r;
}

Stat MakeStat(const std::vector<double>& all) {
  Stat s;
  // A simulation that went non-finite ends its episode as a crash (counted in Summary.non_finite);
  // its NaN values are left out of the statistics rather than poisoning them.
  std::vector<double> xs;
  xs.reserve(all.size());
  for (double x : all) {
    if (std::isfinite(x)) xs.push_back(x);
  }
  if (xs.empty()) return s;
  double sum = 0, sum_abs = 0, max_abs = 0;
  for (double x : xs) {
    sum += x;
    sum_abs += std::abs(x);
    max_abs = std::max(max_abs, std::abs(x));
  }
  const double mean = sum / xs.size();
  double var = 0;
  for (double x : xs) var += (x - mean) * (x - mean);
  s.set_mean(mean);
  s.set_std(std::sqrt(var / xs.size()));
  s.set_mean_abs(sum_abs / xs.size());
  s.set_max_abs(max_abs);
  return s;
}

Summary Summarize(const std::vector<EpisodeRecord>& records) {
  Summary out;
  const size_t n = records.size();
  int non_finite = 0;
  int successes = 0, terminated = 0, f_att = 0, f_alt = 0, f_lat = 0, f_speed = 0;
  std::vector<std::vector<double>> v(11, std::vector<double>(n));
  for (size_t i = 0; i < n; ++i) {
    const EpisodeRecord& r = records[i];
    successes += r.success;
    terminated += r.terminated;
    v[0][i] = r.final_euler_rad[0] * kDeg;
    v[1][i] = r.final_euler_rad[1] * kDeg;
    v[2][i] = r.final_euler_rad[2] * kDeg;
    v[3][i] = r.final_speed_m_s;
    v[4][i] = r.final_altitude_error_m;
    v[5][i] = r.final_lateral_error_m;
    v[6][i] = r.rms_attitude_error_rad * kDeg;
    v[7][i] = r.mean_abs_action;
    v[8][i] = r.mean_action_jitter;
    v[9][i] = r.length_steps;
    v[10][i] = 0.5 * r.mean_action_jitter;
    f_att += r.failed_attitude;
    f_alt += r.failed_altitude;
    f_lat += r.failed_lateral;
    f_speed += r.failed_speed;
    non_finite += r.non_finite;
  }
  out.set_episodes(static_cast<int>(n));
  out.set_successes(successes);
  out.set_terminated(terminated);
  out.set_failed_attitude(f_att);
  out.set_failed_altitude(f_alt);
  out.set_failed_lateral(f_lat);
  out.set_failed_speed(f_speed);
  out.set_non_finite(non_finite);
  out.set_success_rate(n > 0 ? static_cast<double>(successes) / n : 0.0);
  *out.mutable_final_roll_deg() = MakeStat(v[0]);
  *out.mutable_final_pitch_deg() = MakeStat(v[1]);
  *out.mutable_final_yaw_deg() = MakeStat(v[2]);
  *out.mutable_final_speed_m_s() = MakeStat(v[3]);
  *out.mutable_final_altitude_error_m() = MakeStat(v[4]);
  *out.mutable_final_lateral_error_m() = MakeStat(v[5]);
  *out.mutable_rms_attitude_error_deg() = MakeStat(v[6]);
  *out.mutable_mean_abs_action() = MakeStat(v[7]);
  *out.mutable_mean_action_jitter() = MakeStat(v[8]);
  *out.mutable_episode_length_steps() = MakeStat(v[9]);
  *out.mutable_mean_throttle_jitter() = MakeStat(v[10]);
  return out;
}

}  // namespace truav::eval
