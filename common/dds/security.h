// DDS Security (authentication, access control, encryption) as configured through Cyclone's
// <Security> element; see docs/security.md. Cyclone reports a missing or malformed security file
// only as a failed participant creation with a message on stderr that does not always name the
// file, so truav checks the files itself first and names the one that is wrong.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"

namespace truav::dds {

// One file named by a <Security> block: the element (e.g. "IdentityCertificate") and the path.
struct SecurityFile {
  std::string element;
  std::string path;
};

// The files that the <Security> blocks of a Cyclone configuration name with "file:" values
// (values given inline as "data:," are skipped). `config` is what CYCLONEDDS_URI or
// ParticipantOptions::config holds: comma-separated sources, each a file (file://path or a plain
// path) or inline XML. Empty when there is no <Security> block. Errors: a source file that
// cannot be read.
StatusOr<std::vector<SecurityFile>> SecurityFilesInConfig(const std::string& config);

// Ok when `config` has no <Security> block or every file it names exists, can be read and looks
// like what its element needs (PEM for certificates and keys, S/MIME for governance and
// permissions). Otherwise an error naming the element and the file. Does not verify signatures,
// chains or validity dates (Cyclone does, when the participant is created).
Status CheckSecurityFiles(const std::string& config);

// Whether `config` has a <Security> block (a secured participant).
bool HasSecurity(const std::string& config);

}  // namespace truav::dds
