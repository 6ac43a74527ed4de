#include "common/dds/security.h"

#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>

namespace truav::dds {
namespace {

// Cyclone's reading of CYCLONEDDS_URI: sources separated by commas; one starting with '<' is
// XML text (and runs to the end of its XML, commas included), others are files.
StatusOr<std::vector<std::string>> ConfigTexts(const std::string& config) {
  std::vector<std::string> texts;
  size_t pos = 0;
  while (pos < config.size()) {
    while (pos < config.size() &&
           (config[pos] == ',' || std::isspace(static_cast<unsigned char>(config[pos])))) {
      ++pos;
    }
    if (pos >= config.size()) break;
    if (config[pos] == '<') {
      // Inline XML: the rest is searched as one text (its commas belong to it).
      texts.push_back(config.substr(pos));
      break;
    }
    size_t end = config.find(',', pos);
    if (end == std::string::npos) end = config.size();
    std::string source = config.substr(pos, end - pos);
    pos = end;
    if (source.rfind("file://", 0) == 0) source = source.substr(7);
    std::ifstream in(source);
    if (!in) return Status::NotFound("cannot read DDS configuration {}", source);
    std::ostringstream ss;
    ss << in.rdbuf();
    texts.push_back(ss.str());
  }
  return texts;
}

// What a file named by `element` must start with (after leading blanks).
bool LooksRight(const std::string& element, const std::string& head) {
  if (element == "Governance" || element == "Permissions")
    return head.find("MIME-Version") != std::string::npos ||
           head.find("-----BEGIN PKCS7-----") != std::string::npos;
  return head.find("-----BEGIN ") != std::string::npos;
}

}  // namespace

StatusOr<std::vector<SecurityFile>> SecurityFilesInConfig(const std::string& config) {
  ASSIGN_OR_RETURN(const std::vector<std::string> texts, ConfigTexts(config));
  static const std::regex kSecurity(R"(<Security\b[^>]*>([\s\S]*?)</Security\s*>)");
  static const std::regex kFile(
      R"(<(IdentityCA|IdentityCertificate|PrivateKey|PermissionsCA|Governance|Permissions)\s*>)"
      R"(\s*([^<]*?)\s*</\1\s*>)");
  std::vector<SecurityFile> files;
  for (const std::string& text : texts) {
    for (auto s = std::sregex_iterator(text.begin(), text.end(), kSecurity);
         s != std::sregex_iterator(); ++s) {
      const std::string block = (*s)[1].str();
      for (auto f = std::sregex_iterator(block.begin(), block.end(), kFile);
           f != std::sregex_iterator(); ++f) {
        std::string value = (*f)[2].str();
        if (value.rfind("file:", 0) != 0) continue;  // data:, or a pkcs11: URI
        value = value.substr(5);
        // file:/abs and file:///abs name the same file.
        if (value.rfind("///", 0) == 0) value = value.substr(2);
        files.push_back({(*f)[1].str(), value});
      }
    }
  }
  return files;
}

bool HasSecurity(const std::string& config) {
  StatusOr<std::vector<std::string>> texts = ConfigTexts(config);
  if (!texts.ok()) return false;
  for (const std::string& text : texts.value()) {
    if (text.find("<Security") != std::string::npos) return true;
  }
  return false;
}

Status CheckSecurityFiles(const std::string& config) {
  ASSIGN_OR_RETURN(const std::vector<SecurityFile> files, SecurityFilesInConfig(config));
  for (const SecurityFile& f : files) {
    const std::string what = "DDS Security " + f.element + " file " + f.path;
    std::ifstream in(f.path, std::ios::binary);
    if (!in) return Status::NotFound("{}: cannot be read (missing or no permission)", what);
    std::string head(256, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    if (head.empty()) return Status::InvalidArgument("{}: is empty", what);
    if (!LooksRight(f.element, head))
      return Status::InvalidArgument("{}{}", what, (f.element == "Governance" || f.element == "Permissions"
                                       ? ": not an S/MIME signed document (openssl smime -sign -text)"
                                       : ": not a PEM file"));
  }
  return Status::Ok();
}

}  // namespace truav::dds
