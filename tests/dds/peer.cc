// A second DDS process for the cross-process tests and the benchmark (real loopback traffic).
//   truav_dds_test_peer weights  <domain> <tag> <versions>     publish versions 1..n, print
//       "ready", stay alive until stdin closes
//   truav_dds_test_peer segments <domain> <tag> <count> <steps> wait for a reader, publish count
//       segments (count 0: until stdin closes), wait for acks, print "done <published>"
//   truav_dds_test_peer stall-segments <domain> <tag> <max_samples>   a segments reader that
//       never reads: print "matched" once a writer is matched, then wait to be killed
// Uses deploy/cyclonedds-local.xml explicitly. Exit code 0 on success.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/dds/config.h"
#include "common/dds/participant.h"
#include "common/dds/pubsub.h"
#include "uniform_segment.h"

using namespace truav::dds;
using truav::Status;

namespace {

bool StdinClosed(int timeout_ms) {
  pollfd p{STDIN_FILENO, POLLIN | POLLHUP, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return false;
  char buf[64];
  return read(STDIN_FILENO, buf, sizeof buf) <= 0;
}

int Fail(const std::string& m) {
  std::fprintf(stderr, "peer: %s\n", m.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) return Fail("usage: peer weights|segments <domain> <tag> <n> [steps]");
  const std::string mode = argv[1];
  ParticipantOptions o;
  o.domain_id = static_cast<uint32_t>(std::atoi(argv[2]));
  o.run_tag = argv[3];
  o.config = "file://" + DefaultLocalConfigPath();
  const long n = std::atol(argv[4]);
  auto p = Participant::Create(o);
  if (!p.ok()) return Fail(p.message());

  if (mode == "weights") {
    auto w = WeightsPublisher::Create(p.value());
    if (!w.ok()) return Fail(w.message());
    for (long v = 1; v <= n; ++v) {
      PolicyWeights pw;
      pw.version = v;
      pw.iteration = v;
      pw.learner_session = 1;
      pw.policy.assign(100000, static_cast<char>(v));
      if (Status s = w.value()->Publish(pw); !s.ok()) return Fail(s.message());
    }
    std::printf("ready\n");
    std::fflush(stdout);
    while (!StdinClosed(60000)) {
    }
    return 0;
  }
  if (mode == "segments") {
    if (argc < 6) return Fail("segments needs <steps>");
    const uint32_t T = static_cast<uint32_t>(std::atoi(argv[5]));
    // Like an actor, keep a whole burst in the writer's history, so that a retransmission
    // under load finds every sample still there.
    PublisherOptions po;
    po.max_samples = std::max<int32_t>(po.max_samples, static_cast<int32_t>(n));
    auto w = SegmentPublisher::Create(p.value(), po);
    if (!w.ok()) return Fail(w.message());
    if (Status s = w.value()->WaitForSubscribers(1, std::chrono::seconds(20)); !s.ok())
      return Fail(s.message());
    std::printf("matched\n");
    std::fflush(stdout);
    Segment seg = testing::MakeUniformSegment(T, 0);
    long published = 0;
    for (uint64_t seq = 0; n == 0 || static_cast<long>(seq) < n; ++seq) {
      seg.seq = seq;
      Status s = w.value()->Publish(seg);
      if (s.ok()) ++published;
      if (n == 0 && ((seq % 64) == 0 || !s.ok()) && StdinClosed(0)) break;
      if (!s.ok() && n != 0) return Fail(s.message());
    }
    (void)w.value()->WaitForAcknowledgements(std::chrono::seconds(10));
    std::printf("done %ld\n", published);
    std::fflush(stdout);
    if (n != 0) {
      while (!StdinClosed(60000)) {
      }
    }
    return 0;
  }
  if (mode == "stall-segments") {
    // A third-party segments reader with the contract's QoS and a cache of n samples that never
    // reads. Prints "matched" once a writer is matched, then waits to be killed (SIGTERM ends it
    // without tearing Cyclone down, which would wait for deliveries into the full cache).
    SubscriberOptions so;
    so.max_samples = static_cast<int32_t>(n);
    auto r = SegmentSubscriber::Create(p.value(), so);
    if (!r.ok()) return Fail(r.message());
    if (Status s = r.value()->WaitForPublishers(1, std::chrono::seconds(20)); !s.ok())
      return Fail(s.message());
    std::printf("matched\n");
    std::fflush(stdout);
    for (;;) pause();
  }
  return Fail("unknown mode " + mode);
}
