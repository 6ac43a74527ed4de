#include "common/dds/config.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/data_files.h"

namespace truav::dds {

std::string DefaultLocalConfigPath() { return DataFilePath("cyclonedds-local.xml"); }

StatusOr<std::string> UseDefaultConfigIfUnset(const std::string& path) {
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && uri[0] != '\0') {
    spdlog::info("dds: using CYCLONEDDS_URI={}", uri);
    return std::string(uri);
  }
  const std::string file = path.empty() ? DefaultLocalConfigPath() : path;
  std::error_code ec;
  const auto abs = std::filesystem::absolute(file, ec);
  if (ec || !std::filesystem::is_regular_file(abs, ec))
    return Status::NotFound(
        "DDS configuration {} not found; set CYCLONEDDS_URI=file:///path/to/cyclonedds.xml", file);
  const std::string uri = "file://" + abs.string();
  if (setenv("CYCLONEDDS_URI", uri.c_str(), 1) != 0)  // ENOMEM only: the name is valid
    return Status::Internal("setting CYCLONEDDS_URI failed");
  spdlog::info("dds: CYCLONEDDS_URI unset, using {}", uri);
  return uri;
}

std::string BaseConfigUri() {
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && uri[0] != '\0') return uri;
  std::error_code ec;
  return "file://" + std::filesystem::absolute(DefaultLocalConfigPath(), ec).string();
}

StatusOr<std::string> ReadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::NotFound("cannot read DDS configuration {}", path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace truav::dds
