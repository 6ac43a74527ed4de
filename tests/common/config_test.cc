// Loading and validating config files: every error names the file, the line and the field.
// Versions and defaults: a kept run config of version 1 loads, a newer version is refused, and
// the schema keeps its rule that every field added since version 1 has a default.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "common/config/load.h"
#include "tests/common/later_defaults.h"
#include "tests/common/temp_dir.h"

namespace truav::config {
namespace {

namespace fs = std::filesystem;

std::string ReadPaper() {
  std::ifstream in("configs/paper.pbtxt");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Replaces the first occurrence of `from` (which must exist) in the paper config.
std::string PaperWith(const std::string& from, const std::string& to) {
  std::string s = ReadPaper();
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

class ConfigFiles : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  ::truav::testing::TempDir tmp_{"config_test"};
  fs::path dir_ = tmp_.dir();
};

TEST_F(ConfigFiles, PaperConfigLoadsWithTable2And3Values) {
  auto c = LoadRunConfig("configs/paper.pbtxt");
  ASSERT_TRUE(c.ok()) << c.message();
  const SimConfig& s = c.value().sim();
  EXPECT_EQ(s.airframe().mass_kg(), 2.0);
  EXPECT_EQ(s.reward().c_psi(), -0.067);
  EXPECT_EQ(s.reward().c_da(), -0.00002);
  EXPECT_EQ(s.episode().max_steps(), 200);
  EXPECT_EQ(s.integration().control_step_s(), 0.02);
  EXPECT_EQ(s.motors().max_thrust_fraction_of_weight(), 0.3);
  EXPECT_NEAR(s.episode().initial().euler_max_abs_rad() * 180 / 3.14159265358979323846, 30.0,
              1e-12);
}

// Every shipped config loads whole, and the paper's experiments keep Table 3's reward exactly.
TEST_F(ConfigFiles, EveryShippedConfigLoads) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator("configs")) {
    if (e.path().extension() != ".pbtxt") continue;
    ++n;
    auto c = LoadRunConfig(e.path().string(), {"sim", "learn", "dist"});
    ASSERT_TRUE(c.ok()) << c.message();
    const Reward& r = c.value().sim().reward();
    const std::string name = e.path().lexically_relative("configs").string();
    // truav's reward: the default controller, its comparison run, the robust controller and the
    // robustness cases (built on the default).
    const bool truav = name == "default.pbtxt" || name == "compare/truav.pbtxt" ||
                       name.rfind("robust", 0) == 0 || name.rfind("cases/", 0) == 0;
    EXPECT_EQ(r.variant() == REWARD_TRUAV, truav) << name;
    if (!truav) {
      EXPECT_EQ(r.d(), 0.1) << name;
      EXPECT_EQ(r.c_p(), -0.002) << name;
      EXPECT_EQ(r.c_vx(), 0.0009) << name;
      EXPECT_EQ(r.c_vyz(), -0.0003) << name;
      EXPECT_EQ(r.c_psi(), -0.067) << name;
      EXPECT_EQ(r.c_omega(), -0.0002) << name;
      EXPECT_EQ(r.c_a(), -0.0002) << name;
      EXPECT_EQ(r.c_da(), name == "compare/no_jitter.pbtxt" ? 0.0 : -0.00002) << name;
    }
  }
  EXPECT_GE(n, 15);
}

TEST_F(ConfigFiles, MissingFileIsNamed) {
  auto c = LoadRunConfig((dir_ / "nope.pbtxt").string());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("nope.pbtxt: cannot open"), std::string::npos) << c.message();
}

TEST_F(ConfigFiles, SyntaxErrorNamesFileAndLine) {
  const std::string text = PaperWith("mass_kg: 2.0", "mass_kg: 2.0 }}");
  const std::string path = Write("bad.pbtxt", text);
  auto c = LoadRunConfig(path);
  ASSERT_FALSE(c.ok());
  // The parser stops where the text stops making sense: the stray braces close `sim`, so the
  // next field is out of place.
  const int line = LineOf(text, "mass_kg: 2.0 }}");
  const std::string on = path + ":" + std::to_string(line) + ":";
  const std::string next = path + ":" + std::to_string(line + 1) + ":";
  EXPECT_TRUE(c.message().rfind(on, 0) == 0 || c.message().rfind(next, 0) == 0) << c.message();
  EXPECT_NE(c.message().find("ixx_kg_m2"), std::string::npos) << c.message();
}

