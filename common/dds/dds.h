// truav_dds in one include: participant (participant.h), typed publishers/subscribers with the
// run's QoS (pubsub.h), the C++ messages (messages.h), validation (wire.h), test seams
// (transport.h), the default configuration helper (config.h) and the DDS Security file check
// (security.h).
#pragma once

#include "common/dds/config.h"
#include "common/dds/messages.h"
#include "common/dds/participant.h"
#include "common/dds/pubsub.h"
#include "common/dds/security.h"
#include "common/dds/transport.h"
#include "common/dds/wire.h"
