// The ranges of the config schema ([(range) = "..."], options.proto) and their generic check: the
// option's syntax, every bound of every field walked through the descriptors (refused just past
// it, not refused by its range at it), nested and repeated fields, and the rule tables' field
// paths, which resolve when the tables are built.
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/config/load.h"
#include "common/config/ranges.h"
#include "common/config/rules.h"
#include "truav/options.pb.h"

namespace truav::config {
namespace {

namespace pb = google::protobuf;

TEST(ConfigRange, ParsesIntervalsAndSingleBounds) {
  struct Case {
    const char* text;
    double lo, hi;
    bool lo_open, hi_open;
    const char* requirement;
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const Case& c : {
           Case{"[1, 4096]", 1, 4096, false, false, "must be in [1, 4096]"},
           Case{"(0, 1]", 0, 1, true, false, "must be in (0, 1]"},
           Case{"[0, 1)", 0, 1, false, true, "must be in [0, 1)"},
           Case{" ( -0.5 , 2.5e3 ) ", -0.5, 2500, true, true, "must be in (-0.5, 2500)"},
           Case{"[1e-3, 1e4]", 0.001, 10000, false, false, "must be in [0.001, 10000]"},
           Case{"[3, 3]", 3, 3, false, false, "must be in [3, 3]"},
           Case{"> 0", 0, inf, true, false, "must be > 0"},
           Case{">= -1", -1, inf, false, false, "must be >= -1"},
           Case{"< 5", -inf, 5, false, true, "must be < 5"},
           Case{"<=2", -inf, 2, false, false, "must be <= 2"},
       }) {
    SCOPED_TRACE(c.text);
    StatusOr<Range> r = ParseRange(c.text);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r.value().lo, c.lo);
    EXPECT_EQ(r.value().hi, c.hi);
    EXPECT_EQ(r.value().lo_open, c.lo_open);
    EXPECT_EQ(r.value().hi_open, c.hi_open);
    EXPECT_EQ(r.value().Requirement(), c.requirement);
  }
}

TEST(ConfigRange, ContainsAdmitsOnlyTheClosedBounds) {
  const Range closed = ParseRange("[0, 1]").value();
  const Range open = ParseRange("(0, 1)").value();
  for (double v : {0.0, 0.5, 1.0}) EXPECT_TRUE(closed.Contains(v)) << v;
  for (double v : {-1e-12, 1.0 + 1e-12}) EXPECT_FALSE(closed.Contains(v)) << v;
  EXPECT_TRUE(open.Contains(0.5));
  for (double v : {0.0, 1.0}) EXPECT_FALSE(open.Contains(v)) << v;
  EXPECT_FALSE(ParseRange("> 0").value().Contains(0));
  EXPECT_TRUE(ParseRange(">= 0").value().Contains(0));
  EXPECT_FALSE(ParseRange("[0, 1]").value().Contains(std::nan("")));
}

TEST(ConfigRange, AMalformedRangeIsRefusedSayingWhatIsWrong) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {
           Case{"", "empty"},
           Case{"1, 2", "expected an interval"},
           Case{"[1, 2", "expected an interval"},
           Case{"[1 2]", "expected an interval"},
           Case{"[a, 2]", "'a' is not a finite number"},
           Case{"[1, ]", "'' is not a finite number"},
           Case{"> x", "'x' is not a finite number"},
           Case{">= inf", "'inf' is not a finite number"},
           Case{"[2, 1]", "holds no value"},
           Case{"(1, 1]", "holds no value"},
       }) {
    SCOPED_TRACE(c.text);
    StatusOr<Range> r = ParseRange(c.text);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find(std::string("range \"") + c.text + "\""), std::string::npos)
        << r.message();
    EXPECT_NE(r.message().find(c.says), std::string::npos) << r.message();
  }
}

