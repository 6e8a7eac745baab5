// QEMU instruction counts of the neural network controller's decisions, from a filtered sample to
// a CAN frame queued on the link (firmware/skill + firmware/artmap + firmware/fuzzy + firmware/proto):
//   controller.cycle_accumulate        a sample inside a measurement window (most 1 kHz cycles)
//   controller.decision_free_space     the window completes in free space: a Z- step is queued
//   controller.decision_recall_N       in contact: ARTMAP recall over N categories, motion queued
//   controller.decision_learn_N        Pattern-Motion Selection learns the last pair (ARTMAP learn
//                                      over N categories), then recall and queue the next motion
// N = 16, 64, 256 committed ARTa categories. One measured call is on_percept() + draining its
// actions into BoardLink::queue_motion(); the acknowledgement and the link's poll (transmission)
// happen outside the measurement. Instruction counts, not cycle counts (bench.hpp).
#include <cstdint>

#include "app/application.hpp"
#include "bench.hpp"
#include "proto/board_link.hpp"
#include "proto/messages.hpp"
#include "skill/controller.hpp"

namespace {

using namespace ftskill;

// A CAN bus that takes every frame and delivers what the bench injects.
class BenchBus final : public CanBus {
 public:
  CanSendResult send(const CanFrame&) override { return CanSendResult::kSent; }
  bool receive(CanRxFrame& out) override {
    if (count_ == 0) return false;
    out = inbox_[0];
    for (int i = 1; i < count_; ++i) inbox_[i - 1] = inbox_[i];
    --count_;
    return true;
  }
  CanCounters counters() const override { return {}; }
  bool bus_off() const override { return false; }
  void inject(const CanFrame& f, std::uint64_t t) {
    if (count_ < 8) inbox_[count_++] = CanRxFrame{f, t};
  }

