// Loading and validating config files: every error names the file, the line and the field.
#include "common/config/load.h"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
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
  EXPECT_NEAR(s.episode().initial().euler_max_abs_rad() * 180 / 3.14159265358979323846, 30.0, 1e-12);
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
  EXPECT_NE(c.message().find(std::string(":") + std::to_string(LineOf(text, "wingspan_typo")) + ":"),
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
        BadValue{"mass_kg: 2.0", "mass_kg: -1", "sim.airframe.mass_kg: must be > 0"},
        BadValue{"mass_kg: 2.0", "mass_kg: 0", "sim.airframe.mass_kg: must be > 0"},
        BadValue{"mass_kg: 2.0", "mass_kg: nan", "sim.airframe.mass_kg: must be finite"},
        BadValue{"ixx_kg_m2: 0.13", "ixx_kg_m2: -0.13", "positive definite"},
        BadValue{"ixy_kg_m2: 0", "ixy_kg_m2: 0.2", "positive definite", "ixx_kg_m2"},
        BadValue{"max_thrust_fraction_of_weight: 0.3", "max_thrust_fraction_of_weight: 0",
                 "sim.motors.max_thrust_fraction_of_weight: must be > 0"},
        BadValue{"time_constant_s: 0.033", "time_constant_s: -0.01",
                 "sim.motors.time_constant_s: must be >= 0"},
        BadValue{"control_step_s: 0.02", "control_step_s: 0",
                 "sim.integration.control_step_s: must be > 0"},
        BadValue{"substeps: 3", "substeps: 0", "sim.integration.substeps: must be in [1, 1000]"},
        BadValue{"tilt_schedule: TILT_LINEAR", "tilt_schedule: TILT_SCHEDULE_UNSPECIFIED",
                 "sim.episode.tilt_schedule: unknown or unspecified"},
        BadValue{"tilt_schedule: TILT_LINEAR", "tilt_schedule: 17",
                 "sim.episode.tilt_schedule"},
        BadValue{"variant: REWARD_PROPOSED", "variant: 0", "sim.reward.variant"},
        BadValue{"wing_area_m2: 0.50", "wing_area_m2: -0.5", "sim.aero.wing_area_m2: must be > 0"},
        BadValue{"z_max_m: 15", "z_max_m: -1", "sim.episode.bounds.z_max_m"},
        BadValue{"max_steps: 200", "max_steps: 0", "sim.episode.max_steps"},
        // Finite but absurd physics is refused too (it would only give NaN results).
        BadValue{"mass_kg: 2.0", "mass_kg: 1e300", "sim.airframe.mass_kg: must be in [0.001, 10000]"},
        BadValue{"mass_kg: 2.0", "mass_kg: 1e-300", "sim.airframe.mass_kg: must be in"},
        BadValue{"control_step_s: 0.02", "control_step_s: 1e6",
                 "sim.integration.control_step_s: must be in"},
        BadValue{"ixx_kg_m2: 0.13", "ixx_kg_m2: 1e5", "sim.airframe.ixx_kg_m2: must be at most 10000"},
        BadValue{"wing_area_m2: 0.50", "wing_area_m2: 1e9", "sim.aero.wing_area_m2: must be in"},
        // The hold terms belong to REWARD_TRUAV: the paper's variants keep Table 3's reward.
        BadValue{"k_position: 0", "k_position: 0.1", "sim.reward.k_position: must be 0 unless"},
        BadValue{"k_speed: 0", "k_speed: 0.1", "sim.reward.k_speed: must be 0 unless"},
        BadValue{"k_attitude: 0", "k_attitude: 0.1", "sim.reward.k_attitude: must be 0 unless"},
        BadValue{"k_transition_success: 0", "k_transition_success: 1",
                 "sim.reward.k_transition_success: must be 0 unless"},
        BadValue{"k_position: 0", "k_position: -0.1", "sim.reward.k_position: must be >= 0"},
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
  const std::string child =
      Write("child.pbtxt", "base: \"base.pbtxt\"\nsim {\n  reward { variant: REWARD_STANDARD }\n}\n");
  auto c = LoadRunConfig(child);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c.value().sim().reward().variant(), REWARD_STANDARD);
  EXPECT_EQ(c.value().sim().reward().c_psi(), -0.067);  // inherited
  EXPECT_FALSE(c.value().has_base());

  const std::string bad = Write("bad_child.pbtxt",
                                "base: \"base.pbtxt\"\nsim {\n  airframe {\n    mass_kg: -3\n  }\n}\n");
  auto d = LoadRunConfig(bad);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.message().rfind(bad + ":4:", 0), 0u) << d.message();
}

// A missing '}' is named where the unclosed block opens, not as the next block being an unknown
// field of this one.
TEST_F(ConfigFiles, MissingClosingBraceNamesTheUnclosedBlock) {
  const std::string text = "# learn { is not code\nsim {\n  airframe {\n    mass_kg: 2.0\n"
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

}  // namespace
}  // namespace truav::config
