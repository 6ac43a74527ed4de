// Reading the <Security> blocks of a Cyclone configuration (common/dds/security.h): which files
// are named, and the errors that name a missing or malformed one. No DDS entities.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/dds/security.h"
#include "tests/common/temp_dir.h"

namespace truav::dds {
namespace {

namespace fs = std::filesystem;

class SecurityConfigTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // A Security block naming the files of dir_ (ca.pem twice, as one CA serves both roles).
  std::string Block() const {
    const std::string d = dir_.string();
    return "<Security><Authentication><IdentityCA>file:" + d +
           "/ca.pem</IdentityCA><IdentityCertificate>file://" + d +
           "/id.pem</IdentityCertificate><PrivateKey>data:,-----BEGIN EC PRIVATE KEY-----"
           "</PrivateKey></Authentication><AccessControl><PermissionsCA>file:" +
           d + "/ca.pem</PermissionsCA><Governance>file:" + d +
           "/gov.p7s</Governance>"
           "<Permissions>file:" +
           d + "/perm.p7s</Permissions></AccessControl></Security>";
  }
  void WriteGoodFiles() {
    Write("ca.pem", "-----BEGIN CERTIFICATE-----\nMIIB\n-----END CERTIFICATE-----\n");
    Write("id.pem", "-----BEGIN CERTIFICATE-----\nMIIB\n-----END CERTIFICATE-----\n");
    Write("gov.p7s", "MIME-Version: 1.0\nContent-Type: multipart/signed\n");
    Write("perm.p7s", "MIME-Version: 1.0\nContent-Type: multipart/signed\n");
  }
  ::truav::testing::TempDir tmp_{"seccfg"};
  fs::path dir_ = tmp_.dir();
};

TEST_F(SecurityConfigTest, FilesOfInlineAndFileSourcesAreListedAndDataValuesSkipped) {
  const std::string base = Write("base.xml", "<CycloneDDS><Domain Id=\"any\"/></CycloneDDS>");
  const std::string sec =
      Write("sec.xml", "<CycloneDDS><Domain Id=\"any\">" + Block() + "</Domain></CycloneDDS>");
  auto files = SecurityFilesInConfig("file://" + base + ",file://" + sec);
  ASSERT_TRUE(files.ok()) << files.message();
  ASSERT_EQ(files.value().size(), 5u);
  EXPECT_EQ(files.value()[0].element, "IdentityCA");
  EXPECT_EQ(files.value()[0].path, dir_.string() + "/ca.pem");
  EXPECT_EQ(files.value()[1].element, "IdentityCertificate");
  EXPECT_EQ(files.value()[1].path, dir_.string() + "/id.pem");  // file:// as file:
  EXPECT_EQ(files.value()[2].element, "PermissionsCA");         // PrivateKey was data:,
  EXPECT_EQ(files.value()[4].element, "Permissions");
  EXPECT_TRUE(HasSecurity("file://" + base + "," + Block()));
  EXPECT_FALSE(HasSecurity("file://" + base));
  auto inline_files = SecurityFilesInConfig(base + "," + Block());  // a plain path, then XML
  ASSERT_TRUE(inline_files.ok());
  EXPECT_EQ(inline_files.value().size(), 5u);
}

TEST_F(SecurityConfigTest, CheckNamesTheMissingEmptyOrMalformedFile) {
  const std::string uri = Block();
  WriteGoodFiles();
  EXPECT_TRUE(CheckSecurityFiles(uri).ok()) << CheckSecurityFiles(uri).message();
  EXPECT_TRUE(CheckSecurityFiles("").ok());  // no Security block: nothing to check

  fs::remove(dir_ / "id.pem");
  EXPECT_EQ(CheckSecurityFiles(uri).message(),
            "DDS Security IdentityCertificate file " + dir_.string() +
                "/id.pem: cannot be read (missing or no permission)");
  Write("id.pem", "");
  EXPECT_EQ(CheckSecurityFiles(uri).message(),
            "DDS Security IdentityCertificate file " + dir_.string() + "/id.pem: is empty");
  Write("id.pem", "not a certificate\n");
  EXPECT_EQ(CheckSecurityFiles(uri).message(),
            "DDS Security IdentityCertificate file " + dir_.string() + "/id.pem: not a PEM file");
  WriteGoodFiles();
  Write("perm.p7s", "<dds><permissions/></dds>\n");  // the unsigned XML
  EXPECT_NE(CheckSecurityFiles(uri).message().find("Permissions file " + dir_.string() +
                                                   "/perm.p7s: not an S/MIME signed document"),
            std::string::npos);
  EXPECT_EQ(CheckSecurityFiles("file:///nonexistent/base.xml").message(),
            "cannot read DDS configuration /nonexistent/base.xml");
}

}  // namespace
}  // namespace truav::dds