// Every range of the schema parses and sits on a number field, and the fields that had their
// bounds written by hand before carry one (among them both networks' through the shared Network
// message).
TEST(ConfigRange, TheSchemaDeclaresItsRangesOnNumberFields) {
  StatusOr<std::vector<FieldRange>> ranges = RangesUnder(RunConfig::descriptor());
  ASSERT_TRUE(ranges.ok()) << ranges.message();
  std::vector<std::string> fields;
  for (const FieldRange& r : ranges.value()) fields.push_back(r.field);
  for (const char* expected :
       {"sim.airframe.mass_kg", "sim.integration.substeps", "sim.disturbances.gusts.probability",
        "learn.policy_net.hidden_width", "learn.value_net.hidden_width", "learn.adam_beta1",
        "dist.domain_id", "dist.stop_at_criterion.episodes", "control.mpc.temperature",
        "control.feasibility.min_std"}) {
    EXPECT_NE(std::find(fields.begin(), fields.end(), expected), fields.end()) << expected;
  }
  EXPECT_GE(fields.size(), 120u);
}

// A config holding every section and every disturbance part, each valid.
const RunConfig& Full() {
  static const RunConfig full = [] {
    StatusOr<RunConfig> c = LoadRunConfig("configs/robust_full.pbtxt", {"sim", "learn", "dist"});
    EXPECT_TRUE(c.ok()) << c.message();
    if (!c.ok()) return RunConfig();
    StatusOr<ControlConfig> control = ControlSection(c.value(), "full");
    EXPECT_TRUE(control.ok()) << control.message();
    RunConfig out = c.value();
    if (control.ok()) *out.mutable_control() = control.value();
    return out;
  }();
  return full;
}

// `full` with the field at `path` set to `v` (in the field's own type; false when `v` is not a
// value of that type).
bool SetNumber(RunConfig* config, const FieldPath& path, double v) {
  pb::Message* m = config;
  for (size_t i = 0; i + 1 < path.size(); ++i) m = m->GetReflection()->MutableMessage(m, path[i]);
  const pb::FieldDescriptor* f = path.back();
  const pb::Reflection* r = m->GetReflection();
  auto fits = [v](double lo, double hi) { return v == std::floor(v) && v >= lo && v <= hi; };
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
      if (!fits(-2147483648.0, 2147483647.0)) return false;
      r->SetInt32(m, f, static_cast<int32_t>(v));
      return true;
    case pb::FieldDescriptor::CPPTYPE_INT64:
      if (!fits(-9e18, 9e18)) return false;
      r->SetInt64(m, f, static_cast<int64_t>(v));
      return true;
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      if (!fits(0, 4294967295.0)) return false;
      r->SetUInt32(m, f, static_cast<uint32_t>(v));
      return true;
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      if (!fits(0, 1.8e19)) return false;
      r->SetUInt64(m, f, static_cast<uint64_t>(v));
      return true;
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      r->SetDouble(m, f, v);
      return true;
    default:
      return false;
  }
}

bool IsInteger(const pb::FieldDescriptor* f) {
  return f->cpp_type() != pb::FieldDescriptor::CPPTYPE_DOUBLE &&
         f->cpp_type() != pb::FieldDescriptor::CPPTYPE_FLOAT;
}

// The nearest value of the field's type past `bound` (below it when `below`), or the bound
// itself when it is open; and the nearest value admitted at it.
double Past(const pb::FieldDescriptor* f, double bound, bool open, bool below) {
  if (open) return bound;
  if (IsInteger(f)) return below ? bound - 1 : bound + 1;
  return std::nextafter(bound, below ? -INFINITY : INFINITY);
}
double At(const pb::FieldDescriptor* f, double bound, bool open, bool below) {
  if (!open) return bound;
  if (IsInteger(f)) return below ? bound + 1 : bound - 1;
  return std::nextafter(bound, below ? INFINITY : -INFINITY);
}

std::string Quoted(const pb::FieldDescriptor* f, double v) {
  return IsInteger(f) ? std::to_string(static_cast<int64_t>(v)) : fmt::format("{}", v);
}

