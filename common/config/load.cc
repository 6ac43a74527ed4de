#include "common/config/load.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

#include "common/config/ranges.h"
#include "common/config/rules.h"

namespace truav::config {
namespace {

namespace pb = google::protobuf;

// Collects the first error the text-format parser reports, with its (1-based) position.
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (error.empty()) {
      error = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
      this->line = line;
    }
  }
  std::string error;
  int line = -1;  // 0-based line of the first error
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

// Whether `file` sets the field at `path`; if so, *where = "file:line:col" (or the file's name
// when its position is not known).
bool LocateIn(const ParsedFile& file, const FieldPath& path, std::string* where) {
  const pb::Message* m = &file.message;
  const pb::TextFormat::ParseInfoTree* tree = file.locations.get();
  for (size_t i = 0; i < path.size(); ++i) {
    const pb::Reflection* r = m->GetReflection();
    if (!r->HasField(*m, path[i])) return false;
    if (i + 1 < path.size()) {
      m = &r->GetMessage(*m, path[i]);
      tree = tree ? tree->GetTreeForNested(path[i], -1) : nullptr;
    } else if (tree) {
      pb::TextFormat::ParseLocation loc = tree->GetLocation(path[i], -1);
      if (loc.line >= 0) {
        *where =
            file.name + ":" + std::to_string(loc.line + 1) + ":" + std::to_string(loc.column + 1);
        return true;
      }
    }
  }
  *where = file.name;
  return true;
}

// "file:line:col" of the field at `path` in the last file of the chain that sets it, or the
// top-level file's name if no file sets it (a field filled with its default, say).
class Locator {
 public:
  explicit Locator(const std::vector<ParsedFile>* chain) : chain_(chain) {}

  std::string Where(const FieldPath& path) const {
    std::string where;
    for (auto it = chain_->rbegin(); it != chain_->rend(); ++it) {
      if (LocateIn(*it, path, &where)) return where;
    }
    return chain_->back().name;
  }

 private:
  const std::vector<ParsedFile>* chain_;
};

StatusOr<std::string> ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return Status::InvalidArgument("{}: is a directory, not a config file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("{}: cannot open config file", path);
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Unavailable("{}: read error", path);
  return ss.str();
}

// A '{' that is never closed (outside comments and strings) as "<line>: ...", or "". The parser
// itself would report a missing '}' only where the next block's name is read as an unknown
// field of the unclosed one.
std::string UnbalancedBrace(const std::string& text) {
  std::vector<int> open;  // 1-based lines of the '{' not yet closed
  int line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') {
      ++line;
    } else if (ch == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (ch == '"' || ch == '\'') {
      for (++i; i < text.size() && text[i] != ch && text[i] != '\n'; ++i) {
        if (text[i] == '\\') ++i;
      }
      if (i < text.size() && text[i] == '\n') ++line;
    } else if (ch == '{') {
      open.push_back(line);
    } else if (ch == '}') {
      if (open.empty()) return "";  // a stray '}': the parser reports it where it stands
      open.pop_back();
    }
  }
  if (open.empty()) return "";
  return std::to_string(open.back()) + ": this '{' is never closed (a '}' is missing)";
}

