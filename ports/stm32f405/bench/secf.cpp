// Instructions for one control period of a contact-formation skill (firmware/secf): the executor's
// chain, SECF classification (normalise + Fuzzy ARTMAP predict), the event trigger and the
// supervisory state machine with force limit and guard, on seed 002's two merged sequences.
// The classifier is grown with deterministic pseudo-random patterns to exactly N categories (128 =
// the capacity, the worst case); the periods replay a scripted execution (free space, contacts that
// persist into events, path switches, force-limit corrections, a guard), so the mean includes
// events. Goal: under 10,000 instructions a period at 128 categories (docs/performance.md).
#include <cstdint>

#include "bench.hpp"
#include "secf/supervisor.hpp"

using namespace ftskill;
using namespace ftskill::secf;

namespace {

struct Lcg {
  std::uint32_t state;
  std::uint32_t next() {
    state = state * 1664525u + 1013904223u;
    return state;
  }
};

SecfClassifier g_classifier;
SkillExecutor g_executor;
std::uint8_t g_image[kMaxSkillImageBytes];
volatile std::uint32_t g_sink = 0;

SkillNode make_node(Secf s, std::uint8_t path, std::uint8_t next, std::int16_t dx, std::int16_t dz, std::int16_t rz) {
  SkillNode n;
  n.secf = static_cast<std::uint8_t>(s);
  n.path = path;
  n.next = next;
  n.direction[0] = dx;
  n.direction[2] = dz;
  n.rotation[2] = rz;
  return n;
}

SkillGraph seed_graph() {
  SkillGraph g;
  g.goal = static_cast<std::uint8_t>(Secf::kRightBottom);
  g.path_count = 2;
  g.node_count = 6;
  g.nodes[0] = make_node(Secf::kNoContact, 0, 1, 15700, -4700, 0);
  g.nodes[1] = make_node(Secf::kRightFrontEdge, 0, 2, 0, 0, -kQ14One);
  g.nodes[2] = make_node(Secf::kRightSide, 0, kToGoal, 0, -kQ14One, 0);
  g.nodes[3] = make_node(Secf::kNoContact, 1, 4, 3200, -16070, 0);
  g.nodes[4] = make_node(Secf::kBottom, 1, 5, kQ14One, 0, 0);
  g.nodes[5] = make_node(Secf::kRightFrontBottom, 1, kToGoal, 0, 0, -kQ14One);
  return g;
}

// The contact wrenches the periods cycle through (mN, mN·m): no contact, bottom, right front
// edge, right side over the force limit, and a guard.
struct Contact {
  std::int32_t f[3];
  std::int32_t m[3];
};
constexpr Contact kContacts[] = {
    {{0, 0, 0}, {0, 0, 0}},
    {{0, 0, 6000}, {0, 0, 0}},
    {{-6000, 0, 0}, {0, 120, -120}},
    {{-10000, 0, 0}, {0, 200, 0}},
    {{-16000, 0, 0}, {0, 320, 0}},
};

void measure_at(std::uint16_t categories, const char* name, const char* worst_name) {
  g_classifier.clear();
  ClassifierSettings s;
  s.training_vigilance = kUnormOne;
  (void)g_classifier.configure(s);
  // The five contacts first (so the scripted periods classify), then random patterns.
  constexpr std::uint8_t kLabels[5] = {0, 1, 2, 3, 3};  // NC, bottom, RFE, right side (limited, then guarded)
  for (std::uint8_t k = 0; k < 5; ++k) {
    (void)g_classifier.learn(g_classifier.normalise(kContacts[k].f, kContacts[k].m), kLabels[k]);
  }
  Lcg rng{2024u + categories};
  while (g_classifier.categories() < categories) {
    std::int32_t f[3], m[3];
    for (int i = 0; i < 3; ++i) {
      f[i] = static_cast<std::int32_t>(rng.next() % 40001u) - 20000;
      m[i] = static_cast<std::int32_t>(rng.next() % 1601u) - 800;
    }
    (void)g_classifier.learn(g_classifier.normalise(f, m), static_cast<std::uint8_t>(rng.next() % kSecfCount));
  }
  const SkillGraph g = seed_graph();
  std::size_t written = 0;
  if (!ok(encode_skill(g, SkillSettings{}, Grasp{}, g_classifier, g_image, sizeof g_image, written))) {
    bench::print_line("bench secf.selfcheck failures=1 (encode)\n");
    return;
  }
  if (g_executor.load(g_image, written, Grasp{}) != SkillRefusal::kNone) {
    bench::print_line("bench secf.selfcheck failures=1 (load)\n");
    return;
  }
  (void)g_executor.start(0);
  // 400 periods at 100 Hz: each contact for 80 periods (events after 100 ms), round and round.
  constexpr std::uint32_t kPeriods = 400;
  std::uint64_t total = 0;
  std::uint32_t events = 0;
  std::uint32_t worst = 0;
  Percept p;
  for (std::uint32_t i = 0; i < kPeriods; ++i) {
    const Contact& c = kContacts[(i / 80) % 5];
    p.time_us = static_cast<std::uint64_t>(i) * 10000u;
    for (int k = 0; k < 3; ++k) {
      p.force_mN[k] = c.f[k];
      p.moment_mNm[k] = c.m[k];
    }
    bench::Measure meas;
    const SupervisorOutput out = g_executor.step(p);
    const std::uint32_t n = meas.instructions();
    total += n;
    if (n > worst) worst = n;
    events += out.event.fired ? 1u : 0u;
    g_sink = g_sink + static_cast<std::uint32_t>(out.velocity.linear_um_s[0]);
  }
  bench::report(name, total, kPeriods);
  bench::report(worst_name, worst, 1);
  g_sink = g_sink + events;
}

}  // namespace

void bench_run() {
  measure_at(32, "secf.period.categories_32", "secf.period_worst.categories_32");
  measure_at(kCategories, "secf.period.categories_128", "secf.period_worst.categories_128");
  bench::print_line("bench secf.selfcheck failures=0\n");
}
