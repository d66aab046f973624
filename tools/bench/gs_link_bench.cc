// Ground Station link benchmarks: the cost per packet of signing (HMAC-SHA-256 over a
// 128-byte pose, gs_signing.h) and of checking a signature, and a pose through the
// stream decoder keyed and unkeyed. Prints Google Benchmark tables and one summary line.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/gs_stream.h"

namespace {

namespace gs = hexsim::wire::gs;

gs::SigningKey BenchKey() {
  gs::SigningKey key;
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(17 * i + 3);
  return key;
}

std::vector<uint8_t> HoverPose(uint32_t seq) {
  gs::PoseMsg m;
  m.stamp_gs_us = 100'000 * static_cast<int64_t>(seq);
  m.p_ned_m = {0.01, -0.02, -1.0};
  m.euler_rad = {0.01, -0.01, 0.3};
  return gs::Encode(gs::Packet{seq, m});
}

// Packets signed with increasing stamps, so that each passes the replay rule once.
std::vector<std::vector<uint8_t>> SignedPoses(size_t count) {
  gs::Signer signer(BenchKey(), 1);
  std::vector<std::vector<uint8_t>> out;
  for (size_t i = 0; i < count; ++i) {
    std::vector<uint8_t> p = HoverPose(static_cast<uint32_t>(i + 1));
    signer.Sign(&p, static_cast<int64_t>(i) * 100'000);
    out.push_back(std::move(p));
  }
  return out;
}

constexpr size_t kBatch = 4096;

// Signing one pose in place (flag, CRC again, stamp, MAC).
void BM_SignPose(benchmark::State& state) {
  gs::Signer signer(BenchKey(), 1);
  const std::vector<uint8_t> plain = HoverPose(1);
  uint8_t bytes[gs::kMaxSignedPacketSize];
  int64_t clock_us = 0;
  for (auto _ : state) {
    std::copy(plain.begin(), plain.end(), bytes);
    const size_t n = signer.Sign(bytes, plain.size(), sizeof bytes, clock_us += 100'000);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(bytes);
  }
}
BENCHMARK(BM_SignPose)->Unit(benchmark::kNanosecond);

// Checking one signed pose (MAC in constant time, replay and stale rules).
void BM_VerifyPose(benchmark::State& state) {
  const std::vector<std::vector<uint8_t>> packets = SignedPoses(kBatch);
  auto verifier = std::make_unique<gs::Verifier>(BenchKey());
  size_t i = 0;
  for (auto _ : state) {
    if (i == kBatch) {
      state.PauseTiming();
      verifier = std::make_unique<gs::Verifier>(BenchKey());
      i = 0;
      state.ResumeTiming();
    }
    const gs::DecodeStatus s = verifier->Check(packets[i].data(), packets[i].size(), 0.0);
    benchmark::DoNotOptimize(s);
    ++i;
  }
}
BENCHMARK(BM_VerifyPose)->Unit(benchmark::kNanosecond);

// One pose through the stream decoder: arg 0 unsigned and unkeyed, 1 signed and keyed.
void BM_DecodePoseStream(benchmark::State& state) {
  const bool keyed = state.range(0) != 0;
  const std::vector<std::vector<uint8_t>> signed_packets = SignedPoses(keyed ? kBatch : 1);
  const std::vector<uint8_t> plain = HoverPose(1);
  std::vector<gs::Packet> out;
  out.reserve(kBatch);
  gs::LinkGuardParams guard;
  guard.max_packets_per_s = 1e6;
  guard.max_packets_burst = 1e6;
  auto decoder = std::make_unique<gs::PacketDecoder>();
  if (keyed) decoder->RequireSignatures(BenchKey(), guard);
  size_t i = 0;
  for (auto _ : state) {
    if (i == kBatch) {
      state.PauseTiming();
      decoder = std::make_unique<gs::PacketDecoder>();
      if (keyed) decoder->RequireSignatures(BenchKey(), guard);
      out.clear();
      i = 0;
      state.ResumeTiming();
    }
    const std::vector<uint8_t>& p = keyed ? signed_packets[i] : plain;
    benchmark::DoNotOptimize(decoder->Feed(p.data(), p.size(), &out));
    ++i;
  }
  state.counters["accepted"] = static_cast<double>(decoder->stats().accepted);
}
BENCHMARK(BM_DecodePoseStream)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// Console output plus one plain summary line per figure.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter() : ConsoleReporter(isatty(STDOUT_FILENO) != 0 ? OO_Color : OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (!run.aggregate_name.empty()) continue;  // repetitions: the runs themselves only
      std::printf("summary: %s_ns_per_packet=%.1f\n", run.benchmark_name().c_str(),
                  run.GetAdjustedCPUTime());
    }
    std::fflush(stdout);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