// The format_version a config text declares at its top level, found by its tokens alone (so
// that a file of a newer version, with fields or values this build does not know, is refused by
// its version and not by the first unknown name): 0 when it declares none or not as a number.
struct DeclaredVersion {
  uint64_t version = 0;
  int line = 0;  // 1-based
  int column = 0;
};
DeclaredVersion ScanDeclaredVersion(const std::string& text) {
  class Quiet : public pb::io::ErrorCollector {
   public:
    void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
  } quiet;
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  pb::io::Tokenizer tokens(&input, &quiet);
  tokens.set_comment_style(pb::io::Tokenizer::SH_COMMENT_STYLE);
  int depth = 0;
  DeclaredVersion found;
  while (tokens.Next()) {
    const pb::io::Tokenizer::Token& t = tokens.current();
    if (t.type == pb::io::Tokenizer::TYPE_SYMBOL) {
      if (t.text == "{" || t.text == "<") ++depth;
      if ((t.text == "}" || t.text == ">") && depth > 0) --depth;
      continue;
    }
    if (depth != 0 || t.type != pb::io::Tokenizer::TYPE_IDENTIFIER || t.text != "format_version")
      continue;
    const int line = t.line, column = t.column;
    if (!tokens.Next() || tokens.current().text != ":" || !tokens.Next()) break;
    uint64_t v = 0;
    if (tokens.current().type == pb::io::Tokenizer::TYPE_INTEGER &&
        pb::io::Tokenizer::ParseInteger(tokens.current().text, UINT64_MAX, &v)) {
      found = {v, line + 1, column + 1};
    }
    break;
  }
  return found;
}

std::string VersionTooNew(uint64_t version) {
  return fmt::format(
      "config format version {} is newer than this build reads (1 to {}): the file was written "
      "for a newer truav; load it with that build",
      version, kConfigFormatVersion);
}

// The version a parsed file declares (absent: 1); refuses 0 and versions newer than this
// build's.
StatusOr<uint32_t> FileVersion(const ParsedFile& file) {
  if (!file.message.has_format_version()) return uint32_t{1};
  std::string where;
  LocateIn(file, {RunConfig::descriptor()->FindFieldByName("format_version")}, &where);
  const uint32_t v = file.message.format_version();
  if (v == 0) {
    return Status::InvalidArgument(
        "{}: format_version: must be >= 1 (got 0; a file without "
        "format_version is version 1)",
        where);
  }
  if (v > kConfigFormatVersion) return Status::InvalidArgument("{}: {}", where, VersionTooNew(v));
  return v;
}

// Every field `file` sets must exist in the version it declares: a field added in version N
// (since_version) needs format_version >= N, so that a build older than N refuses the file by
// its version instead of by an unknown field.
Status CheckSinceVersions(const ParsedFile& file, uint32_t version, const pb::Message& m,
                          FieldPath& path) {
  std::vector<const pb::FieldDescriptor*> set;
  m.GetReflection()->ListFields(m, &set);
  for (const pb::FieldDescriptor* f : set) {
    if (f->containing_type() == RunConfig::descriptor() && f->name() == "format_version") continue;
    path.push_back(f);
    const uint32_t since = f->options().GetExtension(since_version);
    if (since > version) {
      std::string where;
      LocateIn(file, path, &where);
      return Status::InvalidArgument(
          "{}: {}: added in config format version {}, but this file is of version {}{}: declare "
          "format_version: {} (or later) at its top",
          where, PathName(path), since, version,
          file.message.has_format_version() ? "" : " (it has no format_version)", since);
    }
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      RETURN_IF_ERROR(CheckSinceVersions(file, version, m.GetReflection()->GetMessage(m, f), path));
    }
    path.pop_back();
  }
  return Status::Ok();
}

// Fills every missing field of `m` (recursively, into the messages present) whose schema
// declares a default_value; a message left out stays out unless it has a default itself.
Status FillDefaults(pb::Message* m, FieldPath& path) {
  const pb::Descriptor* d = m->GetDescriptor();
  const pb::Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    path.push_back(f);
    if (!r->HasField(*m, f) && f->options().HasExtension(default_value)) {
      const std::string& text = f->options().GetExtension(default_value);
      if (!pb::TextFormat::ParseFieldValueFromString(text, f, m) || !r->HasField(*m, f)) {
        return Status::Internal(
            "{}: the schema's default_value '{}' does not parse as this field's value "
            "(common/proto/truav)",
            PathName(path), text);
      }
    }
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && r->HasField(*m, f)) {
      RETURN_IF_ERROR(FillDefaults(r->MutableMessage(m, f), path));
    }
    path.pop_back();
  }
  return Status::Ok();
}