// Every finite bound of every range in the schema: the value just past it is refused, naming the
// field, the range and the value; the value at it is not refused by that range.
TEST(ConfigRange, EveryBoundOfTheSchemaIsRefusedJustPastItAndAdmittedAtIt) {
  ASSERT_TRUE(ValidateRunConfig(Full(), {"sim", "learn", "dist"}, "walk").ok());
  StatusOr<std::vector<FieldRange>> ranges = RangesUnder(RunConfig::descriptor());
  ASSERT_TRUE(ranges.ok()) << ranges.message();
  int bounds = 0;
  for (const FieldRange& fr : ranges.value()) {
    const pb::FieldDescriptor* f = fr.path.back();
    const std::string requirement = fr.range.Requirement();
    for (bool below : {true, false}) {
      const double bound = below ? fr.range.lo : fr.range.hi;
      if (std::isinf(bound)) continue;
      const bool open = below ? fr.range.lo_open : fr.range.hi_open;
      SCOPED_TRACE(fr.field + " " + requirement + (below ? " (lower bound)" : " (upper bound)"));
      RunConfig past = Full();
      const double p = Past(f, bound, open, below);
      if (SetNumber(&past, fr.path, p)) {  // (an unsigned field has no value below 0)
        const Status s = ValidateRunConfig(past, {"sim", "learn", "dist"}, "walk");
        EXPECT_EQ(s.message(),
                  fmt::format("walk: {}: {} (got {})", fr.field, requirement, Quoted(f, p)));
        ++bounds;
      }
      RunConfig at = Full();
      ASSERT_TRUE(SetNumber(&at, fr.path, At(f, bound, open, below)));
      const Status s = ValidateRunConfig(at, {"sim", "learn", "dist"}, "walk");
      EXPECT_EQ(s.message().find(fr.field + ": " + requirement), std::string::npos) << s.message();
    }
  }
  EXPECT_GE(bounds, 150);
}

// A schema of its own, built at run time, with ranges in a nested message, on a repeated number
// field and on a repeated message's field:
//   message Inner { optional double v = 1 [(range) = "> 0"]; }
//   message Outer { repeated int32 xs = 1 [(range) = "[0, 10]"]; optional Inner inner = 2;
//                   repeated Inner inners = 3; optional string name = 4; }
class NestedAndRepeated : public ::testing::Test {
 protected:
  void SetUp() override {
    pb::FileDescriptorProto file;
    file.set_name("ranges_test.proto");
    file.set_package("rangestest");
    pb::DescriptorProto* inner = file.add_message_type();
    inner->set_name("Inner");
    Field(inner, "v", 1, pb::FieldDescriptorProto::TYPE_DOUBLE, false, "> 0");
    pb::DescriptorProto* outer = file.add_message_type();
    outer->set_name("Outer");
    Field(outer, "xs", 1, pb::FieldDescriptorProto::TYPE_INT32, true, "[0, 10]");
    Field(outer, "inner", 2, pb::FieldDescriptorProto::TYPE_MESSAGE, false, "")
        ->set_type_name(".rangestest.Inner");
    Field(outer, "inners", 3, pb::FieldDescriptorProto::TYPE_MESSAGE, true, "")
        ->set_type_name(".rangestest.Inner");
    Field(outer, "name", 4, pb::FieldDescriptorProto::TYPE_STRING, false, "");
    ASSERT_NE(pool_.BuildFile(file), nullptr);
    outer_ = pool_.FindMessageTypeByName("rangestest.Outer");
    ASSERT_NE(outer_, nullptr);
    message_.reset(factory_.GetPrototype(outer_)->New());
  }
  static pb::FieldDescriptorProto* Field(pb::DescriptorProto* m, const char* name, int number,
                                         pb::FieldDescriptorProto::Type type, bool repeated,
                                         const char* range_text) {
    pb::FieldDescriptorProto* f = m->add_field();
    f->set_name(name);
    f->set_number(number);
    f->set_type(type);
    f->set_label(repeated ? pb::FieldDescriptorProto::LABEL_REPEATED
                          : pb::FieldDescriptorProto::LABEL_OPTIONAL);
    if (*range_text) f->mutable_options()->SetExtension(range, range_text);
    return f;
  }
  // The check's message, each location given as the dotted fields down to it ("<top>" if none).
  std::string Checked() const {
    const Status s = CheckRanges(*message_, [](const FieldPath& path) {
      std::string where;
      for (const pb::FieldDescriptor* f : path) where += (where.empty() ? "" : ".") + f->name();
      return where.empty() ? std::string("<top>") : where;
    });
    return s.ok() ? "ok" : s.message();
  }
  pb::Message& Msg() { return *message_; }
  const pb::FieldDescriptor* F(const char* name) const { return outer_->FindFieldByName(name); }