TEST_F(ConfigFiles, UnknownFieldIsRefusedWithItsName) {
  const std::string text = PaperWith("mass_kg: 2.0", "mass_kg: 2.0\n    wingspan_typo: 3");
  auto c = LoadRunConfig(Write("bad.pbtxt", text));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("wingspan_typo"), std::string::npos) << c.message();
  EXPECT_NE(
      c.message().find(std::string(":") + std::to_string(LineOf(text, "wingspan_typo")) + ":"),
      std::string::npos)
      << c.message();
}

TEST_F(ConfigFiles, WrongTypeIsRefused) {
  auto c = LoadRunConfig(Write("bad.pbtxt", PaperWith("mass_kg: 2.0", "mass_kg: \"heavy\"")));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("mass_kg"), std::string::npos) << c.message();
  auto d = LoadRunConfig(Write("bad2.pbtxt", PaperWith("max_steps: 200", "max_steps: 2.5")));
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("max_steps"), std::string::npos) << d.message();
}

TEST_F(ConfigFiles, MissingFieldIsRefusedNotDefaulted) {
  auto c = LoadRunConfig(Write("bad.pbtxt", PaperWith("    cd0: 0.03\n", "")));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("sim.aero.cd0: missing"), std::string::npos) << c.message();
}

TEST_F(ConfigFiles, MissingRequiredSectionIsRefused) {
  auto c = LoadRunConfig(Write("empty.pbtxt", "# nothing\n"));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("missing section 'sim'"), std::string::npos) << c.message();
}

struct BadValue {
  const char* from;
  const char* to;
  const char* field;
  const char* located_at = nullptr;  // text on the line the error must point to; default `to`
};

class PhysicallyImpossible : public ConfigFiles, public ::testing::WithParamInterface<BadValue> {};

