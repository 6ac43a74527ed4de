// Validation rules of config values that a field's own range ([(range) = "..."] in the schema,
// checked generically: common/config/ranges.h) cannot say: rules across fields, or of a shape an
// interval cannot express. Each section of RunConfig (sim, learn, ...) has its rule set in its own
// file; the loader applies the rules of every section present in a file.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/config/ranges.h"
#include "common/status.h"
#include "truav/config.pb.h"

namespace truav::config {

struct Rule {
  std::string field;  // dotted path from RunConfig, e.g. "sim.episode.bounds.z_max_m"
  FieldPath path;     // `field` resolved when the rule was added (empty if it did not resolve)
  std::function<bool(const RunConfig&)> ok;       // true when the value is acceptable
  std::string requirement;                        // e.g. "must be above sim.episode.bounds.z_min_m"
  std::function<double(const RunConfig&)> value;  // the value, quoted in the error
};

// Builds rule sets tersely: RuleSet r; r.Add("sim.episode.bounds.z_max_m", get, ok, "must be ...").
// Each rule's field is resolved against RunConfig's descriptors as it is added, so that a
// mistyped path is known when the table is built (status()), before any rule is applied.
class RuleSet {
 public:
  using Getter = std::function<double(const RunConfig&)>;
  void Add(std::string field, Getter get, std::function<bool(const RunConfig&)> ok,
           std::string requirement) {
    StatusOr<FieldPath> path = ResolveField(RunConfig::descriptor(), field);
    if (!path.ok() && status_.ok()) {
      status_ = Status::Internal("the rule \"{}: {}\" names no field of the config: {}", field,
                                 requirement, path.message());
    }
    rules_.push_back({std::move(field), path.ok() ? std::move(path).value() : FieldPath{},
                      std::move(ok), std::move(requirement), std::move(get)});
  }
  // The same for a field of a section that may be left out (may_be_absent): the rule applies only
  // when `given` says the section is there.
  using Given = std::function<bool(const RunConfig&)>;
  void AddWhen(Given given, std::string field, Getter get, std::function<bool(const RunConfig&)> ok,
               std::string requirement) {
    Add(
        std::move(field), get, [given, ok](const RunConfig& c) { return !given(c) || ok(c); },
        std::move(requirement));
  }
  const std::vector<Rule>& rules() const { return rules_; }
  // Ok when every rule's field resolved; otherwise an Internal error naming the first rule whose
  // field does not.
  const Status& status() const { return status_; }

 private:
  std::vector<Rule> rules_;
  Status status_ = Status::Ok();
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
