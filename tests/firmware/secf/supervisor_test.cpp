// The supervisory state machine (supervisor.hpp) on seed 002's two merged sequences: the primary
// path's commands, the switch to a secondary path when one of its SECFs is met, the goal, each
// reaction to an SECF outside the graph (hold, back off along the last command, stop), the force
// limit's correction, the force guard (zero command, forced event, stop when it persists), the
// node timeout, and the executor's chain (grasp refused, flagged sample stops).
#include "secf/supervisor.hpp"

#include <memory>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "secf_test_skill.hpp"

using namespace ftskill;
using namespace ftskill::secf;

namespace {
constexpr std::uint64_t kPeriod = 10000;  // 100 Hz
std::uint8_t code(Secf s) { return static_cast<std::uint8_t>(s); }
}  // namespace

TEST_GROUP(Supervisor) {
  SkillGraph g = test::seed_graph();
  SkillSettings s;
  std::unique_ptr<Supervisor> sup;
  std::uint64_t t = 0;
  std::int32_t f[3] = {0, 0, 0};
  std::int32_t m[3] = {0, 0, 0};
  SupervisorOutput last;

  void setup() override { start(); }
  void start() {
    sup = std::make_unique<Supervisor>(g, s);
    t = 0;
    sup->start(t);
  }
  // `secf` for `periods` control periods; the number of events seen.
  int run(Secf secf, int periods) {
    int events = 0;
    for (int i = 0; i < periods; ++i, t += kPeriod) {
      last = sup->step(t, code(secf), f, m);
      events += last.event.fired ? 1 : 0;
    }
    return events;
  }
};

TEST(Supervisor, NoCommandBeforeTheFirstEvent) {
  run(Secf::kNoContact, 5);
  CHECK(sup->phase() == SupervisorPhase::kWaitingFirst);
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
}

TEST(Supervisor, FollowsThePrimaryPathWithEachNodesCommandAtTheConfiguredSpeeds) {
  LONGS_EQUAL(1, run(Secf::kNoContact, 12));
  CHECK(sup->phase() == SupervisorPhase::kMoving);
  LONGS_EQUAL(0, sup->current_path());
  LONGS_EQUAL(15700 * 5000 / 16384, last.velocity.linear_um_s[0]);  // 0.958 x 5 mm/s
  LONGS_EQUAL(-4700 * 5000 / 16384, last.velocity.linear_um_s[2]);
  LONGS_EQUAL(1, run(Secf::kRightFrontEdge, 12));
  LONGS_EQUAL(-2000, last.velocity.angular_mdeg_s[2]);  // pivot at 2 deg/s
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
  LONGS_EQUAL(1, run(Secf::kRightSide, 12));
  LONGS_EQUAL(-5000, last.velocity.linear_um_s[2]);
  LONGS_EQUAL(1, run(Secf::kRightBottom, 12));
  CHECK(sup->phase() == SupervisorPhase::kGoalReached);
  LONGS_EQUAL(0, last.velocity.linear_um_s[2]);
  LONGS_EQUAL(0, sup->counters().path_switches);
}

TEST(Supervisor, AnSecfOfAnotherPathSwitchesControlToThatPath) {
  run(Secf::kNoContact, 12);
  run(Secf::kBottom, 11);  // bottom is in path B only
  CHECK(last.path_switched);
  LONGS_EQUAL(1, sup->current_path());
  LONGS_EQUAL(5000, last.velocity.linear_um_s[0]);  // B's slide along the floor
  run(Secf::kRightFrontBottom, 12);
  LONGS_EQUAL(-2000, last.velocity.angular_mdeg_s[2]);
  run(Secf::kRightBottom, 12);
  CHECK(sup->phase() == SupervisorPhase::kGoalReached);
  LONGS_EQUAL(1, sup->counters().path_switches);
}

TEST(Supervisor, OutsideTheGraphHoldHoldsThenStopsAfterTheHoldTime) {
  s.reaction = OutsideGraphReaction::kHold;
  start();
  run(Secf::kNoContact, 12);
  run(Secf::kBackSide, 11);
  CHECK(sup->phase() == SupervisorPhase::kHolding);
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
  LONGS_EQUAL(code(Secf::kBackSide), sup->counters().last_outside);
  run(Secf::kBackSide, s.hold_ms / 10 + 1);
  CHECK(sup->phase() == SupervisorPhase::kStopped);
  CHECK(sup->stop_reason() == StopReason::kHoldTimeout);
}

TEST(Supervisor, OutsideTheGraphHoldEndsWhenAnSecfOfTheGraphReturns) {
  s.reaction = OutsideGraphReaction::kHold;
  start();
  run(Secf::kNoContact, 12);
  run(Secf::kBackSide, 20);
  run(Secf::kRightSide, 11);
  CHECK(sup->phase() == SupervisorPhase::kMoving);
  LONGS_EQUAL(-5000, last.velocity.linear_um_s[2]);
}