  pb::DescriptorPool pool_;
  pb::DynamicMessageFactory factory_{&pool_};
  const pb::Descriptor* outer_ = nullptr;
  std::unique_ptr<pb::Message> message_;
};

TEST_F(NestedAndRepeated, EachRepeatedElementIsCheckedAndNamedByItsIndex) {
  const pb::Reflection* r = Msg().GetReflection();
  for (int v : {0, 10, 3}) r->AddInt32(&Msg(), F("xs"), v);
  EXPECT_EQ(Checked(), "ok");
  r->AddInt32(&Msg(), F("xs"), 11);
  EXPECT_EQ(Checked(), "<top>: xs[3]: must be in [0, 10] (got 11)");
  r->SetRepeatedInt32(&Msg(), F("xs"), 3, -1);
  EXPECT_EQ(Checked(), "<top>: xs[3]: must be in [0, 10] (got -1)");
}

TEST_F(NestedAndRepeated, ANestedMessageAndEachRepeatedMessageAreWalked) {
  const pb::Reflection* r = Msg().GetReflection();
  pb::Message* inner = r->MutableMessage(&Msg(), F("inner"));
  const pb::FieldDescriptor* v = inner->GetDescriptor()->FindFieldByName("v");
  inner->GetReflection()->SetDouble(inner, v, 0.5);
  pb::Message* first = r->AddMessage(&Msg(), F("inners"));
  first->GetReflection()->SetDouble(first, v, 1);
  pb::Message* second = r->AddMessage(&Msg(), F("inners"));
  second->GetReflection()->SetDouble(second, v, 2);
  r->SetString(&Msg(), F("name"), "not checked");
  EXPECT_EQ(Checked(), "ok");
  second->GetReflection()->SetDouble(second, v, 0);
  EXPECT_EQ(Checked(), "<top>: inners[1].v: must be > 0 (got 0)");
  second->GetReflection()->SetDouble(second, v, 2);
  inner->GetReflection()->SetDouble(inner, v, -0.25);
  EXPECT_EQ(Checked(), "inner.v: inner.v: must be > 0 (got -0.25)");
}

TEST_F(NestedAndRepeated, AFieldLeftOutIsNotChecked) {
  // inner is absent, so inner.v (which would be 0, outside "> 0") is not checked.
  EXPECT_EQ(Checked(), "ok");
}

// A range on a field that is not a number, or one that does not parse, fails the check with an
// Internal error naming the field, not silently passing.
TEST(ConfigRange, ABadRangeInASchemaIsAnInternalErrorNamingTheField) {
  pb::FileDescriptorProto file;
  file.set_name("bad_ranges_test.proto");
  file.set_package("badranges");
  pb::DescriptorProto* m = file.add_message_type();
  m->set_name("M");
  pb::FieldDescriptorProto* s = m->add_field();
  s->set_name("s");
  s->set_number(1);
  s->set_type(pb::FieldDescriptorProto::TYPE_STRING);
  s->set_label(pb::FieldDescriptorProto::LABEL_OPTIONAL);
  s->mutable_options()->SetExtension(range, "[0, 1]");
  pb::FieldDescriptorProto* d = m->add_field();
  d->set_name("d");
  d->set_number(2);
  d->set_type(pb::FieldDescriptorProto::TYPE_DOUBLE);
  d->set_label(pb::FieldDescriptorProto::LABEL_OPTIONAL);
  d->mutable_options()->SetExtension(range, "[0, 1");
  pb::DescriptorPool pool;
  ASSERT_NE(pool.BuildFile(file), nullptr);
  const pb::Descriptor* desc = pool.FindMessageTypeByName("badranges.M");
  ASSERT_NE(desc, nullptr);

  StatusOr<const Range*> on_string = RangeOf(desc->FindFieldByName("s"));
  ASSERT_FALSE(on_string.ok());
  EXPECT_EQ(on_string.code(), StatusCode::kInternal);
  EXPECT_NE(on_string.message().find("badranges.M.s: (range) is only for number fields"),
            std::string::npos)
      << on_string.message();

  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> msg(factory.GetPrototype(desc)->New());
  msg->GetReflection()->SetDouble(msg.get(), desc->FindFieldByName("d"), 0.5);
  const Status checked = CheckRanges(*msg, [](const FieldPath&) { return std::string("x"); });
  ASSERT_FALSE(checked.ok());
  EXPECT_EQ(checked.code(), StatusCode::kInternal);
  EXPECT_NE(checked.message().find("badranges.M.d: range \"[0, 1\": expected an interval"),
            std::string::npos)
      << checked.message();
  const StatusOr<std::vector<FieldRange>> walked = RangesUnder(desc);
  EXPECT_FALSE(walked.ok());
}

