#include "common/config/rules.h"

namespace truav::config {

RuleSet ControlRules() {
  RuleSet r;
#define M(expr)                       \
  [](const RunConfig& c) -> double {  \
    const Mpc& m = c.control().mpc(); \
    return static_cast<double>(expr); \
  }
  r.InRange("control.mpc.samples", M(m.samples()), 2, 65536);
  r.InRange("control.mpc.horizon_steps", M(m.horizon_steps()), 1, 1000);
  r.InRange("control.mpc.iterations", M(m.iterations()), 1, 100);
  r.Positive("control.mpc.temperature", M(m.temperature()));
  r.InRange("control.mpc.temperature", M(m.temperature()), 0, 100);
  r.Positive("control.mpc.noise_std", M(m.noise_std()));
  r.InRange("control.mpc.noise_std", M(m.noise_std()), 0, 2);
  r.InRange("control.mpc.knot_steps", M(m.knot_steps()), 1, 1000);
  r.Add(
      "control.mpc.knot_steps", M(m.knot_steps()),
      [](const RunConfig& c) {
        return c.control().mpc().knot_steps() <= c.control().mpc().horizon_steps();
      },
      "must be <= control.mpc.horizon_steps");
  r.InRange("control.mpc.replan_steps", M(m.replan_steps()), 1, 1000);
  r.Add(
      "control.mpc.replan_steps", M(m.replan_steps()),
      [](const RunConfig& c) {
        return c.control().mpc().replan_steps() <= c.control().mpc().horizon_steps();
      },
      "must be <= control.mpc.horizon_steps");
#undef M
#define F(expr)                                       \
  [](const RunConfig& c) -> double {                  \
    const Feasibility& f = c.control().feasibility(); \
    return static_cast<double>(expr);                 \
  }
  r.InRange("control.feasibility.candidates", F(f.candidates()), 2, 65536);
  r.InRange("control.feasibility.knots", F(f.knots()), 2, 100000);
  r.InRange("control.feasibility.max_iterations", F(f.max_iterations()), 1, 100000);
  r.Positive("control.feasibility.elite_fraction", F(f.elite_fraction()));
  r.InRange("control.feasibility.elite_fraction", F(f.elite_fraction()), 0, 1);
  r.Add(
      "control.feasibility.elite_fraction", F(f.elite_fraction()),
      [](const RunConfig& c) {
        const Feasibility& f = c.control().feasibility();
        return f.elite_fraction() * f.candidates() >= 2;
      },
      "must leave at least 2 elite candidates (elite_fraction x candidates >= 2)");
  r.Positive("control.feasibility.initial_std", F(f.initial_std()));
  r.InRange("control.feasibility.initial_std", F(f.initial_std()), 0, 2);
  r.Positive("control.feasibility.min_std", F(f.min_std()));
  r.Add(
      "control.feasibility.min_std", F(f.min_std()),
      [](const RunConfig& c) {
        return c.control().feasibility().min_std() <= c.control().feasibility().initial_std();
      },
      "must be <= control.feasibility.initial_std");
#undef F
  return r;
}

}  // namespace truav::config
