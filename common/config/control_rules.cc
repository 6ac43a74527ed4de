#include "common/config/rules.h"

namespace truav::config {

// The control section's rules across fields; every field's own bounds are its (range) in
// control.proto.
RuleSet ControlRules() {
  RuleSet r;
#define M(expr)                       \
  [](const RunConfig& c) -> double {  \
    const Mpc& m = c.control().mpc(); \
    return static_cast<double>(expr); \
  }
  r.Add(
      "control.mpc.knot_steps", M(m.knot_steps()),
      [](const RunConfig& c) {
        return c.control().mpc().knot_steps() <= c.control().mpc().horizon_steps();
      },
      "must be <= control.mpc.horizon_steps");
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
  r.Add(
      "control.feasibility.elite_fraction", F(f.elite_fraction()),
      [](const RunConfig& c) {
        const Feasibility& f = c.control().feasibility();
        return f.elite_fraction() * f.candidates() >= 2;
      },
      "must leave at least 2 elite candidates (elite_fraction x candidates >= 2)");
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
