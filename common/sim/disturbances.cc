#include "common/sim/disturbances.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace truav::sim {
namespace {

constexpr double kFootM = 0.3048;
constexpr double kKnotM_S = 0.514444;

// 2x2 helpers for the filter design.
using M2 = Eigen::Matrix2d;

M2 Cholesky(const M2& a) {
  M2 l = M2::Zero();
  l(0, 0) = std::sqrt(std::max(a(0, 0), 0.0));
  if (l(0, 0) > 0) l(1, 0) = a(1, 0) / l(0, 0);
  l(1, 1) = std::sqrt(std::max(a(1, 1) - l(1, 0) * l(1, 0), 0.0));
  return l;
}

DrydenAxis MakeAxis(int order, double sigma, double length_m, double airspeed, double dt) {
  DrydenAxis a;
  a.order = order;
  a.sigma = sigma;
  a.length_m = length_m;
  const double T = length_m / airspeed;
  const double e = std::exp(-dt / T);
  if (order == 1) {
    // Gauss-Markov: x' = e x + sqrt(1 - e^2) n keeps var(x) = 1; y = sigma x.
    a.phi[0][0] = e;
    a.l[0][0] = std::sqrt(1 - e * e);
    a.p0[0][0] = 1;
    a.c[0] = sigma;
    return a;
  }
  // (1 + sqrt(3) T s) / (1 + T s)^2 as two lags x1' = (xi - x1) / T, x2' = (x1 - x2) / T with the
  // output y = x2 + sqrt(3) T x2' = sqrt(3) x1 + (1 - sqrt(3)) x2. Exact discretisation:
  // Phi = e^(A dt) = e (1, 0; dt / T, 1), Qd = int_0^dt e^(A t) B B' e^(A' t) dt (B = (1 / T, 0)),
  // integrated by Simpson's rule.
  M2 phi;
  phi << e, 0, e * dt / T, e;
  M2 q = M2::Zero();
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double t = dt * k / n;
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    Eigen::Vector2d g(1.0 / T, t / (T * T));
    g *= std::exp(-t / T);
    q += w * g * g.transpose();
  }
  q *= dt / (3.0 * n);
  // Stationary covariance P = sum_k Phi^k Qd Phi'^k, by doubling.
  M2 p = q, ak = phi;
  for (int k = 0; k < 64; ++k) {
    p = p + ak * p * ak.transpose();
    ak = ak * ak;
  }
  Eigen::Vector2d c(std::sqrt(3.0), 1 - std::sqrt(3.0));
  c *= sigma / std::sqrt(c.dot(p * c));
  const M2 l = Cholesky(q), p0 = Cholesky(p);
  for (int i = 0; i < 2; ++i) {
    a.c[i] = c[i];
    for (int j = 0; j < 2; ++j) {
      a.phi[i][j] = phi(i, j);
      a.l[i][j] = l(i, j);
      a.p0[i][j] = p0(i, j);
    }
  }
  return a;
}

}  // namespace

Dryden MakeDryden(double w20_m_s, double altitude_m, double airspeed_m_s, double dt_s) {
  Dryden d;
  d.w20_m_s = w20_m_s;
  d.altitude_m = altitude_m;
  d.airspeed_m_s = airspeed_m_s;
  d.dt_s = dt_s;
  // MIL-F-8785C low altitude, h in feet (at least 10 ft, the model's lower limit).
  const double h_ft = std::max(altitude_m / kFootM, 10.0);
  const double k = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w20_m_s;
  const double sigma_uv = sigma_w / std::pow(k, 0.4);
  const double l_uv = h_ft / std::pow(k, 1.2) * kFootM;
  const double l_w = h_ft * kFootM;
  d.axis[0] = MakeAxis(1, sigma_uv, l_uv, airspeed_m_s, dt_s);
  d.axis[1] = MakeAxis(2, sigma_uv, l_uv, airspeed_m_s, dt_s);
  d.axis[2] = MakeAxis(2, sigma_w, l_w, airspeed_m_s, dt_s);
  return d;
}

double TurbulenceW20(const config::Turbulence& t) {
  switch (t.intensity()) {
    case config::TURBULENCE_LIGHT:
      return 15 * kKnotM_S;
    case config::TURBULENCE_MODERATE:
      return 30 * kKnotM_S;
    case config::TURBULENCE_SEVERE:
      return 45 * kKnotM_S;
    case config::TURBULENCE_BY_WIND_SPEED:
      return t.wind_speed_at_6m_m_s();
    default:
      return 0;
  }
}