 private:
  CanRxFrame inbox_[8];
  int count_ = 0;
};

nnc::ControllerNetwork g_network;
fuzzy::Classifier g_rules;
BenchBus g_bus;
proto::BoardLink g_link(g_bus, proto::BoardLinkConfig{});
std::uint64_t g_now = 0;
std::uint8_t g_counter = 0;
std::uint32_t g_seed = 12345;

std::uint16_t random_unorm() {
  g_seed = g_seed * 1664525u + 1013904223u;
  return static_cast<std::uint16_t>((g_seed >> 8) % (kUnormOne + 1u));
}

// The application's seams, on the bench's network and rules.
class BenchNetwork final : public skill::Network {
 public:
  MotionPrimitive predict(const NormalisedWrench& p) override {
    const artmap::Prediction r = g_network.predict(p.v);
    if (!r.found() || !r.familiar || !is_valid_primitive(static_cast<std::uint8_t>(r.category_b))) return MotionPrimitive::kNone;
    return static_cast<MotionPrimitive>(r.category_b);
  }
  Status learn(const NormalisedWrench& p, MotionPrimitive m) override {
    return g_network.learn_class(p.v, static_cast<std::uint16_t>(m));
  }
};
class BenchRules final : public skill::RuleBook {
 public:
  MotionPrimitive classify(const NormalisedWrench& p, bool chamfered) override {
    NormalisedWrench f{};
    for (int i = 0; i < 6; ++i) f[static_cast<std::size_t>(i)] = p.v[i];
    return g_rules.classify(f, chamfered ? fuzzy::RuleSet::kChamfered : fuzzy::RuleSet::kChamferless).motion;
  }
  bool chamfered(const NormalisedWrench&) override { return true; }
};
class BenchSink final : public skill::KnowledgeSink {
 public:
  Status store(const NormalisedWrench&, MotionPrimitive, skill::KnowledgeOrigin) override { return Status::kOk; }
};
BenchNetwork g_network_seam;
BenchRules g_rules_seam;
BenchSink g_sink_seam;

void inject_and_poll(const CanFrame& f) {
  g_now += 1000;
  g_bus.inject(f, g_now);
  g_link.poll(g_now);
  proto::LinkEvent e;
  while (g_link.next_event(e)) {
  }
}

void robot_heartbeat_and_insert() {
  CanFrame f;
  (void)proto::encode(proto::RobotHeartbeat{1, 0}, proto::kDefaultNodeId, f);
  inject_and_poll(f);
  (void)proto::encode(proto::RobotCommand{g_counter, proto::RobotCommandCode::kInsert, 0, 0}, proto::kDefaultNodeId, f);
  g_counter = static_cast<std::uint8_t>((g_counter + 1) % 15);
  inject_and_poll(f);
}

// The controller's actions into the link, as the application's drain does.
std::uint16_t g_link_seq = 0;
void drain(skill::NeuralNetworkController& c) {
  skill::Action a;
  while (c.take_action(a)) {
    if (a.kind != skill::ActionKind::kMotion) continue;
    const Result<std::uint16_t> r = g_link.queue_motion(a.primitive, proto::MotionPhase::kAlignment,
                                                        static_cast<std::uint16_t>(a.amount));
    if (r.ok()) g_link_seq = r.value();
  }
}

// Acknowledge the outstanding motion on both sides (not measured).
void acknowledge(skill::NeuralNetworkController& c) {
  g_now += 1000;
  g_link.poll(g_now);  // the motion leaves the queue: now the link waits for its ack
  CanFrame f;
  (void)proto::encode(proto::RobotMotionAck{g_link_seq, proto::AckResult::kDone}, proto::kDefaultNodeId, f);
  g_bus.inject(f, g_now);
  robot_heartbeat_and_insert();  // keeps the heartbeat alive and motion enabled
  c.on_motion_ack(true, g_now);
}

Percept percept(std::uint32_t merit_milli, Unorm fx) {
  Percept p;
  p.time_us = g_now;
  p.pattern.v[0] = fx;
  p.pattern.v[2] = 18000;
  p.merit_milli = merit_milli;
  p.force_mN[2] = static_cast<std::int32_t>(merit_milli);
  return p;
}

void fill_network(int categories) {
  g_network.clear();
  artmap::Config strict{};
  strict.rho_a = kUnormOne;  // every distinct pattern commits its own category
  (void)g_network.configure(strict);
  while (g_network.categories_a() < categories - 1) {
    Unorm p[6];
    for (Unorm& v : p) v = random_unorm();
    (void)g_network.learn_class(p, static_cast<std::uint16_t>(g_network.categories_a() % kMotionPrimitiveCount));
  }
  // The contact pattern of the bench is a category of its own that says X+ (not along Z, so
  // Pattern-Motion Selection may learn it).
  const NormalisedWrench contact = percept(10000, 20000).pattern;
  (void)g_network.learn_class(contact.v, static_cast<std::uint16_t>(MotionPrimitive::kXPlus));
  (void)g_network.configure(artmap::Config{});  // the seed's settings again (rho_a 0.2)
}

skill::ControllerSettings bench_settings() {
  skill::ControllerSettings s;
  s.settle_samples = 0;
  s.average_samples = 1;  // every sample after an ack completes a window: one decision per call
  s.end_z_minus_motions = 65000;
  s.max_insertion_motions = 65000;
  s.motion_timeout_us = 0xFFFFFFFFu;
  return s;
}

skill::NeuralNetworkController make_controller() {
  return skill::NeuralNetworkController(bench_settings(), g_network_seam, g_rules_seam, g_sink_seam);
}

constexpr std::uint32_t kIterations = 50;

void bench_free_space() {
  fill_network(16);
  skill::NeuralNetworkController c = make_controller();
  robot_heartbeat_and_insert();
  (void)c.start_insertion(g_now);
  std::uint64_t accumulate = 0, decide = 0;
  skill::ControllerSettings windowed = bench_settings();
  windowed.average_samples = 8;
  skill::NeuralNetworkController w(windowed, g_network_seam, g_rules_seam, g_sink_seam);
  (void)w.start_insertion(g_now);
  for (std::uint32_t i = 0; i < kIterations; ++i) {
    const Percept p = percept(100, kUnormHalf);  // 0.1 N: free space
    {
      bench::Measure m;
      w.on_percept(p);  // the first sample of an 8-sample window: accumulate only
      accumulate += m.instructions();
    }
    w = skill::NeuralNetworkController(windowed, g_network_seam, g_rules_seam, g_sink_seam);
    (void)w.start_insertion(g_now);
    {
      bench::Measure m;
      c.on_percept(p);
      drain(c);
      decide += m.instructions();
    }
    acknowledge(c);
  }
  bench::report("controller.cycle_accumulate", accumulate, kIterations);
  bench::report("controller.decision_free_space", decide, kIterations);
}

void bench_contact(int categories, bool learning) {
  fill_network(categories);
  skill::NeuralNetworkController c = make_controller();
  robot_heartbeat_and_insert();
  (void)c.start_insertion(g_now);
  // Enter contact once so a correction is pending.
  c.on_percept(percept(10000, 20000));
  drain(c);
  acknowledge(c);
  std::uint64_t total = 0;
  for (std::uint32_t i = 0; i < kIterations; ++i) {
    // learning: the correction cleared the contact (F_after < 0.1 F_before) -> learn, then
    // recall on the same (small but in-contact) pattern; recall: F_after = F_before -> recall only.
    const Percept after = learning ? percept(1500, 20000) : percept(10000, 20000);
    if (learning) {
      // Make the pending F_before large again (not measured): one recall decision at 20 N.
      c.on_percept(percept(20000, 20000));
      drain(c);
      acknowledge(c);
    }
    {
      bench::Measure m;
      c.on_percept(after);
      drain(c);
      total += m.instructions();
    }
    acknowledge(c);
  }
  char name[48] = "controller.decision_";
  int n = 20;
  const char* kind = learning ? "learn_" : "recall_";
  for (int k = 0; kind[k] != '\0'; ++k) name[n++] = kind[k];
  if (categories >= 100) name[n++] = static_cast<char>('0' + categories / 100);
  if (categories >= 10) name[n++] = static_cast<char>('0' + (categories / 10) % 10);
  name[n++] = static_cast<char>('0' + categories % 10);
  name[n] = '\0';
  bench::report(name, total, kIterations);
}

}  // namespace

void bench_run() {
  bench_free_space();
  for (int n : {16, 64, 256}) bench_contact(n, false);
  for (int n : {16, 64, 256}) bench_contact(n, true);
}
