#include "common/eval/tables.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace truav::eval {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const char* FinalsCsvHeader() {
  return "episode,steps,survived,success,failure,roll_deg,pitch_deg,yaw_deg,vx_m_s,y_m,z_m,"
         "throttle_mean,throttle_jitter";
}

std::string FailureReason(const EpisodeRecord& r) {
  if (r.success) return "none";
  if (r.non_finite) return "non_finite";
  if (r.terminated) return "crash";
  std::string s;
  auto add = [&s](bool missed, const char* name) {
    if (!missed) return;
    if (!s.empty()) s += '+';
    s += name;
  };
  add(r.failed_attitude, "attitude");
  add(r.failed_altitude, "altitude");
  add(r.failed_lateral, "lateral");
  add(r.failed_speed, "speed");
  return s.empty() ? "unknown" : s;
}

void WriteFinalsCsv(std::ostream& out, const std::vector<EpisodeRecord>& records) {
  out << FinalsCsvHeader() << '\n';
  char buf[512];
  for (const EpisodeRecord& r : records) {
    std::snprintf(buf, sizeof buf,
                  "%llu,%d,%d,%d,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                  static_cast<unsigned long long>(r.episode_id), r.length_steps,
                  r.terminated ? 0 : 1, r.success ? 1 : 0, FailureReason(r).c_str(),
                  r.final_euler_rad[0] * kDeg, r.final_euler_rad[1] * kDeg,
                  r.final_euler_rad[2] * kDeg, r.final_speed_m_s, r.final_position_m[1],
                  r.final_position_m[2], r.mean_throttle, 0.5 * r.mean_action_jitter);
    out << buf;
  }
}

const std::array<const char*, StepAggregates::kSignals>& StepAggregates::SignalNames() {
  static const std::array<const char*, kSignals> names = {
      "vx",   "y",    "z",    "roll",     "pitch", "yaw",   "thr1", "thr2",
      "thr3", "thr4", "thr_mean", "dthr1", "dthr2", "dthr3", "dthr4"};
  return names;
}

std::string StepAggregates::Header() {
  std::string h = "step,n";
  for (const char* s : SignalNames()) {
    for (const char* q : {"mean", "std", "min", "max"}) h += std::string(",") + s + "_" + q;
  }
  return h;
}

void StepAggregates::Moments::Add(double x) {
  if (!std::isfinite(x)) return;
  ++count;
  const double d = x - mean;
  mean += d / static_cast<double>(count);
  m2 += d * (x - mean);
  if (count == 1 || x < min) min = x;
  if (count == 1 || x > max) max = x;
}

void StepAggregates::Add(int instance, const sim::Snapshot& s) {
  if (s.step < 1) return;
  if (static_cast<int>(prev_.size()) <= instance) {
    prev_.resize(instance + 1);
    has_prev_.resize(instance + 1, 0);
  }
  if (static_cast<int>(n_.size()) < s.step) {
    n_.resize(s.step, 0);
    m_.resize(s.step);
  }
  std::array<double, sim::kActDim> thr;
  double thr_mean = 0;
  for (int i = 0; i < sim::kActDim; ++i) {
    thr[i] = 0.5 * (s.action[i] + 1.0);
    thr_mean += thr[i] / sim::kActDim;
  }
  const std::array<double, kSignals> v = {
      s.velocity_W.x(),
      s.position_W.y(),
      s.position_W.z(),
      s.euler_rad.x() * kDeg,
      s.euler_rad.y() * kDeg,
      s.euler_rad.z() * kDeg,
      thr[0],
      thr[1],
      thr[2],
      thr[3],
      thr_mean,
      has_prev_[instance] ? std::abs(thr[0] - prev_[instance][0]) : 0.0,
      has_prev_[instance] ? std::abs(thr[1] - prev_[instance][1]) : 0.0,
      has_prev_[instance] ? std::abs(thr[2] - prev_[instance][2]) : 0.0,
      has_prev_[instance] ? std::abs(thr[3] - prev_[instance][3]) : 0.0,
  };
  ++n_[s.step - 1];
  for (int k = 0; k < kSignals; ++k) m_[s.step - 1][k].Add(v[k]);
  prev_[instance] = thr;
  has_prev_[instance] = 1;
}

void StepAggregates::EndEpisode(int instance) {
  if (instance < static_cast<int>(has_prev_.size())) has_prev_[instance] = 0;
}

double StepAggregates::mean(int step, int signal) const {
  const Moments& m = at(step, signal);
  return m.count > 0 ? m.mean : kNaN;
}

double StepAggregates::stddev(int step, int signal) const {
  const Moments& m = at(step, signal);
  return m.count > 0 ? std::sqrt(m.m2 / static_cast<double>(m.count)) : kNaN;
}

double StepAggregates::min(int step, int signal) const {
  const Moments& m = at(step, signal);
  return m.count > 0 ? m.min : kNaN;
}

double StepAggregates::max(int step, int signal) const {
  const Moments& m = at(step, signal);
  return m.count > 0 ? m.max : kNaN;
}

void StepAggregates::Write(std::ostream& out) const {
  out << Header() << '\n';
  char buf[64];
  for (int step = 1; step <= steps(); ++step) {
    out << step << ',' << episodes_at(step);
    for (int k = 0; k < kSignals; ++k) {
      for (double x : {mean(step, k), stddev(step, k), min(step, k), max(step, k)}) {
        std::snprintf(buf, sizeof buf, ",%.6g", x);
        out << buf;
      }
    }
    out << '\n';
  }
}

}  // namespace truav::eval
