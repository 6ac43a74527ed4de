// A test's own temporary directory: made fresh with mkdtemp under the system temp dir (TMPDIR),
// so that no two tests, nor two suites run at once from two checkouts, share a path, and removed
// with everything in it when the test ends.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace truav::testing {

class TempDir {
 public:
  // `name` is part of the directory's name, to tell whose it is; any character other than a
  // letter, digit, '-' or '_' (a parameterised test's '/', for one) becomes '_'.
  explicit TempDir(std::string_view name = "test") {
    std::string safe;
    for (char c : name) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_';
      safe += ok ? c : '_';
    }
    const std::string pattern =
        (std::filesystem::temp_directory_path() / ("truav_" + safe + "_XXXXXX")).string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr)
      throw std::runtime_error("mkdtemp " + pattern + ": cannot make a temporary directory");
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& dir() const { return path_; }
  std::string path() const { return path_.string(); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// The whole content of a file ("" when it cannot be read).
inline std::string ReadFileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace truav::testing