TEST_P(PhysicallyImpossible, IsRefusedWithFileLineAndField) {
  const BadValue& b = GetParam();
  const std::string text = PaperWith(b.from, b.to);
  const std::string path = Write("bad.pbtxt", text);
  auto c = LoadRunConfig(path);
  ASSERT_FALSE(c.ok()) << b.to;
  EXPECT_NE(c.message().find(b.field), std::string::npos) << c.message();
  const std::string where =
      path + ":" + std::to_string(LineOf(text, b.located_at ? b.located_at : b.to)) + ":";
  EXPECT_EQ(c.message().rfind(where, 0), 0u) << c.message() << " expected " << where;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PhysicallyImpossible,
    ::testing::Values(
        BadValue{"mass_kg: 2.0", "mass_kg: -1",
                 "sim.airframe.mass_kg: must be in [0.001, 10000] (got -1)"},
        BadValue{"mass_kg: 2.0", "mass_kg: 0",
                 "sim.airframe.mass_kg: must be in [0.001, 10000] (got 0)"},
        BadValue{"mass_kg: 2.0", "mass_kg: nan", "sim.airframe.mass_kg: must be finite"},
        BadValue{"ixx_kg_m2: 0.13", "ixx_kg_m2: -0.13", "positive definite"},
        BadValue{"ixy_kg_m2: 0", "ixy_kg_m2: 0.2", "positive definite", "ixx_kg_m2"},
        BadValue{"max_thrust_fraction_of_weight: 0.3", "max_thrust_fraction_of_weight: 0",
                 "sim.motors.max_thrust_fraction_of_weight: must be in [0.001, 100] (got 0)"},
        BadValue{"time_constant_s: 0.033", "time_constant_s: -0.01",
                 "sim.motors.time_constant_s: must be in [0, 10] (got -0.01)"},
        BadValue{"control_step_s: 0.02", "control_step_s: 0",
                 "sim.integration.control_step_s: must be in [1e-05, 1] (got 0)"},
        BadValue{"substeps: 3", "substeps: 0", "sim.integration.substeps: must be in [1, 1000]"},
        BadValue{"tilt_schedule: TILT_LINEAR", "tilt_schedule: TILT_SCHEDULE_UNSPECIFIED",
                 "sim.episode.tilt_schedule: unknown or unspecified"},
        BadValue{"tilt_schedule: TILT_LINEAR", "tilt_schedule: 17", "sim.episode.tilt_schedule"},
        BadValue{"variant: REWARD_PROPOSED", "variant: 0", "sim.reward.variant"},
        BadValue{"wing_area_m2: 0.50", "wing_area_m2: -0.5",
                 "sim.aero.wing_area_m2: must be in [0.0001, 1000] (got -0.5)"},
        BadValue{"z_max_m: 15", "z_max_m: -1", "sim.episode.bounds.z_max_m"},
        BadValue{"max_steps: 200", "max_steps: 0", "sim.episode.max_steps"},
        // Finite but absurd physics is refused too (it would only give NaN results).
        BadValue{"mass_kg: 2.0", "mass_kg: 1e300",
                 "sim.airframe.mass_kg: must be in [0.001, 10000]"},
        BadValue{"mass_kg: 2.0", "mass_kg: 1e-300", "sim.airframe.mass_kg: must be in"},
        BadValue{"control_step_s: 0.02", "control_step_s: 1e6",
                 "sim.integration.control_step_s: must be in"},
        BadValue{"ixx_kg_m2: 0.13", "ixx_kg_m2: 1e5",
                 "sim.airframe.ixx_kg_m2: must be in [-10000, 10000] (got 100000)"},
        BadValue{"wing_area_m2: 0.50", "wing_area_m2: 1e9", "sim.aero.wing_area_m2: must be in"},
        // The hold terms belong to REWARD_TRUAV: the paper's variants keep Table 3's reward.
        BadValue{"k_position: 0", "k_position: 0.1", "sim.reward.k_position: must be 0 unless"},
        BadValue{"k_speed: 0", "k_speed: 0.1", "sim.reward.k_speed: must be 0 unless"},
        BadValue{"k_attitude: 0", "k_attitude: 0.1", "sim.reward.k_attitude: must be 0 unless"},
        BadValue{"k_transition_success: 0", "k_transition_success: 1",
                 "sim.reward.k_transition_success: must be 0 unless"},
        BadValue{"k_position: 0", "k_position: -0.1",
                 "sim.reward.k_position: must be >= 0 (got -0.1)"},
        BadValue{"position_scale_m: 1", "position_scale_m: 0",
                 "sim.reward.position_scale_m: must be > 0"},
        BadValue{"speed_scale_m_s: 1", "speed_scale_m_s: -1",
                 "sim.reward.speed_scale_m_s: must be > 0"},
        BadValue{"attitude_scale_rad: 1", "attitude_scale_rad: 0",
                 "sim.reward.attitude_scale_rad: must be > 0"}),
    [](const ::testing::TestParamInfo<BadValue>& info) {
      std::string name;
      for (const char* c = info.param.to; *c; ++c) {
        if (std::isalnum(static_cast<unsigned char>(*c))) name += *c;
      }
      return name + "_" + std::to_string(info.index);
    });

TEST_F(ConfigFiles, UnknownEnumNameIsASyntaxError) {
  const std::string text = PaperWith("tilt_schedule: TILT_LINEAR", "tilt_schedule: TILT_CUBIC");
  auto c = LoadRunConfig(Write("bad.pbtxt", text));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("TILT_CUBIC"), std::string::npos) << c.message();
}

TEST_F(ConfigFiles, BaseChainOverridesFieldsAndLocatesErrorsInTheRightFile) {
  const std::string base = Write("base.pbtxt", ReadPaper());
  const std::string child = Write(
      "child.pbtxt", "base: \"base.pbtxt\"\nsim {\n  reward { variant: REWARD_STANDARD }\n}\n");
  auto c = LoadRunConfig(child);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c.value().sim().reward().variant(), REWARD_STANDARD);
  EXPECT_EQ(c.value().sim().reward().c_psi(), -0.067);  // inherited
  EXPECT_FALSE(c.value().has_base());

  const std::string bad = Write(
      "bad_child.pbtxt", "base: \"base.pbtxt\"\nsim {\n  airframe {\n    mass_kg: -3\n  }\n}\n");
  auto d = LoadRunConfig(bad);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.message().rfind(bad + ":4:", 0), 0u) << d.message();
}