TEST(Supervisor, OutsideTheGraphBackOffReversesTheLastCommandThenStopsWhenExhausted) {
  run(Secf::kNoContact, 12);  // default reaction: back off at 50 %
  const std::int32_t vx = last.velocity.linear_um_s[0];
  run(Secf::kBackSide, 11);
  CHECK(sup->phase() == SupervisorPhase::kBackingOff);
  LONGS_EQUAL(-vx / 2, last.velocity.linear_um_s[0]);
  run(Secf::kBackSide, s.back_off_ms / 10 + 1);
  CHECK(sup->stop_reason() == StopReason::kBackOffExhausted);
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
}

TEST(Supervisor, OutsideTheGraphStopStopsAtOnceWithItsOwnReason) {
  s.reaction = OutsideGraphReaction::kStop;
  start();
  run(Secf::kNoContact, 12);
  run(Secf::kBottomLeftEdge, 11);
  CHECK(last.stop == StopReason::kOutsideGraph);
  CHECK(sup->phase() == SupervisorPhase::kStopped);
  LONGS_EQUAL(1, sup->counters().outside_graph);
}

TEST(Supervisor, AboveTheForceLimitTheCommandYieldsAlongTheForceTowardsTheSetValue) {
  run(Secf::kNoContact, 12);
  run(Secf::kRightSide, 12);  // command: -z at 5 mm/s
  f[0] = -10000;               // the wall pushes with 10 N (limit 8 N, set value 5 N)
  run(Secf::kRightSide, 1);
  CHECK(last.limited);
  // gain 2 mm/s per N x (10 - 5) N = 10 mm/s, capped at twice the speed (10 mm/s), along -x
  LONGS_EQUAL(-10000, last.velocity.linear_um_s[0]);
  LONGS_EQUAL(-5000, last.velocity.linear_um_s[2]);
  f[0] = -7000;  // below the limit: no correction
  run(Secf::kRightSide, 1);
  CHECK_FALSE(last.limited);
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
}

TEST(Supervisor, TheForceGuardStopsTheMotionAndTriggersTheClassifiedSecfAtOnce) {
  run(Secf::kNoContact, 12);
  run(Secf::kRightFrontEdge, 3);  // not yet persisted
  f[0] = -16000;                  // over the 15 N guard
  LONGS_EQUAL(1, run(Secf::kRightFrontEdge, 1));  // one event only in this period
  CHECK(last.guard);
  CHECK(last.event.by_guard);
  LONGS_EQUAL(code(Secf::kRightFrontEdge), sup->current_secf());
  LONGS_EQUAL(0, last.velocity.angular_mdeg_s[2]);
  f[0] = -3000;
  run(Secf::kRightFrontEdge, 1);
  LONGS_EQUAL(-2000, last.velocity.angular_mdeg_s[2]);  // guard released: the node's command
}

TEST(Supervisor, AGuardThatPersistsStopsTheSkill) {
  run(Secf::kNoContact, 12);
  m[1] = 700;  // 0.7 N m over the 0.6 N m guard
  run(Secf::kNoContact, s.guard_hold_ms / 10 + 1);
  CHECK(sup->stop_reason() == StopReason::kGuardPersisted);
}

TEST(Supervisor, ANodeWithoutEventForItsTimeoutStops) {
  s.node_timeout_ms = 300;
  start();
  run(Secf::kNoContact, 12 + 31);
  CHECK(sup->stop_reason() == StopReason::kNodeTimeout);
}

TEST(Supervisor, OperatorStopStops) {
  run(Secf::kNoContact, 12);
  sup->stop();
  run(Secf::kNoContact, 1);
  CHECK(sup->stop_reason() == StopReason::kOperator);
  LONGS_EQUAL(0, last.velocity.linear_um_s[0]);
}

TEST_GROUP(SkillExecutor) {
  std::unique_ptr<SkillExecutor> ex = std::make_unique<SkillExecutor>();
  std::vector<std::uint8_t> image;
  Grasp grasp;
  void setup() override {
    auto c = std::make_unique<SecfClassifier>();
    test::train_three(*c);
    image = test::encode(test::seed_graph(), SkillSettings{}, grasp, *c);
  }
};

TEST(SkillExecutor, RefusesToStartWithoutASkillAndRefusesAnotherGrasp) {
  CHECK(ex->start(0) == Status::kRefused);
  Grasp other;
  other.rotation_mdeg[2] = 90000;
  LONGS_EQUAL(static_cast<int>(SkillRefusal::kWrongGrasp), static_cast<int>(ex->load(image.data(), image.size(), other)));
  CHECK_FALSE(ex->loaded());
}

TEST(SkillExecutor, ClassifiesEachPerceptAndDrivesTheSupervisor) {
  LONGS_EQUAL(static_cast<int>(SkillRefusal::kNone), static_cast<int>(ex->load(image.data(), image.size(), grasp)));
  CHECK(ok(ex->start(0)));
  Percept p;
  SupervisorOutput out;
  for (int i = 0; i < 12; ++i) {
    p.time_us = static_cast<std::uint64_t>(i) * kPeriod;
    out = ex->step(p);
  }
  CHECK(out.phase == SupervisorPhase::kMoving);
  LONGS_EQUAL(code(Secf::kNoContact), ex->last_classified());
  p.sensor_ok = false;
  out = ex->step(p);
  CHECK(out.stop == StopReason::kSensor);
  CHECK(ex->supervisor().phase() == SupervisorPhase::kStopped);
}
