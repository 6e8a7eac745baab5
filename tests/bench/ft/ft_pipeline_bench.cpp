// Host benchmark: ns per sample of FtPipeline::process() with every stage on (non-diagonal
// 6 x 6 calibration, tool load, tare, tool frame with rotation and offset, Butterworth on all axes,
// stuck watch, normalisation, merit). Usage: ft_pipeline_bench [SAMPLES]
// Prints: bench ft.pipeline ns_per_sample=X samples=N valid=V
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ft/pipeline.hpp"

using namespace ftskill;
using namespace ftskill::ft;

namespace {

FtConfig bench_config() {
  FtConfig c;
  c.calibration.channels = 6;
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 6; ++k) c.calibration.matrix[r][k] = (r == k ? 1.0e-4f : 2.0e-6f * static_cast<float>((r + k) % 3));
    if (r >= 3) {
      for (int k = 0; k < 6; ++k) c.calibration.matrix[r][k] *= 0.05f;
    }
    c.calibration.offsets[r] = 100.0f * static_cast<float>(r);
  }
  c.tool_load.mass_kg = 0.8f;
  c.tool_load.com_m[2] = 0.06f;
  c.tool_load.gravity_from_robot = true;
  const float s = std::sin(0.3f), co = std::cos(0.3f);
  const float rot[3][3] = {{co, -s, 0.0f}, {s, co, 0.0f}, {0.0f, 0.0f, 1.0f}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.tool_frame.rotation[i][j] = rot[i][j];
  c.tool_frame.origin_m[2] = 0.12f;
  c.tare.window_samples = 64;
  c.filter.sample_rate_hz = 8000.0f;
  for (float& f : c.filter.cutoff_hz) f = 200.0f;
  c.health.stuck_window = 500;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const long samples = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 2000000;
  if (samples <= 0) {
    std::fprintf(stderr, "usage: ft_pipeline_bench [SAMPLES > 0]\n");
    return 2;
  }
  static FtPipeline pipeline;
  if (!ok(pipeline.configure(bench_config()))) {
    std::fprintf(stderr, "bench configuration refused: %s\n", to_string(pipeline.config_error()));
    return 1;
  }
  // Precomputed inputs so the loop measures the pipeline, not the generator.
  constexpr int kInputs = 1024;
  static RawGaugeSample inputs[kInputs];
  for (int i = 0; i < kInputs; ++i) {
    Wrench w;
    w.fx = 0.2f * std::sin(0.01f * static_cast<float>(i));
    w.fz = -8.0f + 0.01f * static_cast<float>(i % 7);
    w.my = 0.05f * std::cos(0.02f * static_cast<float>(i));
    if (!ok(gauge_counts_for_wrench(pipeline.config().calibration, w, inputs[i]))) return 1;
    inputs[i].timestamp_us = static_cast<std::uint64_t>(i) * 125u;
  }
  double sink = 0.0;
  long valid = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 0; n < samples; ++n) {
    const FtOutput out = pipeline.process(inputs[n % kInputs]);
    sink += out.merit;
    valid += out.valid ? 1 : 0;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const FtOutput last = pipeline.process(inputs[0]);
  if (!last.valid) std::fprintf(stderr, "last sample not valid: fault %s, tared %d\n", to_string(last.fault), last.tared ? 1 : 0);
  const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(samples);
  std::printf("bench ft.pipeline ns_per_sample=%.1f samples=%ld valid=%ld (checksum %.3f)\n", ns, samples, valid, sink);
  return 0;
}