// A missing '}' is named where the unclosed block opens, not as the next block being an unknown
// field of this one.
TEST_F(ConfigFiles, MissingClosingBraceNamesTheUnclosedBlock) {
  const std::string text =
      "# learn { is not code\nsim {\n  airframe {\n    mass_kg: 2.0\n"
      "    name: \"a { b\"\n  \nlearn {\n  seed: 1\n}\n";
  const std::string path = Write("unclosed.pbtxt", text);
  auto c = LoadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.message().rfind(path + ":3: this '{' is never closed", 0), 0u) << c.message();
  EXPECT_NE(c.message().find("[in: airframe {]"), std::string::npos) << c.message();
}

// Text given as a string (the fuzz target, tools) has no directory to resolve a base against.
TEST_F(ConfigFiles, ABaseInConfigTextIsRefused) {
  StatusOr<RunConfig> c = ParseRunConfig("base: \"paper.pbtxt\"\n", "given.pbtxt", {});
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("given.pbtxt: base: not allowed in a config given as text"),
            std::string::npos)
      << c.message();
}

TEST_F(ConfigFiles, ADirectoryIsNotAConfigFile) {
  std::filesystem::create_directories(dir_ / "configs.d");
  auto c = LoadRunConfig((dir_ / "configs.d").string());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("configs.d: is a directory"), std::string::npos) << c.message();
  const std::string child = Write("child.pbtxt", "base: \"configs.d\"\n");
  auto b = LoadRunConfig(child);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("is a directory"), std::string::npos) << b.message();
}

TEST_F(ConfigFiles, BaseCycleIsRefused) {
  Write("a.pbtxt", "base: \"b.pbtxt\"\n");
  const std::string b = Write("b.pbtxt", "base: \"a.pbtxt\"\n");
  auto c = LoadRunConfig(b);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("cycle"), std::string::npos) << c.message();
}

TEST_F(ConfigFiles, ParsedTextRoundTripsThroughToText) {
  auto c = LoadRunConfig("configs/paper.pbtxt");
  ASSERT_TRUE(c.ok()) << c.message();
  auto d = ParseRunConfig(ToText(c.value()), "roundtrip");
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d.value().SerializeAsString(), c.value().SerializeAsString());
}

// ---- Versions and defaults (common/proto/truav/config.proto's header) ----

const char kV1RunConfig[] = "tests/data/compat/v1/run/config.pbtxt";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A run config as truav-launch wrote it before configs had versions and defaults
// (tests/data/compat/v1/README.md) loads with today's loader: what it gives is kept, the fields
// added since get their defaults, and written again it is of today's version.
TEST_F(ConfigFiles, AKeptVersion1RunConfigLoadsWithTheDefaultsOfLaterFields) {
  const std::string text = ReadText(kV1RunConfig);
  ASSERT_NE(text.find("written by truav-launch"), std::string::npos) << kV1RunConfig;
  ASSERT_EQ(text.find("format_version"), std::string::npos) << "the kept file is of version 1";
  ASSERT_EQ(text.find("final_learning_rate_fraction"), std::string::npos);
  auto c = LoadRunConfig(kV1RunConfig, {"sim", "learn", "dist"});
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c.value().format_version(), kConfigFormatVersion);
  EXPECT_TRUE(c.value().learn().has_final_learning_rate_fraction());
  EXPECT_EQ(c.value().learn().final_learning_rate_fraction(), 0.0);
  // Everything else is the file's: the file parsed as it stands, plus the default and version.
  RunConfig as_written;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &as_written));
  testing::SetLaterLearnDefaults(as_written.mutable_learn());
  testing::SetLaterDistDefaults(as_written.mutable_dist());
  as_written.set_format_version(kConfigFormatVersion);
  EXPECT_EQ(c.value().SerializeAsString(), as_written.SerializeAsString());
  EXPECT_EQ(c.value().dist().run_tag(), "run_b82eb94426a7");
  EXPECT_EQ(c.value().learn().policy_net().hidden_width(), 32);
  // Written again, as truav-launch writes a run's config now: the version first, then all of it.
  const std::string again = ToText(c.value());
  EXPECT_EQ(again.rfind("format_version: " + std::to_string(kConfigFormatVersion) + "\n", 0), 0u)
      << again.substr(0, 80);
  EXPECT_NE(again.find("final_learning_rate_fraction: 0"), std::string::npos);
  auto d = ParseRunConfig(again, "again.pbtxt", {"sim", "learn", "dist"});
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d.value().SerializeAsString(), c.value().SerializeAsString());
}

