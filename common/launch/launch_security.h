// truav-launch --secure: the run's DDS Security files (deploy/security/make_identities.sh) and
// the Cyclone configuration each child process gets. See docs/security.md.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "common/status.h"

namespace truav::launch {

// security/make_identities.sh among the run-time files (common/data_files.h), a copy of
// deploy/security/make_identities.sh.
std::string DefaultIdentityScript();

class RunSecurity {
 public:
  // Makes <run-dir>/security (a CA, one identity per name, signed governance and permissions
  // for this domain and tag), or refreshes it: an existing CA and identities are kept (a resumed
  // run keeps them), new names are added. The script's output goes to log_path. base_uri is the
  // configuration the Security block is added to (CYCLONEDDS_URI or the default local file); it
  // must not have a <Security> block of its own. Errors: the script failed (its last line), took
  // longer than timeout, or left a file missing or malformed (named).
  static StatusOr<RunSecurity> Prepare(const std::string& run_dir, uint32_t domain_id,
                                       const std::string& run_tag,
                                       const std::vector<std::string>& names,
                                       const std::string& base_uri, const std::string& log_path,
                                       const std::string& script = DefaultIdentityScript(),
                                       std::chrono::seconds timeout = std::chrono::seconds(120));

  const std::string& dir() const { return dir_; }
  // CYCLONEDDS_URI for the process with this identity name: "<base>,file://<dir>/<name>.xml".
  std::string UriFor(const std::string& name) const;

 private:
  RunSecurity(std::string dir, std::string base_uri)
      : dir_(std::move(dir)), base_uri_(std::move(base_uri)) {}
  std::string dir_, base_uri_;
};

}  // namespace truav::launch
