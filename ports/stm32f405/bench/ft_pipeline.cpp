// Instruction count per sample of the whole F/T pipeline (firmware/ft FtPipeline::process) with
// every stage on, and of its two largest stages alone. Goal: the pipeline under 2,000
// instructions per sample, so 8 kHz fits in a tenth of a 168 MHz core (docs/performance.md).
#include <cstdint>

#include "bench.hpp"
#include "ft/pipeline.hpp"

using namespace ftskill;
using namespace ftskill::ft;

namespace {

FtPipeline g_pipeline;
constexpr int kInputs = 64;
RawGaugeSample g_inputs[kInputs];
volatile float g_sink = 0.0f;

void configure() {
  FtConfig c;
  c.calibration.channels = 6;
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 6; ++k) {
      c.calibration.matrix[r][k] = r == k ? 1.0e-4f : 2.0e-6f * static_cast<float>((r + k) % 3);
      if (r >= 3) c.calibration.matrix[r][k] *= 0.05f;
    }
    c.calibration.offsets[r] = 100.0f * static_cast<float>(r);
  }
  c.tool_load.mass_kg = 0.8f;
  c.tool_load.com_m[2] = 0.06f;
  c.tool_load.gravity_from_robot = true;
  c.tool_frame.rotation[0][0] = 0.955336f;
  c.tool_frame.rotation[0][1] = -0.295520f;
  c.tool_frame.rotation[1][0] = 0.295520f;
  c.tool_frame.rotation[1][1] = 0.955336f;
  c.tool_frame.origin_m[2] = 0.12f;
  c.tare.window_samples = 16;
  c.filter.sample_rate_hz = 8000.0f;
  for (float& f : c.filter.cutoff_hz) f = 200.0f;
  c.health.stuck_window = 500;
  if (!ok(g_pipeline.configure(c))) {
    bench::print_line("bench ft configuration refused\n");
    return;
  }
  for (int i = 0; i < kInputs; ++i) {
    Wrench w;
    w.fx = 0.01f * static_cast<float>(i % 9);
    w.fz = -8.0f + 0.01f * static_cast<float>(i % 7);
    w.my = 0.001f * static_cast<float>(i % 5);
    if (!ok(gauge_counts_for_wrench(c.calibration, w, g_inputs[i]))) bench::print_line("bench ft inverse failed\n");
  }
  for (int i = 0; i < 64; ++i) (void)g_pipeline.process(g_inputs[i % kInputs]);  // past the start-up tare
}

}  // namespace

void bench_run() {
  configure();
  constexpr std::uint32_t kIterations = 1000;
  std::uint32_t valid = 0;
  {
    bench::Measure m;
    for (std::uint32_t n = 0; n < kIterations; ++n) {
      const FtOutput out = g_pipeline.process(g_inputs[n % kInputs]);
      valid += out.valid ? 1u : 0u;
    }
    bench::report("ft.pipeline_per_sample", m.instructions(), kIterations);
  }
  if (valid != kIterations) bench::print_line("bench ft.pipeline samples not valid\n");
  {
    Calibration cal;
    (void)cal.configure(g_pipeline.config().calibration);
    float acc = 0.0f;
    bench::Measure m;
    for (std::uint32_t n = 0; n < kIterations; ++n) acc += cal.apply(g_inputs[n % kInputs].counts)(0);
    bench::report("ft.calibration_apply", m.instructions(), kIterations);
    g_sink = acc;
  }
  {
    WrenchFilter filter;
    (void)filter.configure(g_pipeline.config().filter);
    Vec6 x = Vec6::Constant(1.0f);
    bench::Measure m;
    for (std::uint32_t n = 0; n < kIterations; ++n) x = filter.apply(x);
    bench::report("ft.filter_apply", m.instructions(), kIterations);
    g_sink = x(0);
  }
}
