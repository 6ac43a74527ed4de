#include "common/config/load.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

namespace truav::config {
namespace {

namespace pb = google::protobuf;
using FieldPath = std::vector<const pb::FieldDescriptor*>;

// Collects the first error the text-format parser reports, with its (1-based) position.
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (error.empty()) {
      error = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  std::string error;
};

// One parsed file of a base chain, with where each of its fields was written.
struct ParsedFile {
  std::string name;
  RunConfig message;
  std::unique_ptr<pb::TextFormat::ParseInfoTree> locations;
};

std::string PathName(const FieldPath& path) {
  std::string s;
  for (const auto* f : path) s += (s.empty() ? "" : ".") + f->name();
  return s;
}

// "file:line:col" of the field at `path` in the last file of the chain that sets it, or the
// top-level file's name if no file sets it.
class Locator {
 public:
  explicit Locator(const std::vector<ParsedFile>* chain) : chain_(chain) {}

  std::string Where(const FieldPath& path) const {
    for (auto it = chain_->rbegin(); it != chain_->rend(); ++it) {
      const pb::Message* m = &it->message;
      const pb::TextFormat::ParseInfoTree* tree = it->locations.get();
      bool set = true;
      for (size_t i = 0; i < path.size() && set; ++i) {
        const pb::Reflection* r = m->GetReflection();
        if (!r->HasField(*m, path[i])) {
          set = false;
          break;
        }
        if (i + 1 < path.size()) {
          m = &r->GetMessage(*m, path[i]);
          tree = tree ? tree->GetTreeForNested(path[i], -1) : nullptr;
        } else if (tree) {
          pb::TextFormat::ParseLocation loc = tree->GetLocation(path[i], -1);
          if (loc.line >= 0) {
            return it->name + ":" + std::to_string(loc.line + 1) + ":" +
                   std::to_string(loc.column + 1);
          }
        }
      }
      if (set) return it->name;
    }
    return chain_->back().name;
  }

 private:
  const std::vector<ParsedFile>* chain_;
};

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  return ss.str();
}

Status ParseOne(const std::string& text, ParsedFile& out) {
  pb::TextFormat::Parser parser;
  FirstErrorCollector errors;
  out.locations = std::make_unique<pb::TextFormat::ParseInfoTree>();
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(out.locations.get());
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  if (!parser.ParseFromString(text, &out.message)) {
    return Status::Error(out.name + ":" + (errors.error.empty() ? "parse error" : errors.error));
  }
  return Status::Ok();
}

// Every singular field with presence must be set, recursively; enums must be known and not 0;
// every double finite.
Status CheckComplete(const pb::Message& m, FieldPath& path, const Locator& where) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    if (f->containing_type() == RunConfig::descriptor() && f->name() == "base") continue;
    path.push_back(f);
    if (!r->HasField(m, f)) {
      return Status::Error(where.Where(path) + ": " + PathName(path) + ": missing (every field " +
                           "must be given; see common/proto/truav/config.proto)");
    }
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      Status s = CheckComplete(r->GetMessage(m, f), path, where);
      if (!s.ok()) return s;
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
      double v = r->GetDouble(m, f);
      if (!std::isfinite(v)) {
        return Status::Error(where.Where(path) + ": " + PathName(path) + ": must be finite");
      }
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_ENUM) {
      int v = r->GetEnumValue(m, f);
      if (v == 0 || f->enum_type()->FindValueByNumber(v) == nullptr) {
        return Status::Error(where.Where(path) + ": " + PathName(path) + ": unknown or " +
                             "unspecified value " + std::to_string(v));
      }
    }
    path.pop_back();
  }
  return Status::Ok();
}

// Range checks of physically meaningful values. Each rule names a field by its path from sim.
struct Rule {
  std::string field;  // dotted path below SimConfig
  std::function<bool(const SimConfig&)> ok;
  std::string requirement;
  std::function<double(const SimConfig&)> value;
};