// A config of any version read, in this build's format: the defaults of the present sections
// filled, format_version set to this build's.
Status Upgrade(RunConfig* config) {
  const pb::Descriptor* d = RunConfig::descriptor();
  const pb::Reflection* r = config->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE || !r->HasField(*config, f)) continue;
    FieldPath path{f};
    RETURN_IF_ERROR(FillDefaults(r->MutableMessage(config, f), path));
  }
  config->set_format_version(kConfigFormatVersion);
  return Status::Ok();
}

// Parses one file and checks its version: refused when newer than this build's, and when it
// sets a field of a later version than it declares.
Status ParseOne(const std::string& text, ParsedFile& out) {
  if (const DeclaredVersion v = ScanDeclaredVersion(text); v.version > kConfigFormatVersion) {
    return Status::InvalidArgument("{}:{}:{}: {}", out.name, v.line, v.column,
                                   VersionTooNew(v.version));
  }
  pb::TextFormat::Parser parser;
  FirstErrorCollector errors;
  out.locations = std::make_unique<pb::TextFormat::ParseInfoTree>();
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(out.locations.get());
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  if (!parser.ParseFromString(text, &out.message)) {
    if (const std::string brace = UnbalancedBrace(text); !brace.empty()) {
      const int at = std::stoi(brace) - 1;
      std::istringstream lines(text);
      std::string quoted;
      for (int i = 0; i <= at && std::getline(lines, quoted); ++i) {
      }
      const size_t first = quoted.find_first_not_of(" \t");
      return Status::InvalidArgument(
          "{}:{}{}", out.name, brace,
          (first != std::string::npos ? "  [in: " + quoted.substr(first) + "]" : ""));
    }
    std::string message = out.name + ":" + (errors.error.empty() ? "parse error" : errors.error);
    // Quote the offending line, so the field is named even when the parser's message is
    // only about a token ("Expected double, got: ...").
    if (errors.line >= 0) {
      std::istringstream lines(text);
      std::string line;
      for (int i = 0; i <= errors.line && std::getline(lines, line); ++i) {
      }
      const size_t first = line.find_first_not_of(" \t");
      if (first != std::string::npos) message += "  [in: " + line.substr(first) + "]";
    }
    return Status::InvalidArgument("{}", message);
  }
  ASSIGN_OR_RETURN(const uint32_t version, FileVersion(out));
  FieldPath path;
  return CheckSinceVersions(out, version, out.message, path);
}