double DrydenPsd(const DrydenAxis& a, double airspeed_m_s, double omega_rad_s) {
  const double x = a.length_m * omega_rad_s / airspeed_m_s;
  const double s2 = a.sigma * a.sigma;
  if (a.order == 1) return s2 * 2 * a.length_m / (kPi * airspeed_m_s) / (1 + x * x);
  return s2 * a.length_m / (kPi * airspeed_m_s) * (1 + 3 * x * x) / ((1 + x * x) * (1 + x * x));
}

double DrydenStep(const DrydenAxis& a, double x[2], double n0, double n1) {
  if (a.order == 1) {
    x[0] = a.phi[0][0] * x[0] + a.l[0][0] * n0;
    return a.c[0] * x[0];
  }
  const double x0 = a.phi[0][0] * x[0] + a.l[0][0] * n0;
  const double x1 = a.phi[1][0] * x[0] + a.phi[1][1] * x[1] + a.l[1][0] * n0 + a.l[1][1] * n1;
  x[0] = x0;
  x[1] = x1;
  return a.c[0] * x0 + a.c[1] * x1;
}

namespace {
// The nominal aerodynamic coefficients, in EpisodeDraw::aero's order.
std::array<double, 12> NominalAero(const config::Aero& a) {
  return {a.cl0(),
          a.cl_alpha_per_rad(),
          a.cl_q(),
          a.cd0(),
          a.cm0(),
          a.cm_alpha_per_rad(),
          a.cm_q(),
          a.cy_beta_per_rad(),
          a.cl_beta_per_rad(),
          a.cn_beta_per_rad(),
          a.cl_p(),
          a.cn_r()};
}
// The standard deviation of each observation component's noise (or bias): position for y, z,
// velocity for u, v, w, attitude for the Euler angles, rates for p, q, r; none for the tilt.
std::array<double, kObsDim> PerComponent(const config::SensorNoise& s, bool bias) {
  const double pos = bias ? s.position_bias_m() : s.position_noise_m();
  const double vel = bias ? s.velocity_bias_m_s() : s.velocity_noise_m_s();
  const double att = bias ? s.attitude_bias_rad() : s.attitude_noise_rad();
  const double rate = bias ? s.rate_bias_rad_s() : s.rate_noise_rad_s();
  return {pos, pos, vel, vel, vel, att, att, att, rate, rate, rate, 0.0};
}
}  // namespace

