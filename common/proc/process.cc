#include "common/proc/process.h"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>

#include "common/dds/config.h"
#include "common/dds/messages.h"

namespace truav::proc {
namespace {

std::atomic<bool> g_stop{false};

void OnStopSignal(int) { g_stop.store(true); }

}  // namespace

int Fail(const std::string& message) {
  spdlog::error("{}", message);
  return 1;
}

Status SetLogLevel(const std::string& level) {
  const spdlog::level::level_enum l = spdlog::level::from_str(level);
  // from_str maps anything unknown to "off": accept "off" only when asked for.
  if (l == spdlog::level::off && level != "off") {
    return Status::InvalidArgument(
        "--log-level: unknown level '{}' (trace, debug, info, warn, error, off)", level);
  }
  spdlog::set_level(l);
  return Status::Ok();
}

const std::atomic<bool>& InstallStopSignals() {
  static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

StatusOr<RunIdentity> ResolveRun(const config::DistConfig& dist, std::optional<int> domain_flag,
                                 std::optional<std::string> tag_flag) {
  RunIdentity run;
  const int64_t domain = domain_flag ? *domain_flag : static_cast<int64_t>(dist.domain_id());
  if (domain < 0 || domain > 232) {
    return Status::InvalidArgument("--domain: must be in [0, 232] (got {})", domain);
  }
  run.domain_id = static_cast<uint32_t>(domain);
  run.run_tag = tag_flag ? *tag_flag : dist.run_tag();
  Status s = dds::CheckRunTag(run.run_tag);
  if (!s.ok()) return s.WithPrefix("--tag");
  return run;
}

std::string DeriveRunTag(const std::string& run_dir) {
  std::filesystem::path p(run_dir);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "runs/x/" -> "runs/x"
  std::string base;
  for (char c : p.filename().string()) {
    if (base.size() >= 40) break;
    base += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  if (base.empty()) base = "run";
  std::random_device rd;
  const uint64_t r =
      (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
      static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  char hex[16];
  std::snprintf(hex, sizeof hex, "%012llx", static_cast<unsigned long long>(r & 0xffffffffffffULL));
  return base + "_" + hex;
}

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string MakeUserData(const std::string& role, const RunIdentity& run,
                         const std::string& extra) {
  std::string s = "role=" + role + " tag=" + run.run_tag + " pid=" + std::to_string(getpid()) +
                  " host=" + HostName();
  if (!extra.empty()) s += " " + extra;
  return s;
}

std::string UserDataField(const std::string& user_data, const std::string& key) {
  std::istringstream in(user_data);
  std::string word;
  while (in >> word) {
    if (word.size() > key.size() && word.compare(0, key.size(), key) == 0 &&
        word[key.size()] == '=') {
      return word.substr(key.size() + 1);
    }
  }
  return "";
}

Status RefuseSecondLearner(const std::shared_ptr<dds::Participant>& self, const RunIdentity& run,
                           std::chrono::milliseconds window) {
  ASSIGN_OR_RETURN(const std::unique_ptr<dds::ParticipantDiscovery> d,
                   dds::ParticipantDiscovery::Create(self));
  const std::string host = HostName();
  const auto deadline = std::chrono::steady_clock::now() + window;
  for (;;) {
    ASSIGN_OR_RETURN(const std::vector<dds::DiscoveredParticipant> alive, d->Alive());
    for (const dds::DiscoveredParticipant& p : alive) {
      if (p.self || UserDataField(p.user_data, "role") != "learner" ||
          UserDataField(p.user_data, "tag") != run.run_tag)
        continue;
      const std::string pid = UserDataField(p.user_data, "pid");
      const std::string other_host = UserDataField(p.user_data, "host");
      if (other_host == host && !pid.empty() && std::all_of(pid.begin(), pid.end(), ::isdigit) &&
          kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH)
        continue;  // a dead predecessor, still within its lease
      return Status::Unavailable(
          "another learner (pid {} on {}) already runs on DDS domain {} with run tag '{}'; two "
          "learners on one tag would train on each other's segments: stop it, or give this run "
          "another --tag or --domain",
          pid, other_host, run.domain_id, run.run_tag);
    }
    if (std::chrono::steady_clock::now() >= deadline) return Status::Ok();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

StatusOr<std::shared_ptr<dds::Participant>> JoinRun(const RunIdentity& run,
                                                    const std::string& user_data) {
  ASSIGN_OR_RETURN(const std::string uri, dds::UseDefaultConfigIfUnset());
  spdlog::debug("DDS configuration: {}", uri);
  dds::ParticipantOptions o;
  o.domain_id = run.domain_id;
  o.run_tag = run.run_tag;
  o.user_data = user_data;
  return dds::Participant::Create(o);
}

}  // namespace truav::proc
