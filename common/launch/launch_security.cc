#include "common/launch/launch_security.h"

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "common/data_files.h"
#include "common/dds/security.h"
#include "common/proc/supervisor.h"

namespace truav::launch {
namespace {

namespace fs = std::filesystem;

// The last non-empty line of a file ("" if none).
std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

std::string DefaultIdentityScript() { return DataFilePath("security/make_identities.sh"); }

StatusOr<RunSecurity> RunSecurity::Prepare(const std::string& run_dir, uint32_t domain_id,
                                           const std::string& run_tag,
                                           const std::vector<std::string>& names,
                                           const std::string& base_uri, const std::string& log_path,
                                           const std::string& script,
                                           std::chrono::seconds timeout) {
  if (dds::HasSecurity(base_uri))
    return Status::InvalidArgument("--secure: the base DDS configuration ({}) already has a <Security> block; unset CYCLONEDDS_URI or remove it", base_uri);
  std::error_code ec;
  const std::string dir = (fs::absolute(run_dir, ec) / "security").lexically_normal().string();
  if (dir.find_first_of(",<>&\"'") != std::string::npos)
    return Status::InvalidArgument("--secure: the run directory {} must not contain , < > & or quotes (it goes into CYCLONEDDS_URI)", dir);
  if (!fs::exists(script, ec))
    return Status::NotFound("--secure: identity script {} not found", script);

  proc::ChildSpec spec{
      "make_identities", {script, dir, std::to_string(domain_id), run_tag}, log_path, false, {}};
  spec.argv.insert(spec.argv.end(), names.begin(), names.end());
  proc::Supervisor sup;
  RETURN_IF_ERROR(sup.Start(spec));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int code = -1;
  while (code < 0) {
    for (const proc::ChildEvent& e : sup.Poll()) code = e.signaled ? 128 + e.signal : e.exit_code;
    if (code >= 0) break;
    if (std::chrono::steady_clock::now() > deadline) {
      sup.Stop({}, SIGKILL, std::chrono::seconds(5));
      return Status::Unavailable("--secure: {} did not finish within {} s (log: {})", script, timeout.count(), log_path);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (code != 0)
    return Status::Unavailable("--secure: making the run's identities failed (exit code {}): {} (log: {})", code, LastLine(log_path), log_path);
  RunSecurity security(dir, base_uri);
  for (const std::string& name : names) {
    const std::string fragment = dir + "/" + name + ".xml";
    if (!fs::is_regular_file(fragment, ec))
      return Status::Internal("--secure: {} missing after {}", fragment, script);
    if (Status s = dds::CheckSecurityFiles(security.UriFor(name)); !s.ok())
      return s.WithPrefix("--secure");
  }
  return security;
}

std::string RunSecurity::UriFor(const std::string& name) const {
  return base_uri_ + ",file://" + dir_ + "/" + name + ".xml";
}

}  // namespace truav::launch