Disturbances::Disturbances(const SimParams& p, int lanes)
    : p_(p), d_(p.disturbances), lanes_(lanes) {
  nominal_ = NominalModel(p_, Packet::Zero().eval());
  const auto& r = d_.randomisation();
  const auto& act = d_.actuators();
  const auto& sn = d_.sensor_noise();
  turbulence_ = d_.has_turbulence() && TurbulenceW20(d_.turbulence()) > 0;
  gusts_ = d_.has_gusts() && d_.gusts().probability() > 0 && d_.gusts().amplitude_m_s() > 0;
  air_ = turbulence_ || gusts_;
  cg_ = d_.has_randomisation() && r.cg_offset_max_m() > 0;
  random_tilt_ = d_.has_randomisation() && r.random_tilt_schedule();
  model_per_lane_ =
      (d_.has_randomisation() &&
       (r.mass_scale_min() != 1 || r.mass_scale_max() != 1 || r.inertia_scale_min() != 1 ||
        r.inertia_scale_max() != 1 || r.wheelbase_scale_min() != 1 ||
        r.wheelbase_scale_max() != 1 || cg_ || r.aero_scale_max_fraction() > 0)) ||
      (d_.has_actuators() && act.time_constant_scatter() > 0 && p_.motor_tau_s > 0);
  commands_ = d_.has_actuators() && (act.thrust_scatter() > 0 || act.failure_probability() > 0 ||
                                     act.throttle_levels() > 0);
  delay_ = d_.has_sensor_noise() ? sn.delay_steps() : 0;
  observations_ =
      d_.has_sensor_noise() &&
      (delay_ > 0 || sn.position_noise_m() > 0 || sn.position_bias_m() > 0 ||
       sn.velocity_noise_m_s() > 0 || sn.velocity_bias_m_s() > 0 || sn.attitude_noise_rad() > 0 ||
       sn.attitude_bias_rad() > 0 || sn.rate_noise_rad_s() > 0 || sn.rate_bias_rad_s() > 0);
  if (turbulence_) {
    dryden_ = MakeDryden(TurbulenceW20(d_.turbulence()), p_.episode.target().z_m(),
                         p_.episode.target().speed_m_s(), p_.dt_s);
  }
  const size_t n = static_cast<size_t>(lanes);
  lane_.assign(static_cast<size_t>(kFields) * n, 0.0);
  mass_.assign(n, p_.mass_kg);
  tilt_index_.assign(n, 0);
  failed_motor_.assign(n, -1);
  failure_step_.assign(n, 0);
  failure_eff_.assign(n, 1.0);
  gust_.assign(n, 0);
  nominal_episode_.assign(n, 0);
  nominal_fraction_ = d_.nominal_episode_fraction();
  for (size_t k = 0; k < kRandomTiltSchedules.size(); ++k) {
    if (kRandomTiltSchedules[k] == p_.tilt_schedule) nominal_tilt_index_ = static_cast<int>(k);
  }
  gust_start_.assign(n, 0);
  gust_duration_.assign(n, 1);
  gust_amp_.assign(n, 0);
  gust_dir_.assign(3 * n, 0);
  turb_.assign(5 * n, 0);
  turb_rng_.assign(n, 0);
  noise_rng_.assign(n, 0);
  wind_.assign(3 * n, 0);
  for (int i = 0; i < lanes; ++i) {
    for (int k = 0; k < 3; ++k) wind_[k * n + i] = p_.wind_W_m_s[k];
  }
  bias_.assign(kObsDim * n, 0);
  delay_line_.assign(static_cast<size_t>(delay_ + 1) * kObsDim * n, 0);
  delay_head_.assign(n, 0);
  // Nominal per-lane fields: what a lane keeps where no part draws it, and for padding lanes.
  for (int i = 0; i < lanes; ++i) SetNominalLane(i);
}

void Disturbances::SetNominalLane(int i) {
  const std::array<double, 12> aero = NominalAero(p_.aero);
  at(kInvMass, i) = nominal_.inv_mass[0];
  at(kMg, i) = nominal_.mg[0];
  for (int k = 0; k < 9; ++k) {
    at(kJ + k, i) = nominal_.J[k / 3][k % 3][0];
    at(kJi + k, i) = nominal_.Ji[k / 3][k % 3][0];
  }
  at(kLx, i) = p_.lx_m;
  at(kLy, i) = p_.ly_m;
  for (int k = 0; k < 3; ++k) at(kCg + k, i) = 0.0;
  for (int k = 0; k < 12; ++k) at(kAero + k, i) = aero[k];
  for (int m = 0; m < 4; ++m) {
    at(kInvTau + m, i) = nominal_.inv_tau[m][0];
    at(kGain + m, i) = 1.0;
    at(kTau + m, i) = p_.motor_tau_s;
  }
  mass_[i] = p_.mass_kg;
}