// Every singular field with presence must be set, recursively, except a section marked
// may_be_absent that is left out (the loader has filled the fields that have a default by now);
// enums must be known and not 0; every double finite.
Status CheckComplete(const pb::Message& m, FieldPath& path, const Locator& where) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    if (f->containing_type() == RunConfig::descriptor() && f->name() == "base") continue;
    if (!r->HasField(m, f) && f->options().GetExtension(may_be_absent)) continue;
    path.push_back(f);
    if (!r->HasField(m, f)) {
      if (f->options().HasExtension(default_value)) {
        return Status::InvalidArgument(
            "{}: {}: missing (its default {} is filled by the loader and by UpgradeRunConfig, "
            "not by ValidateRunConfig)",
            where.Where(path), PathName(path), f->options().GetExtension(default_value));
      }
      return Status::InvalidArgument(
          "{}: {}: missing (this field has no default: it must be given; see "
          "common/proto/truav/config.proto)",
          where.Where(path), PathName(path));
    }
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      Status s = CheckComplete(r->GetMessage(m, f), path, where);
      if (!s.ok()) return s;
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
      double v = r->GetDouble(m, f);
      if (!std::isfinite(v)) {
        return Status::InvalidArgument("{}: {}: must be finite", where.Where(path), PathName(path));
      }
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_ENUM) {
      int v = r->GetEnumValue(m, f);
      if (v == 0 || f->enum_type()->FindValueByNumber(v) == nullptr) {
        return Status::InvalidArgument("{}: {}: unknown or unspecified value {}", where.Where(path),
                                       PathName(path), v);
      }
    }
    path.pop_back();
  }
  return Status::Ok();
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The rule set of each top-level section of RunConfig, built once. Every rule's field resolves
// against the descriptors and lies in its section, and every (range) of the schema parses, or
// every validation fails, before it checks anything, with an Internal error naming the rule or
// the field.
struct Section {
  const pb::FieldDescriptor* field;  // of RunConfig
  RuleSet rules;
};
struct RuleTables {
  std::vector<Section> sections;
  Status status = Status::Ok();
};
const RuleTables& Tables() {
  static const RuleTables tables = [] {
    RuleTables t;
    t.status = RangesUnder(RunConfig::descriptor()).status();
    const std::pair<const char*, RuleSet (*)()> kSections[] = {
        {"sim", SimRules},
        {"learn", LearnRules},
        {"dist", DistRules},
        {"control", ControlRules},
    };
    for (const auto& [name, make] : kSections) {
      Section section{RunConfig::descriptor()->FindFieldByName(name), make()};
      if (t.status.ok()) t.status = section.rules.status();
      for (const Rule& rule : section.rules.rules()) {
        if (t.status.ok() && !rule.path.empty() && rule.path.front() != section.field) {
          t.status = Status::Internal(
              "the rule \"{}: {}\" is in the rules of the {} section but names a field of "
              "another",
              rule.field, rule.requirement, name);
        }
      }
      t.sections.push_back(std::move(section));
    }
    return t;
  }();
  return tables;
}

Status CheckInertia(const RunConfig& c, const Locator& where) {
  const auto& a = c.sim().airframe();
  Eigen::Matrix3d J;
  J << a.ixx_kg_m2(), a.ixy_kg_m2(), a.ixz_kg_m2(), a.ixy_kg_m2(), a.iyy_kg_m2(), a.iyz_kg_m2(),
      a.ixz_kg_m2(), a.iyz_kg_m2(), a.izz_kg_m2();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J);
  if (eig.eigenvalues().minCoeff() <= 0) {
    ASSIGN_OR_RETURN(const FieldPath p,
                     ResolveField(RunConfig::descriptor(), "sim.airframe.ixx_kg_m2"));
    return Status::InvalidArgument(
        "{}: sim.airframe.i*_kg_m2: inertia tensor must be positive definite (smallest eigenvalue "
        "{})",
        where.Where(p), Num(eig.eigenvalues().minCoeff()));
  }
  return Status::Ok();
}

Status ValidateWith(const RunConfig& config, const std::vector<std::string>& required,
                    const Locator& where) {
  const RuleTables& tables = Tables();
  RETURN_IF_ERROR(tables.status);
  const pb::Descriptor* d = RunConfig::descriptor();
  const pb::Reflection* r = config.GetReflection();
  if (config.has_format_version() &&
      (config.format_version() == 0 || config.format_version() > kConfigFormatVersion)) {
    return Status::InvalidArgument("{}: format_version {}: this build reads 1 to {}",
                                   where.Where({}), config.format_version(), kConfigFormatVersion);
  }
  for (const std::string& name : required) {
    const pb::FieldDescriptor* f = d->FindFieldByName(name);
    if (f == nullptr || !r->HasField(config, f)) {
      return Status::InvalidArgument(
          "{}: missing section '{}' (this program needs it; see common/proto/truav/config.proto)",
          where.Where({}), name);
    }
  }
  // Every field of a present section must be given.
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE || !r->HasField(config, f)) continue;
    FieldPath path{f};
    Status s = CheckComplete(r->GetMessage(config, f), path, where);
    if (!s.ok()) return s;
  }
  // Each value in its field's range (the schema's (range) options), then the rules across
  // fields of every section present.
  RETURN_IF_ERROR(
      CheckRanges(config, [&where](const FieldPath& path) { return where.Where(path); }));
  for (const Section& section : tables.sections) {
    if (!r->HasField(config, section.field)) continue;
    for (const Rule& rule : section.rules.rules()) {
      if (!rule.ok(config)) {
        return Status::InvalidArgument("{}: {}: {} (got {})", where.Where(rule.path),
                                       PathName(rule.path), rule.requirement,
                                       Num(rule.value(config)));
      }
    }
  }
  if (config.has_sim()) return CheckInertia(config, where);
  return Status::Ok();
}

}  // namespace