// A file of a version this build does not know yet is refused by its version, naming both
// versions and where the file says it, even when it holds a field this build does not know.
TEST_F(ConfigFiles, ANewerFormatVersionIsRefusedNamingBothVersions) {
  const std::string newer = std::to_string(kConfigFormatVersion + 1);
  const std::string path =
      Write("future.pbtxt", "# from a newer truav\nformat_version: " + newer + "\n" +
                                PaperWith("mass_kg: 2.0", "mass_kg: 2.0\n    rotor_count: 6"));
  auto c = LoadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.code(), StatusCode::kInvalidArgument);
  const std::string expected = path + ":2:1: config format version " + newer +
                               " is newer than this build reads (1 to " +
                               std::to_string(kConfigFormatVersion) + ")";
  EXPECT_EQ(c.message().rfind(expected, 0), 0u) << c.message();
  EXPECT_EQ(c.message().find("rotor_count"), std::string::npos) << c.message();
  // In a base of the chain: the base is named.
  const std::string child = Write("child.pbtxt", "base: \"future.pbtxt\"\n");
  auto b = LoadRunConfig(child);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.message().rfind(path + ":2:1: config format version " + newer, 0), 0u) << b.message();
  // Given as text, and as a config stored elsewhere (UpgradeRunConfig).
  auto t = ParseRunConfig("format_version: " + newer + "\n" + ReadPaper(), "given.pbtxt");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.message().find("given.pbtxt:1:1: config format version " + newer), std::string::npos)
      << t.message();
  RunConfig stored = LoadRunConfig("configs/paper.pbtxt").value();
  stored.set_format_version(kConfigFormatVersion + 1);
  auto u = UpgradeRunConfig(stored, {"sim"}, "stored");
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.message().rfind("stored: config format version " + newer + " is newer", 0), 0u)
      << u.message();
  // Today's version and version 1 are read; 0 is no version.
  EXPECT_TRUE(ParseRunConfig("format_version: 1\n" + ReadPaper(), "v1").ok());
  EXPECT_TRUE(
      ParseRunConfig("format_version: " + std::to_string(kConfigFormatVersion) + "\n" + ReadPaper(),
                     "now")
          .ok());
  auto zero = ParseRunConfig("format_version: 0\n" + ReadPaper(), "zero.pbtxt");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.message().find("zero.pbtxt:1:1: format_version: must be >= 1"), std::string::npos)
      << zero.message();
}

// A field with a default may be left out; one that is given keeps its value, also from a base;
// a field without a default is still refused when missing, in every section.
TEST_F(ConfigFiles, OnlyAFieldWithADefaultMayBeLeftOut) {
  const std::string declared = "format_version: 2\n";
  auto given = ParseRunConfig(
      declared + PaperWith("  update_threads: 1\n",
                           "  update_threads: 1\n  final_learning_rate_fraction: 0.25\n"),
      "given.pbtxt", {"learn"});
  ASSERT_TRUE(given.ok()) << given.message();
  EXPECT_EQ(given.value().learn().final_learning_rate_fraction(), 0.25);
  Write("base.pbtxt",
        declared + PaperWith("  update_threads: 1\n",
                             "  update_threads: 1\n  final_learning_rate_fraction: 0.5\n"));
  auto inherited = LoadRunConfig(Write("child.pbtxt", "base: \"base.pbtxt\"\n"), {"learn"});
  ASSERT_TRUE(inherited.ok()) << inherited.message();
  EXPECT_EQ(inherited.value().learn().final_learning_rate_fraction(), 0.5);

  for (const auto& [line, field] : std::vector<std::pair<std::string, std::string>>{
           {"  gamma: 0.92\n", "learn.gamma"},
           {"  envs_per_actor: 64\n", "dist.envs_per_actor"},
           {"    k_m: 0.016\n", "sim.airframe.k_m"}}) {
    const std::string path = Write("missing.pbtxt", PaperWith(line, ""));
    auto c = LoadRunConfig(path, {"sim", "learn", "dist"});
    ASSERT_FALSE(c.ok()) << field;
    EXPECT_EQ(c.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(c.message(), path + ": " + field +
                               ": missing (this field has no default: it must be given; see "
                               "common/proto/truav/config.proto)");
  }
  // A config built in code is checked as it stands: ValidateRunConfig fills nothing, while
  // UpgradeRunConfig fills the default and refuses what has none.
  RunConfig built = given.value();
  built.mutable_learn()->clear_final_learning_rate_fraction();
  const Status v = ValidateRunConfig(built, {"learn"}, "built");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.message().find("built: learn.final_learning_rate_fraction: missing (its default 0"),
            std::string::npos)
      << v.message();
  auto up = UpgradeRunConfig(built, {"learn"}, "built");
  ASSERT_TRUE(up.ok()) << up.message();
  EXPECT_TRUE(up.value().learn().has_final_learning_rate_fraction());
  EXPECT_EQ(up.value().learn().final_learning_rate_fraction(), 0.0);
  built.mutable_learn()->clear_seed();
  auto no_default = UpgradeRunConfig(built, {"learn"}, "built");
  ASSERT_FALSE(no_default.ok());
  EXPECT_NE(no_default.message().find("built: learn.seed: missing (this field has no default"),
            std::string::npos)
      << no_default.message();
}

