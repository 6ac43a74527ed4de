// Range rules for config values. Each section of RunConfig (sim, learn, ...) has its rule set in
// its own file; the loader applies the rules of every section present in a file.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "truav/config.pb.h"

namespace truav::config {

struct Rule {
  std::string field;  // dotted path from RunConfig, e.g. "sim.airframe.mass_kg"
  std::function<bool(const RunConfig&)> ok;       // true when the value is acceptable
  std::string requirement;                        // e.g. "must be > 0"
  std::function<double(const RunConfig&)> value;  // the value, quoted in the error
};

// Builds rule sets tersely: RuleSet r; r.Positive("sim.airframe.mass_kg", [](auto& c){...});
class RuleSet {
 public:
  using Getter = std::function<double(const RunConfig&)>;
  void Positive(std::string field, Getter get) {
    Add(
        std::move(field), get, [get](const RunConfig& c) { return get(c) > 0; }, "must be > 0");
  }
  void NonNegative(std::string field, Getter get) {
    Add(
        std::move(field), get, [get](const RunConfig& c) { return get(c) >= 0; }, "must be >= 0");
  }
  void InRange(std::string field, Getter get, double lo, double hi) {
    Add(
        std::move(field), get,
        [get, lo, hi](const RunConfig& c) { return get(c) >= lo && get(c) <= hi; },
        "must be in [" + Fmt(lo) + ", " + Fmt(hi) + "]");
  }
  void Add(std::string field, Getter get, std::function<bool(const RunConfig&)> ok,
           std::string requirement) {
    rules_.push_back({std::move(field), std::move(ok), std::move(requirement), std::move(get)});
  }
  // The same for a field of a section that may be left out (may_be_absent): the rule holds when
  // `given` says the section is there.
  using Given = std::function<bool(const RunConfig&)>;
  void InRangeWhen(Given given, std::string field, Getter get, double lo, double hi) {
    Add(
        std::move(field), get,
        [given, get, lo, hi](const RunConfig& c) {
          return !given(c) || (get(c) >= lo && get(c) <= hi);
        },
        "must be in [" + Fmt(lo) + ", " + Fmt(hi) + "]");
  }
  void AddWhen(Given given, std::string field, Getter get, std::function<bool(const RunConfig&)> ok,
               std::string requirement) {
    Add(
        std::move(field), get, [given, ok](const RunConfig& c) { return !given(c) || ok(c); },
        std::move(requirement));
  }
  const std::vector<Rule>& rules() const { return rules_; }

 private:
  static std::string Fmt(double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  std::vector<Rule> rules_;
};

// Rules of the sim section (sim_rules.cc).
RuleSet SimRules();
// Rules of the learn section (learn_rules.cc).
RuleSet LearnRules();
// Rules of the dist section (dist_rules.cc).
RuleSet DistRules();
// Rules of the control section (control_rules.cc).
RuleSet ControlRules();

}  // namespace truav::config
