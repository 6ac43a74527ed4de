#include "common/config/ranges.h"

#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "truav/options.pb.h"

namespace truav::config {
namespace {

namespace pb = google::protobuf;

std::string Trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A finite number, the whole of `text` (trimmed).
StatusOr<double> Number(const std::string& text, const std::string& range) {
  const std::string t = Trim(text);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
    return Status::InvalidArgument("range \"{}\": '{}' is not a finite number", range, t);
  }
  return v;
}

std::string Fmt(double v) { return fmt::format("{}", v); }

bool IsNumber(const pb::FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
    case pb::FieldDescriptor::CPPTYPE_INT64:
    case pb::FieldDescriptor::CPPTYPE_UINT32:
    case pb::FieldDescriptor::CPPTYPE_UINT64:
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return true;
    default:
      return false;
  }
}

// The value of a number field (element `index` of a repeated one, or the field when index < 0),
// as a double to compare and as text to quote (integers exactly).
struct Value {
  double number;
  std::string text;
};
Value ValueOf(const pb::Message& m, const pb::FieldDescriptor* f, int index) {
  const pb::Reflection* r = m.GetReflection();
  const bool rep = index >= 0;
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32: {
      const int32_t v = rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f);
      return {static_cast<double>(v), std::to_string(v)};
    }
    case pb::FieldDescriptor::CPPTYPE_INT64: {
      const int64_t v = rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f);
      return {static_cast<double>(v), std::to_string(v)};
    }
    case pb::FieldDescriptor::CPPTYPE_UINT32: {
      const uint32_t v = rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f);
      return {static_cast<double>(v), std::to_string(v)};
    }
    case pb::FieldDescriptor::CPPTYPE_UINT64: {
      const uint64_t v = rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f);
      return {static_cast<double>(v), std::to_string(v)};
    }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      const float v = rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f);
      return {static_cast<double>(v), Fmt(v)};
    }
    default: {
      const double v = rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f);
      return {v, Fmt(v)};
    }
  }
}

Status Check(const pb::Message& m, const std::string& prefix, FieldPath& located, bool in_repeated,
             const std::function<std::string(const FieldPath&)>& locate) {
  std::vector<const pb::FieldDescriptor*> set;
  m.GetReflection()->ListFields(m, &set);
  for (const pb::FieldDescriptor* f : set) {
    const std::string name = prefix + (prefix.empty() ? "" : ".") + f->name();
    const bool repeated = f->is_repeated();
    const int count = repeated ? m.GetReflection()->FieldSize(m, f) : 1;
    // The location path grows only through singular fields (a text-format location names a
    // singular field; a repeated element is located at the message that holds it).
    const bool grows = !in_repeated && !repeated;
    if (grows) located.push_back(f);
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      for (int i = 0; i < count; ++i) {
        const pb::Message& sub = repeated ? m.GetReflection()->GetRepeatedMessage(m, f, i)
                                          : m.GetReflection()->GetMessage(m, f);
        RETURN_IF_ERROR(Check(sub, repeated ? fmt::format("{}[{}]", name, i) : name, located,
                              in_repeated || repeated, locate));
      }
    } else {
      ASSIGN_OR_RETURN(const Range* bounds, RangeOf(f));
      for (int i = 0; bounds != nullptr && i < count; ++i) {
        const Value v = ValueOf(m, f, repeated ? i : -1);
        if (!bounds->Contains(v.number)) {
          return Status::InvalidArgument("{}: {}: {} (got {})", locate(located),
                                         repeated ? fmt::format("{}[{}]", name, i) : name,
                                         bounds->Requirement(), v.text);
        }
      }
    }
    if (grows) located.pop_back();
  }
  return Status::Ok();
}

Status Collect(const pb::Descriptor* d, const std::string& prefix, FieldPath& path,
               std::set<const pb::Descriptor*>& open, std::vector<FieldRange>& out) {
  if (!open.insert(d).second) return Status::Ok();  // a recursive message: walked once
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    const std::string name = prefix + (prefix.empty() ? "" : ".") + f->name();
    path.push_back(f);
    if (f->message_type() != nullptr) {
      RETURN_IF_ERROR(Collect(f->message_type(), name, path, open, out));
    } else {
      ASSIGN_OR_RETURN(const Range* bounds, RangeOf(f));
      if (bounds != nullptr) out.push_back({name, path, *bounds});
    }
    path.pop_back();
  }
  open.erase(d);
  return Status::Ok();
}

}  // namespace