std::vector<Rule> Rules() {
  auto gt0 = [](auto get) { return [get](const SimConfig& s) { return get(s) > 0; }; };
  auto ge0 = [](auto get) { return [get](const SimConfig& s) { return get(s) >= 0; }; };
  std::vector<Rule> rules;
  auto add = [&](std::string field, auto get, std::function<bool(const SimConfig&)> ok,
                 std::string req) {
    rules.push_back({std::move(field), std::move(ok), std::move(req),
                     [get](const SimConfig& s) { return static_cast<double>(get(s)); }});
  };
#define TRUAV_GET(expr) [](const SimConfig& s) { return (expr); }
  auto positive = [&](std::string field, auto get) { add(field, get, gt0(get), "must be > 0"); };
  auto nonneg = [&](std::string field, auto get) { add(field, get, ge0(get), "must be >= 0"); };
  positive("airframe.mass_kg", TRUAV_GET(s.airframe().mass_kg()));
  positive("airframe.lx_m", TRUAV_GET(s.airframe().lx_m()));
  positive("airframe.ly_m", TRUAV_GET(s.airframe().ly_m()));
  nonneg("airframe.k_m", TRUAV_GET(s.airframe().k_m()));
  positive("airframe.gravity_m_s2", TRUAV_GET(s.airframe().gravity_m_s2()));
  nonneg("aero.air_density_kg_m3", TRUAV_GET(s.aero().air_density_kg_m3()));
  positive("aero.wing_area_m2", TRUAV_GET(s.aero().wing_area_m2()));
  positive("aero.wing_span_m", TRUAV_GET(s.aero().wing_span_m()));
  positive("aero.wing_chord_m", TRUAV_GET(s.aero().wing_chord_m()));
  positive("aero.oswald_efficiency", TRUAV_GET(s.aero().oswald_efficiency()));
  positive("aero.stall_alpha0_rad", TRUAV_GET(s.aero().stall_alpha0_rad()));
  positive("aero.stall_blend_rate", TRUAV_GET(s.aero().stall_blend_rate()));
  add("aero.wing_incidence_rad", TRUAV_GET(s.aero().wing_incidence_rad()),
      TRUAV_GET(std::abs(s.aero().wing_incidence_rad()) < 0.5), "must be within +-0.5 rad");
  positive("motors.max_thrust_fraction_of_weight",
           TRUAV_GET(s.motors().max_thrust_fraction_of_weight()));
  nonneg("motors.time_constant_s", TRUAV_GET(s.motors().time_constant_s()));
  positive("integration.control_step_s", TRUAV_GET(s.integration().control_step_s()));
  add("integration.substeps", TRUAV_GET(s.integration().substeps()),
      TRUAV_GET(s.integration().substeps() >= 1 && s.integration().substeps() <= 1000),
      "must be in [1, 1000]");
  add("episode.max_steps", TRUAV_GET(s.episode().max_steps()),
      TRUAV_GET(s.episode().max_steps() >= 1 && s.episode().max_steps() <= 100000),
      "must be in [1, 100000]");
  positive("episode.tilt_duration_s", TRUAV_GET(s.episode().tilt_duration_s()));
  nonneg("episode.initial.euler_max_abs_rad", TRUAV_GET(s.episode().initial().euler_max_abs_rad()));
  add("episode.initial.euler_max_abs_rad", TRUAV_GET(s.episode().initial().euler_max_abs_rad()),
      TRUAV_GET(s.episode().initial().euler_max_abs_rad() < 1.5),
      "must be < 1.5 rad (pitch must stay away from the Euler singularity)");
  nonneg("episode.initial.velocity_max_abs_m_s",
         TRUAV_GET(s.episode().initial().velocity_max_abs_m_s()));
  nonneg("episode.initial.y_max_abs_m", TRUAV_GET(s.episode().initial().y_max_abs_m()));
  nonneg("episode.initial.z_max_dev_m", TRUAV_GET(s.episode().initial().z_max_dev_m()));
  positive("episode.target.speed_m_s", TRUAV_GET(s.episode().target().speed_m_s()));
  add("episode.bounds.z_max_m", TRUAV_GET(s.episode().bounds().z_max_m()),
      TRUAV_GET(s.episode().bounds().z_max_m() > s.episode().bounds().z_min_m()),
      "must be above episode.bounds.z_min_m");
  add("episode.initial.z_max_dev_m", TRUAV_GET(s.episode().initial().z_max_dev_m()),
      TRUAV_GET(s.episode().target().z_m() - s.episode().initial().z_max_dev_m() >
                    s.episode().bounds().z_min_m() &&
                s.episode().target().z_m() + s.episode().initial().z_max_dev_m() <
                    s.episode().bounds().z_max_m()),
      "initial altitudes (target.z_m +- this) must lie inside the episode bounds");
  add("episode.initial.y_max_abs_m", TRUAV_GET(s.episode().initial().y_max_abs_m()),
      TRUAV_GET(std::abs(s.episode().target().y_m()) + s.episode().initial().y_max_abs_m() <
                s.episode().bounds().y_max_abs_m()),
      "initial y (target.y_m +- this) must lie inside episode.bounds.y_max_abs_m");
  positive("episode.bounds.roll_pitch_max_abs_rad",
           TRUAV_GET(s.episode().bounds().roll_pitch_max_abs_rad()));
  positive("episode.bounds.body_rate_max_rad_s",
           TRUAV_GET(s.episode().bounds().body_rate_max_rad_s()));
  nonneg("success.euler_max_abs_rad", TRUAV_GET(s.success().euler_max_abs_rad()));
  nonneg("success.z_max_dev_m", TRUAV_GET(s.success().z_max_dev_m()));
  nonneg("success.y_max_abs_m", TRUAV_GET(s.success().y_max_abs_m()));
#undef TRUAV_GET
  return rules;
}

