// The compact tables of an evaluation, written by truav-eval beside summary.json so that the
// experiment pipeline and its plots need no full steps.csv:
//   finals.csv     one row per episode: its length, outcome, why it failed, the final state and
//                  the episode's mean throttle and throttle jitter;
//   steps_agg.csv  one row per step index: the episodes still flying and, for each signal, its
//                  mean, population standard deviation, minimum and maximum over them.
#pragma once

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "common/eval/episode_stats.h"
#include "common/sim/batch_env.h"

namespace truav::eval {

// finals.csv columns (no newline): episode, steps (control steps flown), survived (1: not
// terminated, i.e. reached max_steps), success (1/0, the config's criterion), failure (why it is
// not a success: none, crash, non_finite, or the missed bounds of a survivor joined by '+', e.g.
// attitude+speed), roll_deg, pitch_deg, yaw_deg (last step), vx_m_s (world forward speed), y_m,
// z_m (world position), throttle_mean (mean over steps and motors of (a + 1) / 2) and
// throttle_jitter (mean over steps t >= 2 and motors of |throttle_t - throttle_(t-1)|).
const char* FinalsCsvHeader();

// The failure column of a record: "none" for a success.
std::string FailureReason(const EpisodeRecord& r);

// The header and one row per record, in the order given.
void WriteFinalsCsv(std::ostream& out, const std::vector<EpisodeRecord>& records);

// Per-step aggregates over the episodes of a run. Signals, in column order: vx (world forward
// speed, m/s), y, z (m), roll, pitch, yaw (deg), thr1..thr4 (throttle (a_i + 1) / 2), thr_mean
// (their mean), dthr1..dthr4 (|thr_i,t - thr_i,t-1|, 0 at an episode's first step).
class StepAggregates {
 public:
  static constexpr int kSignals = 15;
  static const std::array<const char*, kSignals>& SignalNames();
  // "step,n," then <signal>_mean,<signal>_std,<signal>_min,<signal>_max for every signal.
  static std::string Header();

  // The state of instance `instance` after a step of its episode (snapshot.step >= 1 is the
  // row). Steps of one instance arrive in order; EndEpisode separates its episodes.
  void Add(int instance, const sim::Snapshot& after_step);
  void EndEpisode(int instance);

  // Step indices 1 .. steps() have rows.
  int steps() const { return static_cast<int>(n_.size()); }
  // Episodes that flew step `step` (1-based).
  int64_t episodes_at(int step) const { return n_.at(step - 1); }
  // Statistics of signal `signal` at `step` over the episodes whose value there is finite
  // (a simulation that went non-finite ends as a crash; its NaNs are left out). NaN when none.
  double mean(int step, int signal) const;
  double stddev(int step, int signal) const;  // population: divides by the count
  double min(int step, int signal) const;
  double max(int step, int signal) const;

  // The header and one row per step index; values with 6 significant digits.
  void Write(std::ostream& out) const;

 private:
  struct Moments {
    int64_t count = 0;
    double mean = 0, m2 = 0, min = 0, max = 0;  // Welford's running mean and squared deviations
    void Add(double x);
  };
  const Moments& at(int step, int signal) const { return m_.at(step - 1)[signal]; }

  std::vector<int64_t> n_;                               // per step index - 1
  std::vector<std::array<Moments, kSignals>> m_;         // per step index - 1
  std::vector<std::array<double, sim::kActDim>> prev_;   // per instance: last throttles
  std::vector<uint8_t> has_prev_;                        // per instance
};

}  // namespace truav::eval
