// truav-export: writes a trained policy (a policy file or a learner checkpoint) as one
// dependency-free C++17 header for flight software (common/policy/export.h).
//   truav-export --policy runs/<name>/policy.bin --out truav_policy.h
//                [--namespace truav_policy] [--config runs/<name>/config.pbtxt]
// --config, when given, states the airframe's maximum thrust per motor in the header's comment.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/config/load.h"
#include "common/policy/export.h"
#include "common/policy/policy_file.h"
#include "common/sim/params.h"

int main(int argc, char** argv) {
  CLI::App app{"Write a trained truav policy as a dependency-free C++17 header"};
  std::string policy_path, out_path, config_path;
  truav::policy::ExportInfo info;
  app.add_option("--policy", policy_path, "policy file or learner checkpoint")->required();
  app.add_option("--out", out_path, "the header to write")->required();
  app.add_option("--namespace", info.name_space, "the header's namespace (default truav_policy)");
  app.add_option("--config", config_path, "the run's config, to state the motors' thrust");
  CLI11_PARSE(app, argc, argv);

  truav::StatusOr<truav::policy::Policy> policy = truav::policy::LoadAnyPolicy(policy_path);
  if (!policy.ok()) {
    spdlog::error("{}", policy.message());
    return 1;
  }
  if (!config_path.empty()) {
    auto config = truav::config::LoadRunConfig(config_path, {"sim"});
    if (!config.ok()) {
      spdlog::error("{}", config.message());
      return 1;
    }
    info.max_thrust_n = truav::sim::MakeParams(config.value().sim()).max_thrust_n;
  }
  info.source = std::filesystem::path(policy_path).filename().string();
  truav::StatusOr<std::string> header = truav::policy::ExportHeader(policy.value(), info);
  if (!header.ok()) {
    spdlog::error("{}", header.message());
    return 2;
  }
  if (truav::Status s = truav::WriteFileAtomically(out_path, header.value()); !s.ok()) {
    spdlog::error("{}", s.message());
    return 1;
  }
  spdlog::info("wrote {} ({} parameters, namespace {})", out_path,
               policy.value().shape().num_params(), info.name_space);
  return 0;
}
