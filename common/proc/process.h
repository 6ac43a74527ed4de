// What every distributed truav process (truav-learner, truav-actor, truav-monitor) does at start:
// log level, stop signals, the run it joins (domain id and run tag: config, overridden by flags)
// and its DDS participant.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/dds/participant.h"
#include "common/status.h"
#include "truav/dist.pb.h"

namespace truav::proc {

// Logs message as an error and returns 1, the exit code of a process that refuses its input.
int Fail(const std::string& message);

// Sets spdlog's level from "trace", "debug", "info", "warn", "error" or "off"; error otherwise.
Status SetLogLevel(const std::string& level);

// Installs SIGINT and SIGTERM handlers that set the returned flag. The flag lives for the whole
// program. Call once, from main.
const std::atomic<bool>& InstallStopSignals();

// The DDS domain and run tag of a run.
struct RunIdentity {
  uint32_t domain_id = 0;
  std::string run_tag;
};
// The config's dist.domain_id / dist.run_tag, each overridden by its flag when given. Error for a
// domain outside [0, 232] or a malformed tag.
StatusOr<RunIdentity> ResolveRun(const config::DistConfig& dist, std::optional<int> domain_flag,
                                 std::optional<std::string> tag_flag);

// The run tag dist.run_tag "auto" asks truav-launch for (kAutoRunTag): the run directory's name
// reduced to [A-Za-z0-9_] (at most 40 characters) plus "_" and 12 random hex digits, so that two
// runs started with the same settings never share a tag. truav-launch keeps it in the run's
// config.pbtxt, so a resume from that config finds its actors again.
inline constexpr char kAutoRunTag[] = "auto";
std::string DeriveRunTag(const std::string& run_dir);

// "role=<role> tag=<tag> pid=<pid> host=<host>[ <extra>]": the DCPSParticipant user_data truav
// processes announce themselves with (truav-monitor parses it with ParseUserData).
std::string MakeUserData(const std::string& role, const RunIdentity& run,
                         const std::string& extra = "");
// The value of `key` in such a string ("" when absent).
std::string UserDataField(const std::string& user_data, const std::string& key);

// Points CYCLONEDDS_URI at deploy/cyclonedds-local.xml unless set, and creates the participant.
StatusOr<std::shared_ptr<dds::Participant>> JoinRun(const RunIdentity& run,
                                                    const std::string& user_data);

// Another learner on this run's domain and tag, seen in participant discovery within `window`:
// an error naming its pid and host, so that two runs never train on each other's segments. A
// learner of this host whose pid is gone (a killed predecessor whose lease has not run out yet)
// does not count. Ok when there is none.
Status RefuseSecondLearner(const std::shared_ptr<dds::Participant>& self, const RunIdentity& run,
                           std::chrono::milliseconds window);

// This machine's host name ("unknown" if it cannot be read).
std::string HostName();

}  // namespace truav::proc
