// Instructions for one evaluation of the quality evaluator (firmware/quality) on the board image:
// the default table on 256 pseudo-random steps (mean and the worst single one), a step built to
// fire four rules in every system (the most a Ruspini table fires), a table whose terms all
// overlap so that all 25 rules of every system fire (the capacity's worst case), and one decode
// of a rules image. Goal: an evaluation under 3,000 instructions, worst case included
// (docs/performance.md, "Quality evaluator").
// Self-check first: the board's scores of eight fixed steps must be the host's, bit for bit
// (the constants below were printed by the host build of the same code; required mismatches=0).
#include <cstdint>

#include "bench.hpp"
#include "core/bytes.hpp"
#include "core/text_writer.hpp"
#include "quality/quality.hpp"
#include "quality/quality_image.hpp"

using namespace ftskill;
using namespace ftskill::quality;

namespace {

volatile float g_sink = 0.0f;

struct Lcg {
  std::uint32_t state;
  float unit() {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 16777216.0f;
  }
};

void print_count(const char* prefix, std::uint32_t v) {
  char buffer[96];
  TextWriter w(buffer, sizeof buffer);
  w.str(prefix).u64(v).str(" \n");
  bench::print_line(w.c_str());
}

// The host's scores of these steps (IEEE-754 bits), from the host build of firmware/quality.
struct Known {
  StepInputs in;
  std::uint32_t score_bits;
};
constexpr Known kKnown[8] = {
    {{0.0f, 0.0f, 30.0f, 1.6f}, 0x00000000u},    {{10.0f, 10.0f, 0.0f, 0.0f}, 0xBF800000u},
    {{1.0f, 6.0f, 12.0f, 0.9f}, 0xBF1DDDDEu},    {{-2.7f, 3.3f, 27.5f, 0.35f}, 0xBED9CDC0u},
    {{7.9f, -0.4f, 4.2f, 1.45f}, 0xBF5475EBu},   {{0.3f, 0.2f, 1.0f, 1.58f}, 0xBE855555u},
    {{4.44f, 5.55f, 16.6f, 0.77f}, 0xBF3FA57Du}, {{1.25f, 3.75f, 11.25f, 0.6f}, 0xBF100000u},
};

void self_check() {
  std::uint32_t mismatches = 0;
  for (const Known& k : kKnown) {
    const std::uint32_t bits = float_bits(evaluate(kDefaultRules, k.in).score.value);
    if (bits != k.score_bits) {
      char buffer[96];
      TextWriter w(buffer, sizeof buffer);
      w.str("bench quality.selfcheck got 0x").hex32(bits).str(" want 0x").hex32(k.score_bits).str("\n");
      bench::print_line(w.c_str());
      ++mismatches;
    }
  }
  print_count("bench quality.selfcheck mismatches=", mismatches);
}

// Every term of every input spans the whole range of its peaks and more, so every membership is
// > 0 inside it and all 25 rules of every system fire.
RuleTable all_rules_fire() {
  RuleTable t = kDefaultRules;
  for (FuzzySystem& s : t.system) {
    for (InputTerms& in : s.input) {
      const float first = in.term[0].b, last = in.term[kGradeCount - 1].b;
      const float lo = first < last ? first : last, hi = first < last ? last : first, span = hi - lo;
      for (Triangle& tr : in.term) tr = Triangle{lo - span, tr.b, hi + span};
    }
  }
  return t;
}

void measure_steps() {
  constexpr int kSteps = 256;
  static StepInputs steps[kSteps];
  Lcg rng{2022u};
  for (StepInputs& s : steps) {
    s = {-12.0f + 24.0f * rng.unit(), -12.0f + 24.0f * rng.unit(), -2.0f + 34.0f * rng.unit(), -0.3f + 2.3f * rng.unit()};
  }
  {
    bench::Measure m;
    for (const StepInputs& s : steps) g_sink = g_sink + evaluate(kDefaultRules, s).score.value;
    bench::report("quality.evaluate.mixed", m.instructions(), kSteps);
  }
  std::uint32_t worst = 0;
  for (const StepInputs& s : steps) {
    bench::Measure one;
    g_sink = g_sink + evaluate(kDefaultRules, s).score.value;
    const std::uint32_t i = one.instructions();
    worst = i > worst ? i : worst;
  }
  bench::report("quality.evaluate.worst_of_mixed", worst, 1);
  {
    // Every layer-1 input half-way between two peaks: four rules fire in FLS_A and FLS_B, and
    // their outputs land between two layer-2 peaks, four rules in FLS_C.
    const StepInputs four_each{1.25f, 3.75f, 11.25f, 0.6f};
    bench::Measure m;
    for (int i = 0; i < 16; ++i) g_sink = g_sink + evaluate(kDefaultRules, four_each).score.value;
    bench::report("quality.evaluate.four_rules_each", m.instructions(), 16);
  }
  {
    static const RuleTable wide = all_rules_fire();
    bench::Measure m;
    for (int i = 0; i < 16; ++i) g_sink = g_sink + evaluate(wide, steps[i]).score.value;
    bench::report("quality.evaluate.all_75_rules_fire", m.instructions(), 16);
  }
}

void measure_decode() {
  static std::uint8_t image[kImageBytes];
  std::size_t written = 0;
  if (encode_image(kDefaultRules, image, sizeof image, written) != Status::kOk) return;
  static QualityEvaluator q;
  bench::Measure m;
  const TableRefusal r = q.load(image, written);
  const std::uint32_t n = m.instructions();
  print_count(r == TableRefusal::kNone ? "bench quality.load_image.taken instructions_per_op=" : "bench quality.load_image.REFUSED instructions_per_op=", n);
}

}  // namespace

void bench_run() {
  self_check();
  measure_steps();
  measure_decode();
}