void Disturbances::Reset(int i, uint64_t seed, uint64_t episode_id) {
  nominal_episode_[i] =
      nominal_fraction_ > 0 &&
      random::EpisodeRng(seed, episode_id, kStreamNominal).Uniform01() < nominal_fraction_;
  if (nominal_episode_[i]) {
    SetNominalLane(i);
    tilt_index_[i] = nominal_tilt_index_;
    failed_motor_[i] = -1;
    gust_[i] = 0;
    std::fill_n(&bias_[static_cast<size_t>(i) * kObsDim], kObsDim, 0.0);
    return;
  }
  const double episode_s = p_.step_limit * p_.dt_s;
  const std::array<double, 12> aero = NominalAero(p_.aero);
  // Randomisation: always every draw, in this order, so that ranges do not shift the streams.
  if (d_.has_randomisation()) {
    const auto& r = d_.randomisation();
    random::EpisodeRng rng(seed, episode_id, kStreamRandomisation);
    const double mass = p_.mass_kg * rng.Uniform(r.mass_scale_min(), r.mass_scale_max());
    Eigen::Matrix3d J = p_.inertia_kg_m2;
    for (int k = 0; k < 3; ++k)
      J(k, k) *= rng.Uniform(r.inertia_scale_min(), r.inertia_scale_max());
    const double wheelbase = rng.Uniform(r.wheelbase_scale_min(), r.wheelbase_scale_max());
    double cg[3];
    for (double& v : cg) v = r.cg_offset_max_m() * rng.UniformSym();
    double coeff[12];
    for (int k = 0; k < 12; ++k) {
      coeff[k] = aero[k] * (1 + r.aero_scale_max_fraction() * rng.UniformSym());
    }
    const int schedule = static_cast<int>(rng.Next() >> 62);  // 0..3
    if (model_per_lane_) {
      mass_[i] = mass;
      at(kInvMass, i) = 1.0 / mass;
      at(kMg, i) = mass * p_.gravity_m_s2;
      const Eigen::Matrix3d Ji = J.inverse();
      for (int k = 0; k < 9; ++k) {
        at(kJ + k, i) = J(k / 3, k % 3);
        at(kJi + k, i) = Ji(k / 3, k % 3);
      }
      at(kLx, i) = p_.lx_m * wheelbase;
      at(kLy, i) = p_.ly_m * wheelbase;
      for (int k = 0; k < 3; ++k) at(kCg + k, i) = cg[k];
      for (int k = 0; k < 12; ++k) at(kAero + k, i) = coeff[k];
    }
    tilt_index_[i] = schedule;
  }
  if (d_.has_actuators()) {
    const auto& a = d_.actuators();
    random::EpisodeRng rng(seed, episode_id, kStreamActuators);
    for (int m = 0; m < 4; ++m) {
      at(kGain + m, i) = 1 + a.thrust_scatter() * rng.UniformSym();
    }
    for (int m = 0; m < 4; ++m) {
      const double tau = p_.motor_tau_s * (1 + a.time_constant_scatter() * rng.UniformSym());
      at(kTau + m, i) = tau;
      if (model_per_lane_) at(kInvTau + m, i) = tau > 0 ? 1.0 / tau : 0.0;
    }
    const bool fails = rng.Uniform01() < a.failure_probability();
    const int motor = static_cast<int>(rng.Next() >> 62);
    const double t_fail = rng.Uniform(0, episode_s);
    const double eff = rng.Uniform(a.failure_efficiency_min(), a.failure_efficiency_max());
    failed_motor_[i] = fails ? motor : -1;
    failure_step_[i] = static_cast<int>(std::floor(t_fail / p_.dt_s));
    failure_eff_[i] = eff;
  }
  const size_t n = static_cast<size_t>(lanes_);
  if (gusts_) {
    const auto& g = d_.gusts();
    random::EpisodeRng rng(seed, episode_id, kStreamGusts);
    gust_[i] = rng.Uniform01() < g.probability();
    gust_start_[i] = rng.Uniform(0, episode_s);
    gust_duration_[i] = rng.Uniform(g.duration_min_s(), g.duration_max_s());
    gust_amp_[i] = g.amplitude_m_s();
    const double z = rng.UniformSym(), phi = 2 * kPi * rng.Uniform01();
    const double rxy = std::sqrt(std::max(0.0, 1 - z * z));
    gust_dir_[0 * n + i] = rxy * std::cos(phi);
    gust_dir_[1 * n + i] = rxy * std::sin(phi);
    gust_dir_[2 * n + i] = z;
  }
  if (turbulence_) {
    random::EpisodeRng rng(seed, episode_id, kStreamTurbulence);
    // The filters start in their stationary distribution: turbulence is fully developed at t = 0.
    double* x = &turb_[5 * static_cast<size_t>(i)];
    x[0] = dryden_.axis[0].p0[0][0] * rng.Normal();
    for (int ax = 1; ax < 3; ++ax) {
      const DrydenAxis& a = dryden_.axis[ax];
      const double n0 = rng.Normal(), n1 = rng.Normal();
      x[2 * ax - 1] = a.p0[0][0] * n0;
      x[2 * ax] = a.p0[1][0] * n0 + a.p0[1][1] * n1;
    }
    turb_rng_[i] = rng.state();
  }
  if (observations_) {
    const auto& s = d_.sensor_noise();
    random::EpisodeRng rng(seed, episode_id, kStreamSensorBias);
    const std::array<double, kObsDim> bias_sd = PerComponent(s, /*bias=*/true);
    for (int k = 0; k < kObsDim; ++k) bias_[i * kObsDim + k] = bias_sd[k] * rng.Normal();
    noise_rng_[i] = random::EpisodeRng(seed, episode_id, kStreamSensorNoise).state();
  }
}

