// Segment and weights throughput of truav_dds, to budget the learner's DDS time (target: DDS
// under 5 % of learner wall time).
//   BM_SegmentLoopback/T: a peer process streams T-step segments over loopback
//     (deploy/cyclonedds-local.xml) as fast as flow control allows; each iteration takes one.
//     learner_us_per_seg = time the learner thread spends in Subscriber::Take excluding waiting
//     (dds_take, validation, conversion), i.e. what a learner pays per segment.
//   BM_SegmentInProcess/T: publish + take in one process (serialisation, validation, conversion
//     on both sides without the network).
//   BM_WeightsInProcess: publish + take of a 100 KB policy.
//   BM_EmptyTake/ms: a Take with nothing to take and a timeout of ms milliseconds; the time per
//     iteration less the timeout is how late a timed-out Take returns (0 ms: the cost of a poll).
// Run: build/bin/truav_dds_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

#include "child_process.h"
#include "common/dds/config.h"
#include "common/dds/pubsub.h"
#include "tests/common/bench_time.h"
#include "uniform_segment.h"

using truav::testing::BenchMinTime;

#ifndef TRUAV_DDS_TEST_PEER
#error "TRUAV_DDS_TEST_PEER must be defined"
#endif

namespace truav::dds {
namespace {

using namespace std::chrono_literals;

std::shared_ptr<Participant> MakeParticipant(uint32_t domain, const std::string& tag) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.run_tag = tag;
  o.config = "file://" + DefaultLocalConfigPath();
  auto p = Participant::Create(o);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.message().c_str());
    std::abort();
  }
  return p.value();
}

double SegmentBytes(uint32_t T) { return T * (kObsDim + kActDim + 2) * 8.0 + T + 200; }

void BM_SegmentLoopback(benchmark::State& state) {
  const uint32_t T = static_cast<uint32_t>(state.range(0));
  const std::string tag = "bench_loop_" + std::to_string(getpid()) + "_" + std::to_string(T);
  auto p = MakeParticipant(50, tag);
  auto sub = std::move(SegmentSubscriber::Create(p)).value();
  testing::Child peer({TRUAV_DDS_TEST_PEER, "segments", "50", tag, "0", std::to_string(T)});
  if (peer.ReadLine(20s) != "matched") {
    state.SkipWithError("peer did not match");
    return;
  }
  std::vector<Segment> got;
  // Warm up: the stream is flowing.
  while (got.size() < 100) (void)sub->Take(&got, 100 - got.size(), 5s);
  const int64_t busy0 = sub->stats().busy_ns;
  size_t n = 0;
  for (auto _ : state) {
    got.clear();
    auto r = sub->Take(&got, 1, 5s);
    if (!r.ok() || r.value() != 1) {
      state.SkipWithError("no segment within 5 s");
      break;
    }
    ++n;
  }
  const double busy_us = (sub->stats().busy_ns - busy0) / 1e3;
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * SegmentBytes(T)));
  state.counters["learner_us_per_seg"] = n ? busy_us / n : 0;
  state.counters["learner_ns_per_step"] = n ? busy_us * 1e3 / (double(n) * T) : 0;
  state.counters["rejected"] = static_cast<double>(sub->rejected_total());
  peer.Finish(5s);
}
BENCHMARK(BM_SegmentLoopback)->Arg(200)->Arg(1000)->UseRealTime()->MinTime(BenchMinTime(2.0));

void BM_SegmentInProcess(benchmark::State& state) {
  const uint32_t T = static_cast<uint32_t>(state.range(0));
  const std::string tag = "bench_inproc_" + std::to_string(getpid()) + "_" + std::to_string(T);
  auto pa = MakeParticipant(51, tag), pb = MakeParticipant(51, tag);
  auto sub = std::move(SegmentSubscriber::Create(pb)).value();
  auto pub = std::move(SegmentPublisher::Create(pa)).value();
  (void)pub->WaitForSubscribers(1, 5s);
  Segment seg = testing::MakeUniformSegment(T, 0);
  std::vector<Segment> got;
  for (auto _ : state) {
    ++seg.seq;
    if (!pub->Publish(seg).ok()) state.SkipWithError("publish failed");
    got.clear();
    if (sub->Take(&got, 1, 5s).value() != 1) state.SkipWithError("take failed");
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * SegmentBytes(T)));
  state.counters["pub_us"] = pub->stats().busy_ns / 1e3 / state.iterations();
  state.counters["take_us"] = sub->stats().busy_ns / 1e3 / state.iterations();
}
BENCHMARK(BM_SegmentInProcess)->Arg(200)->Arg(1000)->UseRealTime();

void BM_WeightsInProcess(benchmark::State& state) {
  const std::string tag = "bench_w_" + std::to_string(getpid());
  auto pa = MakeParticipant(52, tag), pb = MakeParticipant(52, tag);
  auto sub = std::move(WeightsSubscriber::Create(pb)).value();
  auto pub = std::move(WeightsPublisher::Create(pa)).value();
  PolicyWeights w;
  w.learner_session = 1;
  w.policy.assign(static_cast<size_t>(state.range(0)), 'x');
  std::vector<PolicyWeights> got;
  for (auto _ : state) {
    ++w.version;
    if (!pub->Publish(w).ok()) state.SkipWithError("publish failed");
    got.clear();
    if (sub->Take(&got, 1, 5s).value() != 1) state.SkipWithError("take failed");
  }
  state.SetBytesProcessed(state.iterations() * state.range(0));
  state.counters["pub_us"] = pub->stats().busy_ns / 1e3 / state.iterations();
  state.counters["take_us"] = sub->stats().busy_ns / 1e3 / state.iterations();
}
BENCHMARK(BM_WeightsInProcess)->Arg(100000)->UseRealTime();

void BM_EmptyTake(benchmark::State& state) {
  const std::string tag = "bench_empty_" + std::to_string(getpid());
  auto p = MakeParticipant(52, tag);
  auto sub = std::move(SegmentSubscriber::Create(p)).value();
  const auto timeout = std::chrono::milliseconds(state.range(0));
  std::vector<Segment> got;
  for (auto _ : state) {
    if (sub->Take(&got, 8, timeout).value() != 0) state.SkipWithError("took a sample");
  }
}
BENCHMARK(BM_EmptyTake)->Arg(0)->Arg(20)->UseRealTime();

}  // namespace
}  // namespace truav::dds

BENCHMARK_MAIN();
