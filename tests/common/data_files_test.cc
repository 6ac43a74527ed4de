#include "common/data_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/common/temp_dir.h"

namespace truav {
namespace {

namespace fs = std::filesystem;

// The test program is in <build>/bin like every truav program, so it finds the run-time files
// the build copied next to it, and they are the sources' files.
TEST(DataFiles, FoundRelativeToTheProgramAndEqualToTheSources) {
  const std::string dir = ExecutableDir();
  ASSERT_FALSE(dir.empty());
  EXPECT_EQ(fs::path(dir).filename(), "bin");
  for (const auto& [name, source] :
       {std::pair<const char*, const char*>{"cyclonedds-local.xml", "deploy/cyclonedds-local.xml"},
        {"security/make_identities.sh", "deploy/security/make_identities.sh"},
        {"plot_eval.py", "deploy/plot_eval.py"}}) {
    StatusOr<std::string> path = DataFile(name);
    ASSERT_TRUE(path.ok()) << path.message();
    EXPECT_EQ(path.value(), (fs::path(dir).parent_path() / "share" / "truav" / name).string());
    EXPECT_EQ(testing::ReadFileText(path.value()),
              testing::ReadFileText(fs::path(TRUAV_SOURCE_DIR) / source))
        << name;
  }
  // The identity script stays executable.
  const fs::perms p = fs::status(DataFile("security/make_identities.sh").value()).permissions();
  EXPECT_NE(p & fs::perms::owner_exec, fs::perms::none);
}

TEST(DataFiles, AMissingFileIsNotFoundNamingWhereItWasLookedFor) {
  const StatusOr<std::string> path = DataFile("no-such-file.xml");
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.code(), StatusCode::kNotFound);
  EXPECT_NE(path.message().find(DataFilePath("no-such-file.xml")), std::string::npos)
      << path.message();
}

}  // namespace
}  // namespace truav