// A rule's field path resolves when its table is built: a mistyped one is an error naming the
// rule and the part that does not resolve, before any config is checked.
TEST(ConfigRulePaths, AMistypedRulePathIsAnErrorWhenTheTableIsBuilt) {
  RuleSet r;
  const RuleSet::Getter get = [](const RunConfig& c) { return c.sim().airframe().mass_kg(); };
  r.Add(
      "sim.airframe.mass_kg", get, [](const RunConfig&) { return true; }, "fine");
  EXPECT_TRUE(r.status().ok()) << r.status().message();
  r.Add(
      "sim.airframe.mas_kg", get, [](const RunConfig&) { return true; }, "must be fine");
  ASSERT_FALSE(r.status().ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInternal);
  EXPECT_EQ(r.status().message(),
            "the rule \"sim.airframe.mas_kg: must be fine\" names no field of the config: "
            "sim.airframe.mas_kg: no field 'mas_kg' in truav.config.Airframe");
  r.Add(
      "learn.gama", get, [](const RunConfig&) { return true; }, "x");
  EXPECT_NE(r.status().message().find("mas_kg"), std::string::npos)
      << "the first unresolved rule is reported: " << r.status().message();
}

TEST(ConfigRulePaths, ResolveFieldNamesWhatDoesNotResolve) {
  const pb::Descriptor* root = RunConfig::descriptor();
  StatusOr<FieldPath> ok = ResolveField(root, "sim.episode.bounds.z_max_m");
  ASSERT_TRUE(ok.ok()) << ok.message();
  ASSERT_EQ(ok.value().size(), 4u);
  EXPECT_EQ(ok.value().back(), Bounds::descriptor()->FindFieldByName("z_max_m"));
  struct Case {
    const char* path;
    const char* says;
  };
  for (const Case& c : {
           Case{"sim.airframe.mas_kg", "no field 'mas_kg' in truav.config.Airframe"},
           Case{"simm.airframe.mass_kg", "no field 'simm' in truav.config.RunConfig"},
           Case{"sim.airframe", "names a message (truav.config.Airframe), not a value"},
           Case{"sim.airframe.mass_kg.x", "mass_kg is a value, not a message: it has no field 'x'"},
           Case{"sim..mass_kg", "no field '' in truav.config.SimConfig"},
           Case{"", "no field '' in truav.config.RunConfig"},
       }) {
    SCOPED_TRACE(c.path);
    StatusOr<FieldPath> p = ResolveField(root, c.path);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.message().find(c.says), std::string::npos) << p.message();
  }
}

// Every rule of the shipped tables names a field of its own section, resolved.
TEST(ConfigRulePaths, EveryShippedRuleResolvesInItsSection) {
  const std::pair<const char*, RuleSet (*)()> sections[] = {
      {"sim", SimRules}, {"learn", LearnRules}, {"dist", DistRules}, {"control", ControlRules}};
  for (const auto& [name, make] : sections) {
    const RuleSet r = make();
    EXPECT_TRUE(r.status().ok()) << name << ": " << r.status().message();
    for (const Rule& rule : r.rules()) {
      ASSERT_FALSE(rule.path.empty()) << rule.field;
      EXPECT_EQ(rule.path.front()->name(), name) << rule.field;
      EXPECT_EQ(ResolveField(RunConfig::descriptor(), rule.field).value(), rule.path);
    }
  }
}

}  // namespace
}  // namespace truav::config
