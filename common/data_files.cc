#include "common/data_files.h"

#include <filesystem>

namespace truav {

namespace fs = std::filesystem;

std::string ExecutableDir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.parent_path().string();
}

std::string DataFilePath(std::string_view name) {
  return (fs::path(ExecutableDir()) / ".." / "share" / "truav" / name).lexically_normal().string();
}

StatusOr<std::string> DataFile(std::string_view name) {
  if (ExecutableDir().empty()) {
    return Status::NotFound("{}: cannot locate the running program (/proc/self/exe)", name);
  }
  const fs::path path = DataFilePath(name);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return Status::NotFound("{}: not found (truav's run-time files belong in <bin>/../share/truav)",
                            path.string());
  }
  return path.string();
}

}  // namespace truav
