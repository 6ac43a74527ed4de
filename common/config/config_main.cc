// truav-config: prints fields of a run config after the loader has resolved its `base` chain and
// validated it (common/config/load.h), so that scripts read the values the programs use.
//
//   truav-config --get learn.seed --get dist.max_iterations configs/compare/proposed.pbtxt
//
// prints one value per --get, one per line, in the order given. Numbers are printed so that they
// read back exactly, enums by name (ALGORITHM_PPO), bools as true/false, a message field as its
// text format on one line. A field that does not exist, or that the config leaves unset (a
// section it may leave out), and a config the loader refuses are errors naming the field or the
// file, with exit status 1.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/load.h"

namespace {

namespace pb = google::protobuf;
using truav::Status;
using truav::StatusOr;

std::string FieldNames(const pb::Descriptor* d) {
  std::string s;
  for (int i = 0; i < d->field_count(); ++i) s += (i ? ", " : "") + d->field(i)->name();
  return s;
}

std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
  return std::string(buf, r.ptr);
}

// The value of `dotted` (e.g. "sim.airframe.mass_kg") in `config`, as text.
StatusOr<std::string> Get(const truav::config::RunConfig& config, const std::string& dotted,
                          const std::string& file) {
  auto error = [&](const std::string& why) {
    return Status::InvalidArgument("{}: {}: {}", file, dotted, why);
  };
  if (dotted.empty()) return error("empty field path");
  std::vector<std::string> parts;
  {
    std::stringstream ss(dotted);
    std::string part;
    while (std::getline(ss, part, '.')) parts.push_back(part);
    if (dotted.back() == '.') parts.push_back("");
  }
  const pb::Message* m = &config;
  std::string walked;  // the path up to the current message
  for (size_t i = 0; i < parts.size(); ++i) {
    const pb::Descriptor* d = m->GetDescriptor();
    const pb::FieldDescriptor* f = d->FindFieldByName(parts[i]);
    const std::string where = walked.empty() ? "the config" : walked;
    if (f == nullptr || (i == 0 && f->name() == "base")) {
      return error("no such field '" + parts[i] + "' in " + where + " (its fields: " +
                   FieldNames(d) + (i == 0 ? "; base is resolved by the loader" : "") + ")");
    }
    walked += (walked.empty() ? "" : ".") + f->name();
    if (f->is_repeated()) return error(walked + " is a list; --get prints single values only");
    const pb::Reflection* r = m->GetReflection();
    if (!r->HasField(*m, f)) {
      return error("not set: " + walked +
                   " is absent from the config and its bases (a section "
                   "the config may leave out)");
    }
    const bool last = i + 1 == parts.size();
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      m = &r->GetMessage(*m, f);
      if (last) {
        pb::TextFormat::Printer printer;
        printer.SetSingleLineMode(true);
        std::string text;
        printer.PrintToString(*m, &text);
        while (!text.empty() && text.back() == ' ') text.pop_back();
        return text;
      }
      continue;
    }
    if (!last)
      return error(walked + " is a value, not a section: it has no field '" + parts[i + 1] + "'");
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32:
        return std::to_string(r->GetInt32(*m, f));
      case pb::FieldDescriptor::CPPTYPE_INT64:
        return std::to_string(r->GetInt64(*m, f));
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        return std::to_string(r->GetUInt32(*m, f));
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        return std::to_string(r->GetUInt64(*m, f));
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        return Shortest(r->GetDouble(*m, f));
      case pb::FieldDescriptor::CPPTYPE_FLOAT:
        return Shortest(r->GetFloat(*m, f));
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        return std::string(r->GetBool(*m, f) ? "true" : "false");
      case pb::FieldDescriptor::CPPTYPE_ENUM:
        return r->GetEnum(*m, f)->name();
      case pb::FieldDescriptor::CPPTYPE_STRING:
        return r->GetString(*m, f);
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        break;  // handled above
    }
    return error("unsupported field type");
  }
  return error("no value");  // not reached: the loop returns at the last part
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Print fields of a truav run config, its base chain resolved and validated by the "
      "loader: one value per --get, one per line"};
  std::vector<std::string> fields;
  std::string path;
  app.add_option("--get", fields,
                 "Dotted field path, e.g. learn.seed or sim.airframe.mass_kg; "
                 "repeat for several")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("config", path, "Run config (text-format RunConfig)")->required();
  CLI11_PARSE(app, argc, argv);

  // Every section the config has is validated; none is required, so that a sim-only config can
  // be read too (a field of an absent section is reported as not set).
  StatusOr<truav::config::RunConfig> config = truav::config::LoadRunConfig(path, {});
  if (!config.ok()) {
    std::fprintf(stderr, "truav-config: %s\n", config.message().c_str());
    return 1;
  }
  std::string out;
  for (const std::string& field : fields) {
    StatusOr<std::string> v = Get(config.value(), field, path);
    if (!v.ok()) {
      std::fprintf(stderr, "truav-config: %s\n", v.message().c_str());
      return 1;  // nothing printed: a caller never reads a partial answer
    }
    out += v.value() + "\n";
  }
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}