double Disturbances::hover_thrust_n(int i) const {
  const double m = model_per_lane_ ? mass_[i] : p_.mass_kg;
  return std::min(m * p_.gravity_m_s2 / 4.0, p_.max_thrust_n);
}

double Disturbances::hover_action(int i) const {
  if (!model_per_lane_) return p_.hover_action();
  const double thrust = mass_[i] * p_.gravity_m_s2 / 4.0;
  return std::clamp(2.0 * thrust / p_.max_thrust_n - 1.0, -1.0, 1.0);
}

const Model<Packet>& Disturbances::PacketModel(int base, const int* step, const bool* active) {
  if (!model_per_lane_ && !air_) return nominal_;
  Model<Packet>* m = &scratch_;
  if (!model_per_lane_) {
    *m = nominal_;
  } else {
    auto load = [&](int field) { return Eigen::Map<const Packet>(&lane_[field * lanes_ + base]); };
    m->inv_mass = load(kInvMass);
    m->mg = load(kMg);
    for (int k = 0; k < 9; ++k) {
      m->J[k / 3][k % 3] = load(kJ + k);
      m->Ji[k / 3][k % 3] = load(kJi + k);
    }
    m->lx = load(kLx);
    m->ly = load(kLy);
    for (int k = 0; k < 4; ++k) m->inv_tau[k] = load(kInvTau + k);
    Packet* aero[12] = {&m->cl0,  &m->cl_alpha, &m->cl_q,    &m->cd0,     &m->cm0,  &m->cm_alpha,
                        &m->cm_q, &m->cy_beta,  &m->cl_beta, &m->cn_beta, &m->cl_p, &m->cn_r};
    for (int k = 0; k < 12; ++k) *aero[k] = load(kAero + k);
    m->has_cg_offset = cg_;
    m->cg_x = load(kCg);
    m->cg_y = load(kCg + 1);
    m->cg_z = load(kCg + 2);
    m->wind_x = nominal_.wind_x;
    m->wind_y = nominal_.wind_y;
    m->wind_z = nominal_.wind_z;
  }
  if (!air_) return *m;
  const size_t n = static_cast<size_t>(lanes_);
  for (int l = 0; l < kLanes; ++l) {
    const int i = base + l;
    if (!active[l]) continue;
    double w[3] = {p_.wind_W_m_s.x(), p_.wind_W_m_s.y(), p_.wind_W_m_s.z()};
    if (turbulence_ && !nominal_episode_[i]) {
      // The air of this step is the filter's current output; then the filter moves on.
      double* x = &turb_[5 * static_cast<size_t>(i)];
      const DrydenAxis* a = dryden_.axis;
      w[0] += a[0].c[0] * x[0];
      w[1] += a[1].c[0] * x[1] + a[1].c[1] * x[2];
      w[2] += a[2].c[0] * x[3] + a[2].c[1] * x[4];
      random::EpisodeRng rng(0, 0);
      rng.set_state(turb_rng_[i]);
      DrydenStep(a[0], x, rng.Normal(), 0.0);
      const double n1 = rng.Normal(), n2 = rng.Normal(), n3 = rng.Normal(), n4 = rng.Normal();
      DrydenStep(a[1], x + 1, n1, n2);
      DrydenStep(a[2], x + 3, n3, n4);
      turb_rng_[i] = rng.state();
    }
    if (gusts_ && gust_[i]) {
      const double t = step[l] * p_.dt_s - gust_start_[i];
      if (t >= 0 && t <= gust_duration_[i]) {
        const double v = 0.5 * gust_amp_[i] * (1 - std::cos(2 * kPi * t / gust_duration_[i]));
        for (int k = 0; k < 3; ++k) w[k] += v * gust_dir_[k * n + i];
      }
    }
    for (int k = 0; k < 3; ++k) wind_[k * n + i] = w[k];
    m->wind_x[l] = w[0];
    m->wind_y[l] = w[1];
    m->wind_z[l] = w[2];
  }
  return *m;
}