// A file that sets a field of a later version than it declares is refused where it sets it, so
// that every file an older build cannot read says so by its version.
TEST_F(ConfigFiles, AFieldOfALaterVersionNeedsTheFileToDeclareThatVersion) {
  const std::string text = PaperWith("  update_threads: 1\n",
                                     "  update_threads: 1\n  final_learning_rate_fraction: 0.1\n");
  const std::string path = Write("undeclared.pbtxt", text);
  auto c = LoadRunConfig(path, {"learn"});
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.message(),
            path + ":" + std::to_string(LineOf(text, "final_learning_rate_fraction")) +
                ":3: learn.final_learning_rate_fraction: added in config format version 2, but "
                "this file is of version 1 (it has no format_version): declare format_version: "
                "2 (or later) at its top");
  auto one = ParseRunConfig("format_version: 1\n" + text, "one.pbtxt", {"learn"});
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.message().find("this file is of version 1: declare"), std::string::npos)
      << one.message();
  auto declared = LoadRunConfig(Write("declared.pbtxt", "format_version: 2\n" + text), {"learn"});
  ASSERT_TRUE(declared.ok()) << declared.message();
  EXPECT_EQ(declared.value().learn().final_learning_rate_fraction(), 0.1);
  // Each file of a chain declares its own version: a version 2 child over a version 1 base.
  Write("paper_v1.pbtxt", ReadPaper());
  auto chain = LoadRunConfig(Write("child.pbtxt",
                                   "format_version: 2\nbase: \"paper_v1.pbtxt\"\n"
                                   "learn { final_learning_rate_fraction: 0.2 }\n"),
                             {"learn"});
  ASSERT_TRUE(chain.ok()) << chain.message();
  EXPECT_EQ(chain.value().learn().final_learning_rate_fraction(), 0.2);
}

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

void SchemaFields(const Descriptor* d, const std::string& prefix,
                  std::map<std::string, const FieldDescriptor*>* out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    (*out)[path] = f;
    if (f->message_type() != nullptr) SchemaFields(f->message_type(), path, out);
  }
}

// config.proto's rule, on the schema itself against the fields of version 1
// (tests/data/compat/v1/config_fields.txt): those are all still there and have no version;
// every other field has the version that added it (2 to kConfigFormatVersion) and a default, or
// is a section that may be absent.
TEST(ConfigSchema, EveryFieldAddedSinceVersion1HasItsVersionAndADefault) {
  std::set<std::string> v1;
  std::ifstream in("tests/data/compat/v1/config_fields.txt");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) v1.insert(line);
  }
  ASSERT_GE(v1.size(), 150u);
  std::map<std::string, const FieldDescriptor*> now;
  SchemaFields(RunConfig::descriptor(), "", &now);
  for (const std::string& path : v1) {
    ASSERT_TRUE(now.count(path)) << path
                                 << ": a field of version 1 is gone; files of version 1 "
                                    "that give it would no longer load";
    EXPECT_EQ(now[path]->options().GetExtension(since_version), 0u) << path;
  }
  std::set<std::string> added;
  for (const auto& [path, f] : now) {
    if (v1.count(path)) continue;
    added.insert(path);
    const uint32_t since = f->options().GetExtension(since_version);
    EXPECT_GE(since, 2u) << path << ": a field added since version 1 needs (since_version)";
    EXPECT_LE(since, kConfigFormatVersion) << path;
    const bool has_default = f->options().HasExtension(default_value);
    const bool absent_ok = f->options().GetExtension(may_be_absent);
    EXPECT_TRUE(has_default != absent_ok)
        << path
        << ": a field added since version 1 needs a (default_value), or (for a section) "
           "(may_be_absent), not both";
    EXPECT_TRUE(!absent_ok || f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) << path;
  }
  EXPECT_TRUE(added.count("format_version"));
  EXPECT_TRUE(added.count("learn.final_learning_rate_fraction"));
  EXPECT_TRUE(added.count("control.mpc.samples"));
}