Status ValidateRunConfig(const RunConfig& config, const std::vector<std::string>& required,
                         const std::string& where) {
  std::vector<ParsedFile> chain(1);
  chain[0].name = where;
  chain[0].message = config;
  return ValidateWith(config, required, Locator(&chain));
}

StatusOr<RunConfig> UpgradeRunConfig(RunConfig config, const std::vector<std::string>& required,
                                     const std::string& where) {
  std::vector<ParsedFile> chain(1);
  chain[0].name = where;
  chain[0].message = std::move(config);
  RunConfig& c = chain[0].message;
  if (c.has_format_version() && c.format_version() > kConfigFormatVersion) {
    return Status::InvalidArgument("{}: {}", where, VersionTooNew(c.format_version()));
  }
  RETURN_IF_ERROR(Upgrade(&c));
  RETURN_IF_ERROR(ValidateWith(c, required, Locator(&chain)));
  return std::move(c);
}

StatusOr<RunConfig> ParseRunConfig(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& required) {
  std::vector<ParsedFile> chain(1);
  chain[0].name = name;
  Status s = ParseOne(text, chain[0]);
  if (!s.ok()) return s;
  if (chain[0].message.has_base()) {
    return Status::InvalidArgument("{}: base: not allowed in a config given as text", name);
  }
  RETURN_IF_ERROR(Upgrade(&chain[0].message));
  s = ValidateWith(chain[0].message, required, Locator(&chain));
  if (!s.ok()) return s;
  return chain[0].message;
}

StatusOr<RunConfig> LoadRunConfig(const std::string& path,
                                  const std::vector<std::string>& required) {
  // Parse the chain from the named file down to its root base.
  std::vector<ParsedFile> chain;  // most-derived first while collecting
  std::set<std::string> seen;
  std::string current = path;
  while (true) {
    std::error_code ec;
    std::string canonical = std::filesystem::weakly_canonical(current, ec).string();
    if (!seen.insert(canonical).second) {
      return Status::InvalidArgument("{}: base: cycle through {}", chain.back().name, current);
    }
    StatusOr<std::string> text = ReadFile(current);
    if (!text.ok()) {
      if (!chain.empty())
        return Status::InvalidArgument("{}: base: {}", chain.back().name, text.message());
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
  // Defaults after the merge: a field any file of the chain gives keeps that value.
  RETURN_IF_ERROR(Upgrade(&merged));
  Status s = ValidateWith(merged, required, Locator(&chain));
  if (!s.ok()) return s;
  return merged;
}

StatusOr<ControlConfig> ControlSection(const RunConfig& config, const std::string& where) {
  RunConfig c;
  if (config.has_control()) *c.mutable_control() = config.control();
  c.mutable_control();
  ASSIGN_OR_RETURN(RunConfig up, UpgradeRunConfig(std::move(c), {"control"}, where));
  return up.control();
}

std::string ToText(const RunConfig& config) {
  RunConfig rest = config;
  rest.clear_format_version();
  std::string out;
  pb::TextFormat::PrintToString(rest, &out);
  return fmt::format("format_version: {}\n", kConfigFormatVersion) + out;
}

}  // namespace truav::config
