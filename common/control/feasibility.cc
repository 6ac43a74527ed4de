#include "common/control/feasibility.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/random/rng.h"
#include "common/sim/success.h"

namespace truav::control {
namespace {

// The search's cost of a flight: a crash is worse than any flight that lasts, and a longer one
// better than a shorter one; a survivor's cost is its worst bound's use of its room, plus a
// little of the others' (so that the search keeps improving every bound).
double SearchCost(const FlightEnd& e, int max_steps) {
  if (e.crashed) return 10.0 + static_cast<double>(max_steps - e.steps) / max_steps;
  return e.worst_fraction;
}

}  // namespace

FeasibilityOptions FeasibilityOptionsFromConfig(const config::Feasibility& f) {
  FeasibilityOptions o;
  o.candidates = f.candidates();
  o.knots = f.knots();
  o.max_iterations = f.max_iterations();
  o.elite_fraction = f.elite_fraction();
  o.initial_std = f.initial_std();
  o.min_std = f.min_std();
  o.seed = f.seed();
  return o;
}

Status ValidateFeasibilityOptions(const FeasibilityOptions& o, int max_steps) {
  if (o.candidates < 2)
    return Status::InvalidArgument("candidates: must be >= 2 (got {})", o.candidates);
  if (o.knots < 2 || o.knots > max_steps) {
    return Status::InvalidArgument("knots: must be in [2, max_steps = {}] (got {})", max_steps,
                                   o.knots);
  }
  if (o.max_iterations < 1) {
    return Status::InvalidArgument("max_iterations: must be >= 1 (got {})", o.max_iterations);
  }
  if (!(o.elite_fraction > 0 && o.elite_fraction <= 1) || o.elite_fraction * o.candidates < 2) {
    return Status::InvalidArgument(
        "elite_fraction: must be in (0, 1] and leave at least 2 elite candidates (got {} of {})",
        o.elite_fraction, o.candidates);
  }
  if (!(o.initial_std > 0) || !(o.min_std > 0) || o.min_std > o.initial_std) {
    return Status::InvalidArgument(
        "initial_std, min_std: must be > 0 with min_std <= initial_std (got {}, {})", o.initial_std,
        o.min_std);
  }
  return Status::Ok();
}

FlightEnd MeasureEnd(const sim::SimParams& p, const sim::Snapshot& last, bool crashed) {
  const auto& c = p.success;
  const auto& target = p.episode.target();
  FlightEnd e;
  e.crashed = crashed;
  e.steps = last.step;
  e.last = last;
  const sim::Vec3<double> euler{last.euler_rad.x(), last.euler_rad.y(), last.euler_rad.z()};
  const double y = last.position_W.y(), z = last.position_W.z(), vx = last.velocity_W.x();
  const double angle = std::max({std::abs(euler.x), std::abs(euler.y), std::abs(euler.z)});
  e.attitude_margin_rad = c.euler_max_abs_rad() - angle;
  e.altitude_margin_m = c.z_max_dev_m() - std::abs(z - target.z_m());
  e.lateral_margin_m = c.y_max_abs_m() - std::abs(y - target.y_m());
  e.speed_margin_m_s = vx - c.speed_min_m_s();
  const double speed_room = std::max(target.speed_m_s() - c.speed_min_m_s(), 1e-9);
  e.worst_fraction =
      std::max({angle / c.euler_max_abs_rad(), std::abs(z - target.z_m()) / c.z_max_dev_m(),
                std::abs(y - target.y_m()) / c.y_max_abs_m(),
                std::max(0.0, target.speed_m_s() - vx) / speed_room});
  if (!std::isfinite(e.worst_fraction)) e.worst_fraction = 1e9;
  const sim::SuccessMisses<double> miss = sim::MissedSuccessBounds(c, target, euler, y, z, vx);
  e.success = !crashed && last.step >= p.step_limit && miss.any() == 0.0;
  return e;
}

FlightEnd Replay(const sim::SimParams& params, uint64_t seed, sim::InitialMode initial,
                 uint64_t episode_id, const std::vector<double>& actions) {
  sim::BatchEnv::Options o;
  o.num_envs = 1;
  o.seed = seed;
  o.auto_reset = false;
  o.initial = initial;
  sim::BatchEnv env(params, o);
  env.Reset(0, episode_id);
  sim::StepResult r;
  bool crashed = false;
  for (int t = 0; t < params.step_limit && env.active(0); ++t) {
    env.Step(&actions[static_cast<size_t>(t) * sim::kActDim], &r);
    crashed = crashed || r.terminated[0];
  }
  return MeasureEnd(params, env.snapshot(0), crashed);
}

FeasibilitySearch::FeasibilitySearch(const sim::SimParams& params, uint64_t seed,
                                     sim::InitialMode initial, const FeasibilityOptions& options)
    : p_(params), seed_(seed), initial_(initial), o_(options) {
  sim::BatchEnv::Options env;
  env.num_envs = o_.candidates;
  env.seed = seed_;
  env.auto_reset = false;
  env.initial = initial_;
  env_ = std::make_unique<sim::BatchEnv>(p_, env);
}

FeasibilitySearch::~FeasibilitySearch() = default;

void FeasibilitySearch::Sequence(const std::vector<double>& base, const double* z,
                                 double* out) const {
  const int T = p_.step_limit, K = o_.knots, A = sim::kActDim;
  for (int t = 0; t < T; ++t) {
    // Knot j sits at step j (T - 1) / (K - 1).
    const double u = T > 1 ? static_cast<double>(t) * (K - 1) / (T - 1) : 0.0;
    const int j = std::min(static_cast<int>(u), K - 2);
    const double f = u - j;
    for (int m = 0; m < A; ++m) {
      const double r = (1 - f) * z[j * A + m] + f * z[(j + 1) * A + m];
      out[t * A + m] = std::clamp(base[static_cast<size_t>(t) * A + m] + r, -1.0, 1.0);
    }
  }
}

FeasibilityResult FeasibilitySearch::Search(uint64_t episode_id,
                                            const std::vector<double>& initial_actions) {
  const int n = o_.candidates, T = p_.step_limit, A = sim::kActDim, D = o_.knots * A;
  const size_t len = static_cast<size_t>(T) * A;
  FeasibilityResult res;
  res.episode_id = episode_id;
  std::vector<double> mean(D, 0.0), stddev(D, o_.initial_std);
  std::vector<double> z(static_cast<size_t>(n) * D), seq(static_cast<size_t>(n) * len);
  std::vector<double> actions(static_cast<size_t>(n) * A), cost(n);
  std::vector<uint8_t> crashed(n);
  std::vector<FlightEnd> ends(n);
  std::vector<int> order(n);
  const int elites = std::max(2, static_cast<int>(o_.elite_fraction * n));
  random::Rng rng(random::DeriveSeed(o_.seed, episode_id, 0xFEA5));
  double best_cost = INFINITY;
  sim::StepResult r;
  for (int iter = 0; iter < o_.max_iterations; ++iter) {
    // Candidate 0 is the distribution's mean (at the first iteration the initial sequence).
    for (int k = 0; k < n; ++k) {
      double* zk = &z[static_cast<size_t>(k) * D];
      if (k == 0) {
        std::copy(mean.begin(), mean.end(), zk);
      } else {
        rng.FillNormal(zk, D);
        for (int d = 0; d < D; ++d) zk[d] = mean[d] + stddev[d] * zk[d];
      }
      Sequence(initial_actions, zk, &seq[static_cast<size_t>(k) * len]);
      env_->Reset(k, episode_id);
      crashed[k] = 0;
    }
    for (int t = 0; t < T; ++t) {
      for (int k = 0; k < n; ++k) {
        std::copy_n(&seq[static_cast<size_t>(k) * len + static_cast<size_t>(t) * A], A,
                    &actions[static_cast<size_t>(k) * A]);
      }
      env_->Step(actions.data(), &r);
      for (int k = 0; k < n; ++k) crashed[k] = crashed[k] || r.terminated[k];
    }
    res.iterations = iter + 1;
    res.rollouts += static_cast<uint64_t>(n);
    for (int k = 0; k < n; ++k) {
      ends[k] = MeasureEnd(p_, env_->snapshot(k), crashed[k] != 0);
      cost[k] = SearchCost(ends[k], T);
    }
    if (iter == 0) res.initial_success = ends[0].success;
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] < cost[b]; });
    // The best success of this iteration if any, else its lowest cost.
    int pick = order[0];
    for (int k : order) {
      if (ends[k].success) {
        pick = k;
        break;
      }
    }
    if (ends[pick].success || cost[pick] < best_cost) {
      best_cost = cost[pick];
      res.best = ends[pick];
      res.actions.assign(seq.begin() + static_cast<ptrdiff_t>(pick * len),
                         seq.begin() + static_cast<ptrdiff_t>((pick + 1) * len));
    }
    if (res.best.success) break;
    // Refit the distribution to the elites.
    for (int d = 0; d < D; ++d) {
      double m = 0;
      for (int e = 0; e < elites; ++e) m += z[static_cast<size_t>(order[e]) * D + d];
      m /= elites;
      double v = 0;
      for (int e = 0; e < elites; ++e) {
        const double dz = z[static_cast<size_t>(order[e]) * D + d] - m;
        v += dz * dz;
      }
      mean[d] = m;
      stddev[d] = std::max(std::sqrt(v / elites), o_.min_std);
    }
  }
  if (res.best.success) {
    // The proof: the sequence replayed alone on a fresh environment.
    const FlightEnd replay = Replay(p_, seed_, initial_, episode_id, res.actions);
    ++res.rollouts;
    res.saved = replay.success;
    res.best = replay;
  }
  return res;
}

}  // namespace truav::control
