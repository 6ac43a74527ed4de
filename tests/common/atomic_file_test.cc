// WriteFileAtomically: the target holds the old bytes or the new ones, never a mix, and an error
// names the path and leaves no temporary file behind.
#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/common/temp_dir.h"

namespace truav {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  size_t Entries() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  ::truav::testing::TempDir tmp_{"atomic"};
  fs::path dir_ = tmp_.dir();
};

TEST_F(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary) {
  const fs::path f = dir_ / "config.pbtxt";
  ASSERT_TRUE(WriteFileAtomically(f.string(), std::string(10000, 'a')).ok());
  ASSERT_TRUE(WriteFileAtomically(f.string(), "short").ok());
  EXPECT_EQ(testing::ReadFileText(f),
            "short");  // not "short" followed by the rest of the old bytes
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, AFailedWriteNamesThePathAndKeepsTheOldFile) {
  const fs::path f = dir_ / "checkpoint.bin";
  ASSERT_TRUE(WriteFileAtomically(f.string(), "old").ok());
  // The target is a directory now: the rename over it fails after the temporary was written.
  const fs::path d = dir_ / "taken";
  fs::create_directories(d / "inside");
  const Status s = WriteFileAtomically(d.string(), "new");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(d.string()), std::string::npos) << s.message();
  EXPECT_TRUE(fs::is_directory(d / "inside"));
  EXPECT_EQ(testing::ReadFileText(f), "old");
  EXPECT_EQ(Entries(), 2u);  // checkpoint.bin and taken/: no temporary left
  const Status missing = WriteFileAtomically((dir_ / "no/such/dir/file").string(), "x");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("no/such/dir"), std::string::npos) << missing.message();
}

}  // namespace
}  // namespace truav