std::string Range::Requirement() const {
  if (std::isinf(lo)) return fmt::format("must be {} {}", hi_open ? "<" : "<=", Fmt(hi));
  if (std::isinf(hi)) return fmt::format("must be {} {}", lo_open ? ">" : ">=", Fmt(lo));
  return fmt::format("must be in {}{}, {}{}", lo_open ? "(" : "[", Fmt(lo), Fmt(hi),
                     hi_open ? ")" : "]");
}

StatusOr<Range> ParseRange(const std::string& text) {
  const std::string t = Trim(text);
  Range r;
  if (t.empty()) return Status::InvalidArgument("range \"{}\": empty", text);
  if (t[0] == '>' || t[0] == '<') {
    const bool inclusive = t.size() > 1 && t[1] == '=';
    ASSIGN_OR_RETURN(const double bound, Number(t.substr(inclusive ? 2 : 1), text));
    if (t[0] == '>') {
      r.lo = bound;
      r.lo_open = !inclusive;
    } else {
      r.hi = bound;
      r.hi_open = !inclusive;
    }
    return r;
  }
  const char open = t.front(), close = t.back();
  const size_t comma = t.find(',');
  if ((open != '[' && open != '(') || (close != ']' && close != ')') ||
      comma == std::string::npos) {
    return Status::InvalidArgument(
        "range \"{}\": expected an interval \"[lo, hi]\" (a round bracket for an open end) or a "
        "bound \"> lo\", \">= lo\", \"< hi\", \"<= hi\"",
        text);
  }
  ASSIGN_OR_RETURN(r.lo, Number(t.substr(1, comma - 1), text));
  ASSIGN_OR_RETURN(r.hi, Number(t.substr(comma + 1, t.size() - comma - 2), text));
  r.lo_open = open == '(';
  r.hi_open = close == ')';
  if (r.lo > r.hi || (r.lo == r.hi && (r.lo_open || r.hi_open))) {
    return Status::InvalidArgument("range \"{}\": holds no value (lo must be below hi)", text);
  }
  return r;
}

StatusOr<const Range*> RangeOf(const pb::FieldDescriptor* field) {
  if (!field->options().HasExtension(range)) return nullptr;
  // Parsed once per field (the schema does not change while the program runs).
  static std::mutex mutex;
  static std::map<const pb::FieldDescriptor*, StatusOr<Range>> parsed;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = parsed.find(field);
  if (it == parsed.end()) {
    StatusOr<Range> r = Status::Internal("{}: (range) is only for number fields (this is a {})",
                                         field->full_name(), field->cpp_type_name());
    if (IsNumber(field)) {
      r = ParseRange(field->options().GetExtension(range));
      if (!r.ok())
        r = Status::Internal("{}: {} (common/proto/truav)", field->full_name(), r.message());
    }
    it = parsed.emplace(field, std::move(r)).first;
  }
  if (!it->second.ok()) return it->second.status();
  return &it->second.value();
}

StatusOr<FieldPath> ResolveField(const pb::Descriptor* root, const std::string& dotted) {
  FieldPath path;
  const pb::Descriptor* d = root;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    const std::string part =
        dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (d == nullptr) {
      return Status::InvalidArgument("{}: {} is a value, not a message: it has no field '{}'",
                                     dotted, path.back()->name(), part);
    }
    const pb::FieldDescriptor* f = d->FindFieldByName(part);
    if (f == nullptr) {
      return Status::InvalidArgument("{}: no field '{}' in {}", dotted, part, d->full_name());
    }
    if (f->is_repeated()) {
      return Status::InvalidArgument("{}: '{}' is a repeated field (a rule names one value)",
                                     dotted, part);
    }
    path.push_back(f);
    d = f->message_type();
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (d != nullptr) {
    return Status::InvalidArgument("{}: names a message ({}), not a value", dotted, d->full_name());
  }
  return path;
}

StatusOr<std::vector<FieldRange>> RangesUnder(const pb::Descriptor* root) {
  std::vector<FieldRange> out;
  FieldPath path;
  std::set<const pb::Descriptor*> open;
  RETURN_IF_ERROR(Collect(root, "", path, open, out));
  return out;
}

Status CheckRanges(const pb::Message& m,
                   const std::function<std::string(const FieldPath&)>& locate) {
  FieldPath located;
  return Check(m, "", located, false, locate);
}

}  // namespace truav::config