// The control section: left out, every option at the schema's default; given in part, the rest
// at the defaults; validated either way.
TEST(ConfigSchema, TheControlSectionFillsItsDefaults) {
  auto none = ControlSection(RunConfig(), "none");
  ASSERT_TRUE(none.ok()) << none.message();
  EXPECT_EQ(none.value().mpc().samples(), 256);
  EXPECT_EQ(none.value().mpc().horizon_steps(), 40);
  EXPECT_EQ(none.value().feasibility().knots(), 20);
  EXPECT_EQ(none.value().feasibility().candidates(), 256);
  auto c = ParseRunConfig("format_version: 3\n" + ReadPaper() + "control { mpc { samples: 64 } }",
                          "paper+control");
  ASSERT_TRUE(c.ok()) << c.message();
  auto part = ControlSection(c.value(), "paper+control");
  ASSERT_TRUE(part.ok()) << part.message();
  EXPECT_EQ(part.value().mpc().samples(), 64);
  EXPECT_EQ(part.value().mpc().horizon_steps(), 40);
  RunConfig bad;
  bad.mutable_control()->mutable_mpc()->set_horizon_steps(2);
  auto refused = ControlSection(bad, "bad");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("control.mpc.knot_steps: must be <= control.mpc.horizon_steps"),
            std::string::npos)
      << refused.message();
}

// Clears every field that has a default, recursively; returns how many were set.
int ClearDefaulted(google::protobuf::Message* m) {
  int n = 0;
  const Descriptor* d = m->GetDescriptor();
  const google::protobuf::Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated() || !r->HasField(*m, f)) continue;
    if (f->options().HasExtension(default_value) && f->name() != "format_version") {
      r->ClearField(m, f);
      ++n;
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      n += ClearDefaulted(r->MutableMessage(m, f));
    }
  }
  return n;
}

// Every default parses and passes the rules: the config of every section and every disturbance
// part (configs/robust_full.pbtxt), each defaulted field left out, upgrades to a valid config whose
// fields hold the schema's defaults. robust_full bases default.pbtxt, which sets
// learn.hard_start_fraction and hard_start_max_replays and dist.stop_at_criterion.stop_success_rate
// (schema defaults 0, 3 and 0): they are reset first, so that every defaulted field holds its
// default.
TEST(ConfigSchema, EveryDefaultParsesAndPassesTheRules) {
  auto loaded = LoadRunConfig("configs/robust_full.pbtxt", {"sim", "learn", "dist"});
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  RunConfig full = loaded.value();
  ASSERT_TRUE(full.sim().disturbances().has_randomisation());
  full.mutable_learn()->set_hard_start_fraction(0);
  full.mutable_learn()->set_hard_start_max_replays(3);
  full.mutable_dist()->mutable_stop_at_criterion()->set_stop_success_rate(0);
  RunConfig cleared = full;
  ASSERT_GE(ClearDefaulted(&cleared), 1);
  EXPECT_FALSE(ValidateRunConfig(cleared, {"sim", "learn", "dist"}, "cleared").ok());
  auto up = UpgradeRunConfig(cleared, {"sim", "learn", "dist"}, "cleared");
  ASSERT_TRUE(up.ok()) << up.message();
  EXPECT_EQ(up.value().SerializeAsString(), full.SerializeAsString());
  EXPECT_EQ(up.value().learn().final_learning_rate_fraction(), 0.0);
  EXPECT_EQ(up.value().learn().hard_start_pool_size(), 1024);
  EXPECT_EQ(up.value().learn().start_curriculum_initial_scale(), 0.5);
}

}  // namespace
}  // namespace truav::config
