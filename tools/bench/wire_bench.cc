// MikroKopter wire benchmarks: decoder throughput on a stream of `D` frames with 1% of
// the bytes corrupted, and the cost of encoding one `D` frame. Prints Google Benchmark
// tables; the decoder rows carry MB_per_s (10^6 bytes per second of CPU time).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "bridge/wire/mk_debug_layout.h"
#include "bridge/wire/mk_frame.h"
#include "bridge/wire/mk_messages.h"

namespace {

namespace mk = hexsim::wire::mk;

// A representative hover DebugOut (values as the emulated board would send).
mk::DebugOut HoverDebugOut(int sample) {
  namespace L = mk::layout;
  mk::DebugOut d;
  d.analog[L::kAngleNick] = 3;
  d.analog[L::kAngleRoll] = -2;
  d.analog[L::kAccNick] = 12;
  d.analog[L::kAccRoll] = -7;
  d.analog[L::kAccZ] = -981;
  d.analog[L::kYawGyro] = 1;
  d.analog[L::kGas] = 139;
  d.analog[L::kVoltage] = 148;
  for (uint8_t idx : L::kMotorIndex) d.analog[idx] = 139;
  d.analog[L::kImuSample] = static_cast<int16_t>(sample % L::kImuSampleModulo);
  return d;
}

// 4 MB of back-to-back D frames with `corrupt_fraction` of the bytes replaced by random
// bytes (seeded); returns the stream.
std::vector<uint8_t> DStream(double corrupt_fraction) {
  std::vector<uint8_t> stream;
  stream.reserve(4u << 20);
  for (int i = 0; stream.size() < (4u << 20); ++i) {
    const mk::EncodedFrame f = mk::Encode(HoverDebugOut(i));
    stream.insert(stream.end(), f.data(), f.data() + f.size);
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  for (uint8_t& b : stream) {
    if (u(rng) < corrupt_fraction) b = static_cast<uint8_t>(byte(rng));
  }
  return stream;
}

void DecodeStreamBench(benchmark::State& state, double corrupt_fraction) {
  const std::vector<uint8_t> stream = DStream(corrupt_fraction);
  const size_t chunk = static_cast<size_t>(state.range(0));
  uint64_t frames = 0;
  uint64_t rejected = 0;
  for (auto _ : state) {
    mk::FrameDecoder decoder(mk::FrameDecoderParams{mk::kFcAddress});
    for (size_t at = 0; at < stream.size(); at += chunk) {
      const size_t n = std::min(chunk, stream.size() - at);
      decoder.Feed(stream.data() + at, n, [&](const mk::Frame& f) {
        benchmark::DoNotOptimize(f.payload[0]);
        ++frames;
      });
    }
    rejected += decoder.stats().rejected();
  }
  const double bytes = static_cast<double>(stream.size()) * static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["MB_per_s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsRate);
  state.counters["frames_ok_per_pass"] =
      static_cast<double>(frames) / static_cast<double>(state.iterations());
  state.counters["rejected_per_pass"] =
      static_cast<double>(rejected) / static_cast<double>(state.iterations());
}

// Decoder throughput, 1% corrupted bytes, read chunks of 64 B and 4 KiB.
void BM_DecodeDFrames1PercentCorrupt(benchmark::State& state) { DecodeStreamBench(state, 0.01); }
BENCHMARK(BM_DecodeDFrames1PercentCorrupt)->Arg(64)->Arg(4096)->Unit(benchmark::kMillisecond);

// Same stream without corruption, for comparison.
void BM_DecodeDFramesClean(benchmark::State& state) { DecodeStreamBench(state, 0.0); }
BENCHMARK(BM_DecodeDFramesClean)->Arg(4096)->Unit(benchmark::kMillisecond);

// Encoding one D frame into a caller buffer (allocation free).
void BM_EncodeDFrame(benchmark::State& state) {
  mk::DebugOut d = HoverDebugOut(0);
  uint8_t buf[mk::kMaxFrameBytes];
  int16_t sample = 0;
  for (auto _ : state) {
    d.analog[mk::layout::kImuSample] = ++sample;
    const size_t n = mk::Encode(d, mk::kFcAddress, buf, sizeof buf);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(buf);
  }
}
BENCHMARK(BM_EncodeDFrame)->Unit(benchmark::kNanosecond);

// Decoding one D frame: frame decoder plus message decoder.
void BM_DecodeOneDFrameToMessage(benchmark::State& state) {
  const mk::EncodedFrame f = mk::Encode(HoverDebugOut(5));
  mk::FrameDecoder decoder;
  mk::DebugOut out;
  for (auto _ : state) {
    decoder.Feed(f.data(), f.size, [&](const mk::Frame& fr) { mk::DecodeAs(fr, &out); });
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_DecodeOneDFrameToMessage)->Unit(benchmark::kNanosecond);

// Console output plus one plain summary line per headline figure (the decoder's
// throughput and the cost of encoding a D frame).
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter() : ConsoleReporter(isatty(STDOUT_FILENO) != 0 ? OO_Color : OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto mb = run.counters.find("MB_per_s");
      if (mb != run.counters.end()) {
        std::printf("summary: %s decoder_throughput_MB_per_s=%.1f (goal >= 100)\n",
                    run.benchmark_name().c_str(), mb->second.value);
      } else if (run.benchmark_name() == "BM_EncodeDFrame") {
        std::printf("summary: encode_D_frame_ns=%.1f\n", run.GetAdjustedCPUTime());
      }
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
