// Fuzz target: the config text loader and its validation (common/config/load.h). The first byte
// chooses which sections the caller requires; the rest is the file's text. Checked beyond "no
// crash, no leak": an accepted config prints to text that parses to the same config, and an
// accepted simulator section builds a simulator that steps without crashing (an episode that
// goes non-finite must end as a failure, not poison anything).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/sim/batch_env.h"
#include "common/sim/params.h"

namespace {

void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_config: invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace truav;
  if (size == 0) return 0;
  std::vector<std::string> required;
  if (data[0] & 1) required.push_back("sim");
  if (data[0] & 2) required.push_back("learn");
  if (data[0] & 4) required.push_back("dist");
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  StatusOr<config::RunConfig> c = config::ParseRunConfig(text, "fuzz.pbtxt", required);
  if (!c.ok()) {
    Require(!c.message().empty(), "a refusal without a message");
    return 0;
  }
  StatusOr<config::RunConfig> again =
      config::ParseRunConfig(config::ToText(c.value()), "again.pbtxt", required);
  Require(again.ok(), "an accepted config, printed, does not parse");
  Require(again.value().SerializeAsString() == c.value().SerializeAsString(),
          "an accepted config changes when printed and parsed");
  if (c.value().has_sim()) {
    const sim::SimParams p = sim::MakeParams(c.value().sim());
    sim::BatchEnv env(p, {.num_envs = 2, .seed = 1, .initial = sim::InitialMode::kRandom});
    std::vector<double> actions(2 * sim::kActDim, 0.3);
    sim::StepResult r;
    for (int k = 0; k < 5; ++k) env.Step(actions.data(), &r);
  }
  return 0;
}
