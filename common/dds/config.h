// Which Cyclone DDS configuration truav processes use. Cyclone reads CYCLONEDDS_URI when the
// first participant of a domain is created; truav's default is deploy/cyclonedds-local.xml
// (loopback only, no multicast, 64 participant indices, large messages).
#pragma once

#include <string>

#include "common/status.h"

namespace truav::dds {

// cyclonedds-local.xml among the run-time files (common/data_files.h: <bin>/../share/truav),
// a copy of deploy/cyclonedds-local.xml.
std::string DefaultLocalConfigPath();

// Unless CYCLONEDDS_URI is set and non-empty, sets it to file://<path> (default:
// DefaultLocalConfigPath()); the file must exist. Returns the CYCLONEDDS_URI now in effect. Call
// before creating the first participant (e.g. first thing in main); not thread-safe (setenv).
StatusOr<std::string> UseDefaultConfigIfUnset(const std::string& path = "");

// The configuration a process would use: CYCLONEDDS_URI when set and non-empty, else
// file://<DefaultLocalConfigPath()>. Does not check that it exists; does not change the
// environment.
std::string BaseConfigUri();

// The contents of a configuration file as a string for ParticipantOptions::config, or an error.
StatusOr<std::string> ReadConfigFile(const std::string& path);

}  // namespace truav::dds
