// truav-compat-data: writes what tests/data/compat/v<N>/ keeps of one format version besides the
// run directory itself, so that later builds are tested against what this build read and wrote
// (tests/learner/compat_test.cc, tests/common/config_test.cc). Run from the source tree, with
// the build of the version to keep, on the kept run's checkpoint:
//   build/bin/truav-compat-data --checkpoint tests/data/compat/v<N>/run/checkpoint.bin
//       --out tests/data/compat/v<N>
// It writes, deterministically:
//   checkpoint_actions.txt: observations and the deterministic actions (the means) that the
//     checkpoint's policy gives for them, as this build computes them;
//   config_fields.txt: every field of this build's config schema (RunConfig), one dotted path a
//     line.
// tests/data/compat/README.md says how the run directory is made.
#include <fmt/format.h>
#include <google/protobuf/descriptor.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/random/rng.h"
#include "learner/checkpoint.h"
#include "truav/config.pb.h"

using namespace truav;

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "truav-compat-data: %s\n", message.c_str());
  return 1;
}

void ListFields(const google::protobuf::Descriptor* d, const std::string& prefix,
                std::string* out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = d->field(i);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    *out += path + "\n";
    if (f->message_type() != nullptr) ListFields(f->message_type(), path, out);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"truav-compat-data: the compatibility data of this build's formats"};
  std::string out_dir, checkpoint;
  app.add_option("--checkpoint", checkpoint, "the kept learner checkpoint")->required();
  app.add_option("--out", out_dir, "directory to write into (created)")->required();
  CLI11_PARSE(app, argc, argv);

  StatusOr<learner::Learner> l = learner::LoadLearner(checkpoint);
  if (!l.ok()) return Fail(l.message());
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Fail(out_dir + ": cannot create: " + ec.message());
  const std::filesystem::path dir(out_dir);

  // Observations: zeros, then draws of N(0, 2^2) per component.
  std::string actions = fmt::format(
      "# Observations (12 values) and the deterministic actions (4 values) of the policy of\n"
      "# {} (learner iteration {}), one pair a line: obs... | action...\n"
      "# Written by truav-compat-data.\n",
      std::filesystem::path(checkpoint).filename().string(), l.value().iteration());
  random::Rng rng(5);
  policy::Policy p = l.value().policy();
  for (int k = 0; k < 6; ++k) {
    std::vector<double> obs(policy::kObsDim, 0.0), act(policy::kActDim);
    if (k > 0) {
      rng.FillNormal(obs.data(), policy::kObsDim);
      for (double& x : obs) x *= 2;
    }
    p.Mean(obs.data(), 1, act.data());
    for (double x : obs) actions += fmt::format("{:.17g} ", x);
    actions += "|";
    for (double a : act) actions += fmt::format(" {:.17g}", a);
    actions += "\n";
  }
  std::ofstream(dir / "checkpoint_actions.txt") << actions;

  std::string fields;
  ListFields(config::RunConfig::descriptor(), "", &fields);
  std::ofstream(dir / "config_fields.txt") << fields;
  std::printf("truav-compat-data: wrote %s/checkpoint_actions.txt and config_fields.txt\n",
              out_dir.c_str());
  return 0;
}