void Disturbances::Commands(int base, const int* step, const std::array<Packet, 4>& a,
                            std::array<Packet, 4>* cmd) const {
  for (int m = 0; m < kActDim; ++m) (*cmd)[m] = (a[m] + 1.0) * (0.5 * p_.max_thrust_n);
  if (!commands_) return;
  const auto& act = d_.actuators();
  if (act.throttle_levels() > 0) {
    const double levels = act.throttle_levels() - 1;
    for (int m = 0; m < kActDim; ++m) {
      const Packet q = ((a[m] + 1.0) * (0.5 * levels)).round() * (p_.max_thrust_n / levels);
      if (nominal_fraction_ == 0) {
        (*cmd)[m] = q;
        continue;
      }
      for (int l = 0; l < kLanes; ++l) {
        if (!nominal_episode_[base + l]) (*cmd)[m][l] = q[l];
      }
    }
  }
  if (act.thrust_scatter() > 0) {
    for (int m = 0; m < kActDim; ++m) {
      (*cmd)[m] *= Eigen::Map<const Packet>(&lane_[(kGain + m) * lanes_ + base]);
    }
  }
  if (act.failure_probability() > 0) {
    for (int l = 0; l < kLanes; ++l) {
      const int i = base + l;
      if (failed_motor_[i] >= 0 && step[l] >= failure_step_[i]) {
        (*cmd)[failed_motor_[i]][l] *= failure_eff_[i];
      }
    }
  }
}

void Disturbances::Observe(int i, double* obs, bool first) {
  if (!observations_ || nominal_episode_[i]) return;
  double* line = &delay_line_[static_cast<size_t>(i) * (delay_ + 1) * kObsDim];
  int& head = delay_head_[i];
  if (first) {
    for (int k = 0; k <= delay_; ++k) std::copy(obs, obs + kObsDim, line + k * kObsDim);
    head = 0;
  }
  std::copy(obs, obs + kObsDim, line + head * kObsDim);
  head = (head + 1) % (delay_ + 1);
  std::copy(line + head * kObsDim, line + (head + 1) * kObsDim, obs);  // the oldest
  const std::array<double, kObsDim> sd = PerComponent(d_.sensor_noise(), /*bias=*/false);
  random::EpisodeRng rng(0, 0);
  rng.set_state(noise_rng_[i]);
  for (int k = 0; k < kObsDim - 1; ++k) {
    obs[k] += bias_[i * kObsDim + k] + (sd[k] > 0 ? sd[k] * rng.Normal() : 0.0);
  }
  noise_rng_[i] = rng.state();
}

EpisodeDraw Disturbances::draw(int i) const {
  EpisodeDraw e;
  const size_t n = static_cast<size_t>(lanes_);
  e.mass_kg = model_per_lane_ ? mass_[i] : p_.mass_kg;
  for (int k = 0; k < 3; ++k) {
    e.inertia_diag_kg_m2[k] = model_per_lane_ ? at(kJ + 4 * k, i) : p_.inertia_kg_m2(k, k);
    e.cg_offset_m[k] = cg_ ? at(kCg + k, i) : 0.0;
  }
  e.lx_m = model_per_lane_ ? at(kLx, i) : p_.lx_m;
  e.ly_m = model_per_lane_ ? at(kLy, i) : p_.ly_m;
  e.aero = NominalAero(p_.aero);
  if (model_per_lane_) {
    for (int k = 0; k < 12; ++k) e.aero[k] = at(kAero + k, i);
  }
  for (int m = 0; m < 4; ++m) {
    e.thrust_gain[m] = at(kGain + m, i);
    e.time_constant_s[m] = at(kTau + m, i);
  }
  e.failed_motor = failed_motor_[i];
  e.failure_step = failure_step_[i];
  e.failure_efficiency = failed_motor_[i] >= 0 ? failure_eff_[i] : 1.0;
  e.gust = gusts_ && gust_[i];
  e.gust_start_s = gust_start_[i];
  e.gust_duration_s = gust_duration_[i];
  e.gust_amplitude_m_s = e.gust ? gust_amp_[i] : 0.0;
  for (int k = 0; k < 3; ++k) e.gust_direction[k] = gust_dir_[k * n + i];
  for (int k = 0; k < kObsDim; ++k) e.obs_bias[k] = bias_[i * kObsDim + k];
  e.tilt_schedule = random_tilt_ ? kRandomTiltSchedules[tilt_index_[i]] : p_.tilt_schedule;
  e.nominal = nominal_episode_[i] != 0;
  return e;
}

std::array<double, 3> Disturbances::wind_W(int i) const {
  const size_t n = static_cast<size_t>(lanes_);
  return {wind_[i], wind_[n + i], wind_[2 * n + i]};
}

}  // namespace truav::sim