FieldPath Resolve(const std::string& dotted) {
  FieldPath path{RunConfig::descriptor()->FindFieldByName("sim")};
  const pb::Descriptor* d = SimConfig::descriptor();
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    const pb::FieldDescriptor* f = d->FindFieldByName(part);
    path.push_back(f);
    if (f->message_type()) d = f->message_type();
  }
  return path;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

Status ValidateWith(const SimConfig& sim, const Locator& where) {
  RunConfig wrapper;
  *wrapper.mutable_sim() = sim;
  FieldPath path;
  Status s = CheckComplete(wrapper, path, where);
  if (!s.ok()) return s;
  for (const Rule& rule : Rules()) {
    if (!rule.ok(sim)) {
      FieldPath p = Resolve(rule.field);
      return Status::Error(where.Where(p) + ": " + PathName(p) + ": " + rule.requirement +
                           " (got " + Num(rule.value(sim)) + ")");
    }
  }
  const auto& a = sim.airframe();
  Eigen::Matrix3d J;
  J << a.ixx_kg_m2(), a.ixy_kg_m2(), a.ixz_kg_m2(), a.ixy_kg_m2(), a.iyy_kg_m2(), a.iyz_kg_m2(),
      a.ixz_kg_m2(), a.iyz_kg_m2(), a.izz_kg_m2();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J);
  if (eig.eigenvalues().minCoeff() <= 0) {
    FieldPath p = Resolve("airframe.ixx_kg_m2");
    return Status::Error(where.Where(p) + ": sim.airframe.i*_kg_m2: inertia tensor must be " +
                         "positive definite (smallest eigenvalue " +
                         Num(eig.eigenvalues().minCoeff()) + ")");
  }
  return Status::Ok();
}

}  // namespace

Status ValidateSimConfig(const SimConfig& sim, const std::string& where) {
  std::vector<ParsedFile> chain(1);
  chain[0].name = where;
  *chain[0].message.mutable_sim() = sim;
  return ValidateWith(sim, Locator(&chain));
}

StatusOr<RunConfig> ParseRunConfig(const std::string& text, const std::string& name) {
  std::vector<ParsedFile> chain(1);
  chain[0].name = name;
  Status s = ParseOne(text, chain[0]);
  if (!s.ok()) return s;
  if (chain[0].message.has_base()) {
    return Status::Error(name + ": base: not allowed in a config given as text");
  }
  s = ValidateWith(chain[0].message.sim(), Locator(&chain));
  if (!s.ok()) return s;
  return chain[0].message;
}

StatusOr<RunConfig> LoadRunConfig(const std::string& path) {
  // Parse the chain from the named file down to its root base.
  std::vector<ParsedFile> chain;  // most-derived first while collecting
  std::set<std::string> seen;
  std::string current = path;
  while (true) {
    std::error_code ec;
    std::string canonical = std::filesystem::weakly_canonical(current, ec).string();
    if (!seen.insert(canonical).second) {
      return Status::Error(chain.back().name + ": base: cycle through " + current);
    }
    StatusOr<std::string> text = ReadFile(current);
    if (!text.ok()) {
      if (!chain.empty()) return Status::Error(chain.back().name + ": base: " + text.message());
      return text.status();
    }
    ParsedFile file;
    file.name = current;
    Status s = ParseOne(text.value(), file);
    if (!s.ok()) return s;
    bool has_base = file.message.has_base();
    std::string base = file.message.base();
    chain.push_back(std::move(file));
    if (!has_base) break;
    current = (std::filesystem::path(current).parent_path() / base).string();
  }
  std::reverse(chain.begin(), chain.end());  // root first
  RunConfig merged;
  for (const ParsedFile& f : chain) merged.MergeFrom(f.message);
  merged.clear_base();
  Status s = ValidateWith(merged.sim(), Locator(&chain));
  if (!s.ok()) return s;
  return merged;
}

std::string ToText(const RunConfig& config) {
  std::string out;
  pb::TextFormat::PrintToString(config, &out);
  return out;
}

}  // namespace truav::config
