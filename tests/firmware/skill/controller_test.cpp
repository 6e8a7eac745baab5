// firmware/skill: the neural network controller (seed 000 Fig. 1, Fig. 3) and the ACQ-PKB
// acquisition, driven by a scripted fake robot and a compliant-contact cell (fake_cell.hpp).
#include <cstdint>
#include <functional>
#include <vector>

#include "fake_cell.hpp"
#include "skill/controller.hpp"
#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;
using ftskill::test::FakeRobot;
using ftskill::test::SignRules;
using ftskill::test::TableNetwork;
using ftskill::test::VectorSink;

namespace {

struct Rig {
  TableNetwork network;
  SignRules rules;
  VectorSink sink;
  FakeRobot robot;
  ControllerSettings settings;
  std::uint64_t t = 0;

  NeuralNetworkController make() { return NeuralNetworkController(settings, network, rules, sink); }

  // Teach the network the pattern the cell gives at this pose with motion m.
  void teach(double x_um, double z_um, MotionPrimitive m) {
    test::CellModel c = robot.cell;
    c.x_um = x_um;
    c.z_um = z_um;
    network.pairs.push_back({test::percept_of(c, 0).pattern, m});
  }
};

std::size_t count_zone(const std::vector<Zone>& zones, Zone z) {
  std::size_t n = 0;
  for (Zone q : zones) n += q == z ? 1 : 0;
  return n;
}

}  // namespace

TEST_GROUP(Insertion){Rig rig;};

TEST(Insertion, DescendsInFreeSpaceAndEndsAfter140ZMinusMotions) {
  rig.robot.cell.x_um = 0;  // centred: the peg never touches
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.t = rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(140u, c.status().z_minus_motions);
  CHECK_EQUAL(0u, c.status().alignment_motions);
  CHECK_EQUAL(140u, rig.robot.count_motions(MotionPurpose::kInsertion));
  for (const Action& a : rig.robot.actions) {
    if (a.kind != ActionKind::kMotion) continue;
    CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZMinus), static_cast<int>(a.primitive));
    CHECK_EQUAL(rig.settings.insertion_step_um, a.amount);
  }
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kFinished));
  CHECK_EQUAL(0u, rig.network.pairs.size());  // nothing learned in free space
  DOUBLES_EQUAL(500.0 - 140 * 100.0, rig.robot.cell.z_um, 1e-9);
  // Nothing moves after the end condition.
  const std::size_t before = rig.robot.actions.size();
  rig.robot.run(c, rig.t, rig.t + 500000);
  CHECK_EQUAL(before, rig.robot.actions.size());
  CHECK_EQUAL(1u, c.status().insertions_completed);
}

TEST(Insertion, EndConditionIsASetting) {
  rig.robot.cell.x_um = 0;
  rig.settings.end_z_minus_motions = 7;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 10000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(7u, c.status().z_minus_motions);
}

TEST(Insertion, RequestCanFixTheRuleSetAndTheDepth) {
  rig.robot.cell.x_um = -300;
  auto c = rig.make();  // empty network: the rules answer, with the rule set the request fixed
  InsertionRequest r;
  r.rules = RuleChoice::kChamferless;
  r.end_z_minus_motions = 12;
  CHECK_TRUE(ok(c.start_insertion(0, r)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(12u, c.status().z_minus_progress);
  CHECK_EQUAL(13u, c.status().z_minus_motions);  // the one that met the chamfer did not count
  CHECK_EQUAL(12u, c.status().end_z_minus_motions);
  CHECK_FALSE(c.status().chamfered);
  CHECK_EQUAL(0, rig.rules.chamfer_calls);  // not decided at contact: fixed by the request
  CHECK_TRUE(c.status().fuzzy_fallbacks >= 1);
}

TEST(Insertion, RecallsCorrectionAtContactAndLearnsThePairThatClearedIt) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  auto c = rig.make();
  std::vector<Zone> zones;
  Zone last = Zone::kNone;
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] {
    if (c.status().last_zone != last) {
      last = c.status().last_zone;
      zones.push_back(last);
    }
    return c.status().mode == Mode::kDone;
  });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  // -300 -> -200 -> -100 do not clear the chamfer contact (recall only); -100 -> 0 does (learning).
  CHECK_EQUAL(3u, c.status().alignment_motions);
  // 141 Z-: the one that met the chamfer pressed (F 0 -> 2.2 N) and moved nothing, so the end
  // condition counted the other 140.
  CHECK_EQUAL(140u, c.status().z_minus_progress);
  CHECK_EQUAL(141u, c.status().z_minus_motions);
  CHECK_EQUAL(144u, c.status().motions);
  CHECK_EQUAL(1u, c.status().patterns_learned);
  CHECK_EQUAL(1u, count_zone(zones, Zone::kLearning));
  CHECK_TRUE(count_zone(zones, Zone::kRecall) >= 1);
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kLearned));
  // The EKB grew by the learned pair: the pattern seen before the last X+ (at x = -100).
  CHECK_EQUAL(1u, rig.sink.entries.size());
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kXPlus), static_cast<int>(rig.sink.entries[0].m));
  CHECK_EQUAL(static_cast<int>(KnowledgeOrigin::kEnhanced), static_cast<int>(rig.sink.entries[0].origin));
  test::CellModel at = rig.robot.cell;
  at.x_um = -100;
  at.z_um = -100;
  const NormalisedWrench expected = test::percept_of(at, 0).pattern;
  for (int i = 0; i < 6; ++i) CHECK_EQUAL(expected.v[i], rig.sink.entries[0].p.v[i]);
  CHECK_EQUAL(3u, rig.network.pairs.size());
  CHECK_EQUAL(1, rig.network.learn_calls);
  CHECK_TRUE(c.status().chamfer_decided);
  CHECK_EQUAL(1, rig.rules.chamfer_calls);  // decided once, at the first contact
  DOUBLES_EQUAL(0.0, rig.robot.cell.x_um, 1e-9);
  CHECK_EQUAL(0u, rig.robot.count(ActionKind::kStop));
  CHECK_TRUE(rig.robot.max_actions_per_call <= 3);
}

TEST(Insertion, AMonitorsVetoKeepsThePairThatClearedTheContactFromBeingLearned) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.robot.veto_learning = true;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  // The same insertion as above: the correction that cleared the contact is judged a learning one,
  // and nothing is learned from it.
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(144u, c.status().motions);
  CHECK_EQUAL(0u, c.status().patterns_learned);
  CHECK_EQUAL(1u, c.status().learn_vetoed);
  CHECK_EQUAL(2u, rig.network.pairs.size());
  CHECK_EQUAL(0u, rig.sink.entries.size());
  CHECK_EQUAL(0u, rig.robot.count(ActionKind::kLearned));
}

TEST(Insertion, DoesNotLearnTheZPlusRecoveryAtContact) {
  // Centred over a shallow hole: at the bottom the network says Z+, which clears the contact and
  // meets Eq. (1), but the seed forbids learning it (§3.2.1).
  rig.robot.cell.x_um = 0;
  rig.robot.cell.hole_depth_um = 200;
  test::CellModel bottom = rig.robot.cell;
  bottom.z_um = -300;
  rig.network.pairs.push_back({test::percept_of(bottom, 0).pattern, MotionPrimitive::kZPlus});
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  auto c = rig.make();
  bool saw_learning_zone = false;
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] {
    saw_learning_zone = saw_learning_zone || c.status().last_zone == Zone::kLearning;
    return c.status().mode == Mode::kDone || c.status().mode == Mode::kFault;
  });
  CHECK_TRUE(saw_learning_zone);
  CHECK_EQUAL(0u, c.status().patterns_learned_total);
  CHECK_EQUAL(0, rig.network.learn_calls);
  CHECK_EQUAL(0u, rig.sink.entries.size());
}

TEST(Insertion, ForceOverLimitStopsRaisesFaultAndWaitsForReposition) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  // Push 45 N onto the peg while the correction that would clear the contact is under way.
  std::uint64_t t = rig.robot.run(c, 0, 60000000, [&] { return c.status().alignment_motions == 3; });
  rig.robot.cell.extra_fz_N = 45;
  const std::size_t motions_before = rig.robot.count(ActionKind::kMotion);
  t = rig.robot.run(c, t, t + 2000);
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(c.status().fault));
  CHECK_EQUAL(static_cast<int>(Zone::kErrorRecovery), static_cast<int>(c.status().last_zone));
  const std::size_t n = rig.robot.actions.size();
  CHECK_EQUAL(static_cast<int>(ActionKind::kStop), static_cast<int>(rig.robot.actions[n - 2].kind));
  CHECK_EQUAL(static_cast<int>(ActionKind::kFault), static_cast<int>(rig.robot.actions[n - 1].kind));
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(rig.robot.actions[n - 1].fault));
  // Silence: no motion, no second fault, while waiting; nothing learned from the unsafe samples.
  t = rig.robot.run(c, t, t + 1000000);
  CHECK_EQUAL(n, rig.robot.actions.size());
  CHECK_EQUAL(motions_before, rig.robot.count(ActionKind::kMotion));
  CHECK_EQUAL(0u, c.status().patterns_learned);
  CHECK_EQUAL(0, rig.network.learn_calls);
  CHECK_FALSE(c.motion_enabled());
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.start_insertion(t)));
  // The operator repositions: the insertion resumes and completes.
  rig.robot.cell.extra_fz_N = 0;
  CHECK_TRUE(ok(c.reposition_done(t)));
  rig.robot.run(c, t, t + 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_TRUE(rig.robot.count(ActionKind::kMotion) > motions_before);
}

TEST(Insertion, ExternalLimitFaultEntersErrorRecoveryOtherFaultsLatch) {
  auto c = rig.make();
  c.on_fault(Fault::kForceLimit, 0);
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  c.on_fault(Fault::kTorqueLimit, 1);  // already stopped for a limit: no second frame pair
  Action a;
  std::size_t n = 0;
  while (c.take_action(a)) ++n;
  CHECK_EQUAL(2u, n);
  c.on_fault(Fault::kSensorFault, 2);  // a sensor fault escalates to a latched fault
  CHECK_EQUAL(static_cast<int>(Mode::kFault), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.reposition_done(3)));
}

TEST(Insertion, TorqueLimitIsTheMomentMagnitude) {
  auto c = rig.make();
  Percept p;
  p.moment_mNm[0] = 1200;
  p.moment_mNm[1] = 1599;  // |m| = 1999.2 mN·m < 2000
  c.on_percept(p);
  Action a;
  CHECK_FALSE(c.take_action(a));
  p.moment_mNm[1] = 1600;  // |m| = 2000 mN·m
  c.on_percept(p);
  CHECK_TRUE(c.take_action(a));
  CHECK_EQUAL(static_cast<int>(ActionKind::kStop), static_cast<int>(a.kind));
  CHECK_TRUE(c.take_action(a));
  CHECK_EQUAL(static_cast<int>(Fault::kTorqueLimit), static_cast<int>(a.fault));
  CHECK_FALSE(c.take_action(a));
}

TEST(Insertion, MeritLimitIsTheErrorRecoveryZone) {
  rig.settings.merit_limit_milli = 5000;
  auto c = rig.make();
  Percept p;
  p.merit_milli = 4999;
  c.on_percept(p);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(c.status().mode));
  p.merit_milli = 5000;
  c.on_percept(p);
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kMeritLimit), static_cast<int>(c.status().fault));
}

TEST(Insertion, SensorFaultLatchesUntilCleared) {
  rig.robot.cell.x_um = 0;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  std::uint64_t t = rig.robot.run(c, 0, 200000);
  Percept bad = test::percept_of(rig.robot.cell, t);
  bad.sensor_ok = false;
  c.on_percept(bad);
  rig.robot.take(c, t);
  CHECK_EQUAL(static_cast<int>(Mode::kFault), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kSensorFault), static_cast<int>(c.status().fault));
  const std::size_t n = rig.robot.actions.size();
  t = rig.robot.run(c, t + 1000, t + 500000);
  CHECK_EQUAL(n, rig.robot.actions.size());
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.reposition_done(t)));
  CHECK_TRUE(ok(c.clear_fault(t)));
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(c.status().mode));
  CHECK_TRUE(ok(c.start_insertion(t)));
}

TEST(Insertion, LostHeartbeatStopsMotionOutput) {
  rig.robot.cell.x_um = 0;
  rig.robot.ack_delay_us = 20000;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  std::uint64_t t = rig.robot.run(c, 0, 40000, [&] { return c.status().motion_in_flight; });
  c.on_fault(Fault::kHeartbeatLost, t);
  rig.robot.take(c, t);
  const std::size_t n = rig.robot.actions.size();
  CHECK_EQUAL(static_cast<int>(ActionKind::kStop), static_cast<int>(rig.robot.actions[n - 2].kind));
  CHECK_EQUAL(static_cast<int>(Fault::kHeartbeatLost), static_cast<int>(rig.robot.actions[n - 1].fault));
  c.on_motion_ack(true, t + 1000);  // the late ack of the stopped motion changes nothing
  CHECK_EQUAL(1u, c.status().stale_acks);
  c.on_fault(Fault::kHeartbeatLost, t + 2000);  // latched: no second fault frame
  rig.robot.run(c, t + 3000, t + 500000);
  CHECK_EQUAL(n, rig.robot.actions.size());
}

TEST(Insertion, UnacknowledgedMotionTimesOut) {
  rig.robot.cell.x_um = 0;
  rig.robot.acknowledge = false;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 1900000);
  CHECK_EQUAL(static_cast<int>(Mode::kInsertion), static_cast<int>(c.status().mode));
  rig.robot.run(c, 1900000, 2200000);
  CHECK_EQUAL(static_cast<int>(Mode::kFault), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kMotionTimeout), static_cast<int>(c.status().fault));
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kMotion));
}

TEST(Insertion, RefusedMotionIsAFault) {
  rig.robot.cell.x_um = 0;
  rig.robot.refuse = true;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 200000);
  CHECK_EQUAL(static_cast<int>(Fault::kMotionRejected), static_cast<int>(c.status().fault));
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kMotion));
}

TEST(Insertion, CommandsAreRefusedInTheWrongMode) {
  auto c = rig.make();
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.reposition_done(0)));
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.clear_fault(0)));
  CHECK_TRUE(ok(c.start_insertion(0)));
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.start_insertion(0)));
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(c.start_acquisition(0, KnowledgeAcquisitionSettings{})));
  c.stop(0);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(c.status().mode));
  Action a;
  CHECK_TRUE(c.take_action(a));
  CHECK_EQUAL(static_cast<int>(ActionKind::kStop), static_cast<int>(a.kind));
}

TEST(Insertion, FullNetworkIsCountedAndTheInsertionGoesOn) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.network.capacity = 2;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(1u, c.status().learn_refused);
  CHECK_EQUAL(0u, c.status().patterns_learned);
  CHECK_EQUAL(0u, rig.robot.count(ActionKind::kLearned));
  CHECK_EQUAL(0u, rig.sink.entries.size());
}

TEST(Insertion, FullKnowledgeBaseIsCounted) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.sink.capacity = 0;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(1u, c.status().patterns_learned);
  CHECK_EQUAL(1u, c.status().learn_refused);
}

TEST(Insertion, SilentNetworkFallsBackToTheFuzzyRules) {
  rig.robot.cell.x_um = -300;
  auto c = rig.make();  // empty network: predicts nothing
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode == Mode::kDone; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(3u, c.status().fuzzy_fallbacks);
  CHECK_EQUAL(1u, c.status().patterns_learned);
}

TEST(Insertion, NoPredictionAtAllIsErrorRecovery) {
  rig.robot.cell.x_um = -300;
  rig.rules.silent = true;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kNoPrediction), static_cast<int>(c.status().fault));
}

TEST(Insertion, MotionBudgetBoundsAStuckInsertion) {
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXMinus);  // wrong: pushes the peg away for ever
  rig.settings.max_insertion_motions = 30;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Fault::kMotionBudget), static_cast<int>(c.status().fault));
  CHECK_EQUAL(30u, c.status().motions);
}

namespace {

// The peg 300 um off on a chamferless rim (no lateral force) and a network that says Z- for it
// and for free space.
void on_a_rim_answering_z_minus(Rig& rig) {
  rig.robot.cell.x_um = -300;
  rig.robot.cell.k_lat_N_per_um = 0;
  rig.teach(-300, -100, MotionPrimitive::kZMinus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
}

}  // namespace

TEST(Insertion, ZMinusPressingOnARimIsNotCountedForTheEndCondition) {
  // The peg sits on the rim (outside the play, no chamfer: no lateral force) and the network says
  // Z- for everything. Each Z- then presses 5 N harder and does not move the peg: it goes out, but
  // the end condition does not count it, so the board never reports "insertion complete" there.
  on_a_rim_answering_z_minus(rig);
  rig.robot.cell.k_z_N_per_um = 0.05;
  rig.settings.end_z_minus_motions = 10;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(0u, rig.robot.count(ActionKind::kFinished));
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(c.status().fault));
  CHECK_EQUAL(5u, c.status().z_minus_progress);  // 500 um of free space: 5 steps that moved the peg
  CHECK_EQUAL(13u, c.status().z_minus_motions);  // and 8 presses up to the 40 N limit
  CHECK_EQUAL(c.status().motions, static_cast<std::uint16_t>(c.status().z_minus_motions + c.status().alignment_motions));
}

TEST(Insertion, ZMinusThatLeavesTheContactAsItWasIsCounted) {
  // Sliding down the hole against a constant 3 N drag: in contact, but no firmer after each step.
  rig.robot.cell.x_um = 0;
  rig.robot.cell.extra_fz_N = 3;
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.settings.end_z_minus_motions = 10;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_TRUE(c.status().in_contact);
  CHECK_EQUAL(10u, c.status().z_minus_progress);
  CHECK_EQUAL(10u, c.status().z_minus_motions);
}

namespace {

// The rotation jam: the peg is off by 100 um in x and 500 mdeg in Rz (the play is 50 um, 300 mdeg).
// The network knows X+ where the chamfer pushes +x and X- where only Mz pushes, so on its own it
// cycles X+ / X- for ever; the Mz it never answers says Rz-.
void teach_rotation_jam(Rig& rig) {
  rig.robot.cell.x_um = -100;
  rig.robot.cell.rz_mdeg = 500;
  rig.robot.cell.k_rot_Nm_per_um = 0.0015;  // Mz -0.15 N m at 0.1 mm: "neg" beyond the dead band
  const auto teach = [&](double x_um, double rz_mdeg, MotionPrimitive m) {
    test::CellModel at = rig.robot.cell;
    at.x_um = x_um;
    at.z_um = -100;
    at.rz_mdeg = rz_mdeg;
    rig.network.pairs.push_back({test::percept_of(at, 0).pattern, m});
  };
  teach(-100, 500, MotionPrimitive::kXPlus);
  teach(-100, 0, MotionPrimitive::kXPlus);
  teach(0, 500, MotionPrimitive::kXMinus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);  // free space
  rig.settings.end_z_minus_motions = 20;
  rig.settings.max_insertion_motions = 60;
}

std::size_t count_primitive(const FakeRobot& robot, MotionPrimitive m) {
  std::size_t n = 0;
  for (const Action& a : robot.actions) n += (a.kind == ActionKind::kMotion && a.primitive == m) ? 1 : 0;
  return n;
}

}  // namespace

TEST(Insertion, ATranslationBackToARecentPoseBecomesTheRotationMzAsksFor) {
  teach_rotation_jam(rig);
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  // X+, X- (back: Rz- instead), X- (Mz still neg: the rotation run goes on, Rz- instead) -> the
  // peg is at x = 0 and inside the rotational play: it drops in.
  CHECK_EQUAL(2u, c.status().recurrences);
  CHECK_EQUAL(2u, count_primitive(rig.robot, MotionPrimitive::kRzMinus));
  CHECK_EQUAL(0u, count_primitive(rig.robot, MotionPrimitive::kRzPlus));
  CHECK_EQUAL(3u, c.status().alignment_motions);
  DOUBLES_EQUAL(300.0, rig.robot.cell.rz_mdeg, 1e-9);
  DOUBLES_EQUAL(0.0, rig.robot.cell.x_um, 1e-9);
  CHECK_EQUAL(20u, c.status().z_minus_progress);
}

TEST(Insertion, WithoutRotationRunsEachRotationStepNeedsItsOwnRecurrence) {
  teach_rotation_jam(rig);
  rig.settings.rotation_runs = false;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  // X+, X- (back: Rz- instead), X-, X+ (back: Rz- instead), X+ into the play.
  CHECK_EQUAL(2u, c.status().recurrences);
  CHECK_EQUAL(2u, count_primitive(rig.robot, MotionPrimitive::kRzMinus));
  CHECK_EQUAL(5u, c.status().alignment_motions);
  DOUBLES_EQUAL(300.0, rig.robot.cell.rz_mdeg, 1e-9);
}

namespace {

// The rotation jam, but the peg does not turn: every Rz- winds the servo up and |Mz| grows by half.
// Returns whether two Rz- went out one straight after the other.
bool rotation_into_a_wound_up_jam(Rig& rig) {
  teach_rotation_jam(rig);
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  std::size_t seen = 0;
  bool twice = false;
  MotionPrimitive previous = MotionPrimitive::kNone;
  rig.robot.run(c, 0, 60000000, [&] {
    for (; seen < rig.robot.actions.size(); ++seen) {
      const Action& a = rig.robot.actions[seen];
      if (a.kind != ActionKind::kMotion) continue;
      if (a.primitive == MotionPrimitive::kRzMinus) {
        rig.robot.cell.rz_mdeg += a.amount;  // the robot's step will not turn the peg
        rig.robot.cell.k_rot_Nm_per_um *= 1.5;
        twice = twice || previous == MotionPrimitive::kRzMinus;
      }
      previous = a.primitive;
    }
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_TRUE(c.status().mode != Mode::kDone);  // it never turns: budget or torque limit
  return twice;
}

}  // namespace

TEST(Insertion, ARotationThatWoundUpMzIsNotRepeatedStraightAway) {
  CHECK_FALSE(rotation_into_a_wound_up_jam(rig));
}

TEST(Insertion, WithoutTheWindUpCheckTheRotationRunPressesOn) {
  rig.settings.rotation_block_mNm = 1000000;
  CHECK_TRUE(rotation_into_a_wound_up_jam(rig));
}

TEST(Insertion, WithoutRecurrenceAvoidanceTheRotationJamCyclesToTheMotionBudget) {
  teach_rotation_jam(rig);
  rig.settings.rotate_on_recurrence = false;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Fault::kMotionBudget), static_cast<int>(c.status().fault));
  CHECK_EQUAL(0u, c.status().recurrences);
  CHECK_EQUAL(0u, count_primitive(rig.robot, MotionPrimitive::kRzMinus));
}

TEST(Insertion, ARotationBackToARecentPoseBecomesTheTranslationAlongTheLateralForce) {
  // Off by 100 um in x only; the network answers Rz+ / Rz- alternately (trained on Mz-free
  // patterns that differ by nothing the cell shows), so the rotation returns; the lateral force
  // (fx pos) names X+, which frees the peg.
  rig.robot.cell.x_um = -100;
  rig.robot.cell.k_lat_N_per_um = 0.03;  // fx 3 N at 0.1 mm: "pos" beyond the dead band
  test::CellModel at = rig.robot.cell;
  at.z_um = -100;
  rig.network.pairs.push_back({test::percept_of(at, 0).pattern, MotionPrimitive::kRzPlus});
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.settings.end_z_minus_motions = 20;
  rig.settings.max_insertion_motions = 60;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  // The network flips its answer after every rotation: Rz+, then Rz- (back to the pose before).
  bool flip = false;
  rig.robot.run(c, 0, 60000000, [&] {
    const Action* last = nullptr;
    for (const Action& a : rig.robot.actions) last = a.kind == ActionKind::kMotion ? &a : last;
    const bool want_minus = last != nullptr && last->primitive == MotionPrimitive::kRzPlus;
    if (want_minus != flip) {
      flip = want_minus;
      rig.network.pairs[0].m = flip ? MotionPrimitive::kRzMinus : MotionPrimitive::kRzPlus;
    }
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(1u, c.status().recurrences);
  CHECK_EQUAL(1u, count_primitive(rig.robot, MotionPrimitive::kXPlus));
  DOUBLES_EQUAL(0.0, rig.robot.cell.x_um, 1e-9);
}

TEST(Insertion, AZPlusTakesBackTheDepthItLifted) {
  // Sliding down against a constant 3 N drag while the network answers Z- and Z+ in turn: every
  // Z- moves the peg 300 um and every Z+ lifts it 100 um, so the end condition (10 x 300 um) is met
  // after the 15th Z- (15 x 300 - 14 x 100 = 3100 um), not the 10th.
  rig.robot.cell.x_um = 0;
  rig.robot.cell.extra_fz_N = 3;
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.settings.insertion_step_um = 300;
  rig.settings.end_z_minus_motions = 10;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] {
    const Action* last = nullptr;
    for (const Action& a : rig.robot.actions) last = a.kind == ActionKind::kMotion ? &a : last;
    rig.network.pairs[0].m =
        last != nullptr && last->primitive == MotionPrimitive::kZMinus ? MotionPrimitive::kZPlus : MotionPrimitive::kZMinus;
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(15u, c.status().z_minus_motions);
  CHECK_EQUAL(14u, count_primitive(rig.robot, MotionPrimitive::kZPlus));
  CHECK_EQUAL(10u, c.status().z_minus_progress);
  CHECK_EQUAL(0u, c.status().recurrences);
  DOUBLES_EQUAL(500.0 - 15 * 300.0 + 14 * 100.0, rig.robot.cell.z_um, 1e-9);
}

TEST(Insertion, RecurrenceTurnsThePegNoFurtherThanItsBound) {
  teach_rotation_jam(rig);  // needs two Rz- steps of 100 mdeg to reach the play
  rig.settings.max_recovery_rotation_mdeg = 100;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  std::int32_t rz = 0, widest = 0;
  std::size_t seen = 0;
  rig.robot.run(c, 0, 60000000, [&] {
    for (; seen < rig.robot.actions.size(); ++seen) {
      const Action& a = rig.robot.actions[seen];
      if (a.kind == ActionKind::kMotion && is_rotation(a.primitive)) {
        rz += a.primitive == MotionPrimitive::kRzPlus ? a.amount : -a.amount;
        widest = rz < 0 ? (-rz > widest ? -rz : widest) : (rz > widest ? rz : widest);
      }
    }
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_EQUAL(static_cast<int>(Fault::kMotionBudget), static_cast<int>(c.status().fault));
  CHECK_EQUAL(100, widest);
  CHECK_TRUE(c.status().recurrences >= 1);
}

TEST(Insertion, AZMinusRightAfterOneThatDidNotMoveThePegIsReplaced) {
  // On the rim with a clear Mz: the network says Z- for everything; the first press is counted as
  // not moving the peg, and the next Z- becomes the rotation Mz asks for instead of pressing again.
  rig.robot.cell.rz_mdeg = 500;
  rig.robot.cell.k_rot_Nm_per_um = 0.0015;
  on_a_rim_answering_z_minus(rig);
  rig.settings.max_insertion_motions = 8;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  // 5 free Z-, 1 press, then Rz- and Z- in turn: never two presses in a row.
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZMinus), static_cast<int>(rig.robot.actions[5].primitive));
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kRzMinus), static_cast<int>(rig.robot.actions[6].primitive));
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZMinus), static_cast<int>(rig.robot.actions[7].primitive));
  CHECK_TRUE(c.status().recurrences >= 1);
}

TEST(Insertion, AChamferlessPegFlatOnTheRimIsTurnedBothWaysWithoutPressingAgain) {
  // Chamferless rules, the peg centred but 500 mdeg out of the 300 mdeg play, and no twist in the
  // wrench (k_rot = 0): only the press shows. The network says Z- for everything. After the one
  // press the parts absorbed, the rim search turns the peg (Rz- first, the wrong way here) up to
  // its 1200 mdeg span, then back until it drops in; it never presses a second time, and the
  // rotation that let go is not learned (a search step, not a correction the pattern named).
  rig.rules.chamfered_answer = false;
  rig.robot.cell.x_um = 0;
  rig.robot.cell.rz_mdeg = -500;
  rig.robot.cell.k_lat_N_per_um = 0;
  rig.robot.cell.k_rot_Nm_per_um = 0;
  rig.robot.cell.k_z_N_per_um = 0.1;  // the press: 10 N
  rig.teach(0, -100, MotionPrimitive::kZMinus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.settings.end_z_minus_motions = 20;
  rig.settings.max_insertion_motions = 100;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(12u, count_primitive(rig.robot, MotionPrimitive::kRzMinus));  // 0 -> -1200 mdeg
  CHECK_EQUAL(14u, count_primitive(rig.robot, MotionPrimitive::kRzPlus));   // -1200 -> +200
  DOUBLES_EQUAL(-300.0, rig.robot.cell.rz_mdeg, 1e-9);
  CHECK_EQUAL(21u, c.status().z_minus_motions);  // 5 free, 1 press, 15 in the hole
  CHECK_EQUAL(20u, c.status().z_minus_progress);
  CHECK_EQUAL(0u, c.status().patterns_learned);
}

namespace {

// The chamferless rim of the rim-search test, with a stiffer top face (one 100 um press: 25 N, two:
// 50 N, over the 40 N limit).
void on_a_stiff_chamferless_rim(Rig& rig) {
  rig.rules.chamfered_answer = false;
  rig.robot.cell.x_um = 0;
  rig.robot.cell.rz_mdeg = -500;
  rig.robot.cell.k_lat_N_per_um = 0;
  rig.robot.cell.k_rot_Nm_per_um = 0;
  rig.robot.cell.k_z_N_per_um = 0.25;
  rig.teach(0, -100, MotionPrimitive::kZMinus);
  rig.teach(0, 500, MotionPrimitive::kZMinus);
  rig.settings.end_z_minus_motions = 20;
  rig.settings.max_insertion_motions = 200;
}

// After the third Rz- of the rim search the contact lets go for one measurement (the simulated
// cell's peg snapping loose from the rim, acknowledged before it landed again) and comes back with
// the next motion. Call once a loop step; `at` is then the index of the motion decided on it.
struct HopOffTheRim {
  bool done = false;
  bool off = false;
  std::size_t at = 0;
  void step(Rig& rig) {
    if (off && rig.robot.actions.size() > at) {
      off = false;
      rig.robot.cell.surface_present = true;  // back on the rim before the next motion is made
    }
    if (!done && !rig.robot.pending && count_primitive(rig.robot, MotionPrimitive::kRzMinus) == 3) {
      done = off = true;
      at = rig.robot.actions.size();
      rig.robot.cell.surface_present = false;
    }
  }
};

}  // namespace

TEST(Insertion, AReleaseIntoFreeSpaceFromAPressedRimTakesThePressBackBeforeDescending) {
  // The peg lies pressed on the rim (one absorbed Z-, 25 N) while the rim search turns it, and
  // hops off it for one measurement (HopOffTheRim). That free space is a release from a press: the
  // next motion is a Z+ by the pressed depth, so the contact after it starts from the rim height.
  // A Z- there would land 200 um into the face (50 N, the force limit).
  on_a_stiff_chamferless_rim(rig);
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  HopOffTheRim hop;
  double peak_fz = 0;
  rig.robot.run(c, 0, 60000000, [&] {
    hop.step(rig);
    double f[3], m[3];
    rig.robot.cell.wrench(f, m);
    if (f[2] > peak_fz) peak_fz = f[2];
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_TRUE(hop.done);
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  const Action& after = rig.robot.actions[hop.at];
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZPlus), static_cast<int>(after.primitive));
  CHECK_EQUAL(rig.settings.insertion_step_um, after.amount);  // the one absorbed Z-
  // The hop, and the drop into the hole at the end of the search (the servo had already taken the
  // peg down by the press: it is lifted back to the rim height, inside the play).
  CHECK_EQUAL(2u, c.status().press_take_backs);
  DOUBLES_EQUAL(25.0, peak_fz, 1e-6);  // never more than one step into the face
  CHECK_EQUAL(20u, c.status().z_minus_progress);
}

TEST(Insertion, TheTakeBackIsASettingAndWithoutItTheReleaseDescendsIntoTheForceLimit) {
  on_a_stiff_chamferless_rim(rig);
  rig.settings.rim_take_back = false;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  HopOffTheRim hop;
  rig.robot.run(c, 0, 60000000, [&] {
    hop.step(rig);
    return c.status().mode != Mode::kInsertion;
  });
  CHECK_TRUE(hop.done);
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZMinus), static_cast<int>(rig.robot.actions[hop.at].primitive));
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(c.status().fault));
  CHECK_EQUAL(0u, c.status().press_take_backs);
}

TEST(Insertion, AChamferedInsertionNeverTakesBackAPress) {
  // The take-back belongs to the chamferless rim: with the chamfered rules a release from the
  // chamfer into free space descends as before.
  on_a_stiff_chamferless_rim(rig);
  rig.rules.chamfered_answer = true;
  rig.robot.cell.k_z_N_per_um = 0.05;
  rig.robot.cell.rz_mdeg = 0;
  rig.robot.cell.x_um = -300;
  rig.teach(-300, -100, MotionPrimitive::kXPlus);  // the press, then X+ steps into the play
  rig.teach(-200, -100, MotionPrimitive::kXPlus);
  rig.teach(-100, -100, MotionPrimitive::kXPlus);
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_insertion(0)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(0u, c.status().press_take_backs);
  CHECK_EQUAL(0u, count_primitive(rig.robot, MotionPrimitive::kZPlus));
}

TEST(Insertion, BadSettingsAreAContractViolation) {
  rig.settings.average_samples = 0;
  test::expect_contract_violation();
  auto c = rig.make();
  (void)c;
  FAIL("constructor accepted average_samples = 0");
}

TEST_GROUP(Acquisition) {
  Rig rig;
  KnowledgeAcquisitionSettings acq;
  void setup() override {
    rig.robot.cell.x_um = 0;
    rig.robot.cell.hole_depth_um = 2000;  // Z+ is acquired at the hole bottom
    rig.robot.cell.k_rot_Nm_per_um = 0.002;
  }
};

TEST(Acquisition, VisitsTheTwelvePrimitivesStoresTheNamedPairsAndReturns) {
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 200000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(12u, rig.sink.entries.size());
  CHECK_EQUAL(12u, c.status().acquired_pairs);
  CHECK_EQUAL(0u, c.status().acquisition_misses);
  CHECK_EQUAL(0u, c.status().acquisition_mismatches);
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    CHECK_EQUAL(k, static_cast<int>(rig.sink.entries[static_cast<std::size_t>(k)].m));
    CHECK_EQUAL(static_cast<int>(KnowledgeOrigin::kAcquired), static_cast<int>(rig.sink.entries[static_cast<std::size_t>(k)].origin));
  }
  // Back where it started, having never touched the network.
  DOUBLES_EQUAL(0.0, rig.robot.cell.x_um, 1e-9);
  DOUBLES_EQUAL(0.0, rig.robot.cell.y_um, 1e-9);
  DOUBLES_EQUAL(0.0, rig.robot.cell.rz_mdeg, 1e-9);
  DOUBLES_EQUAL(500.0, rig.robot.cell.z_um, 1e-9);
  CHECK_EQUAL(0, rig.network.learn_calls);
  CHECK_EQUAL(1, rig.rules.chamfer_calls);
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kFinished));
  CHECK_EQUAL(0u, rig.robot.count(ActionKind::kStop));
  // X+ first: offset to X- by the configured distance, descend, retreat by what was descended, return.
  const Action& first = rig.robot.actions[0];
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kXMinus), static_cast<int>(first.primitive));
  CHECK_EQUAL(acq.offset_um, first.amount);
  CHECK_EQUAL(static_cast<int>(MotionPurpose::kAcquisitionOffset), static_cast<int>(first.purpose));
  CHECK_EQUAL(static_cast<int>(MotionPurpose::kAcquisitionDescent), static_cast<int>(rig.robot.actions[1].purpose));
  CHECK_EQUAL(10u, rig.robot.count_motions(MotionPurpose::kAcquisitionOffset));  // all but Z+ and Z-
  CHECK_EQUAL(10u, rig.robot.count_motions(MotionPurpose::kAcquisitionReturn));
  CHECK_EQUAL(11u, rig.robot.count_motions(MotionPurpose::kAcquisitionRetreat));
  // Rz offsets are angles.
  for (const Action& a : rig.robot.actions) {
    if (a.kind == ActionKind::kMotion && a.purpose == MotionPurpose::kAcquisitionOffset && is_rotation(a.primitive)) {
      CHECK_EQUAL(acq.offset_mdeg, a.amount);
    }
  }
}

TEST(Acquisition, AcquiredBaseTrainsANetworkThatInserts) {
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  std::uint64_t t = rig.robot.run(c, 0, 200000000, [&] { return c.status().mode != Mode::kAcquisition; });
  PretrainReport report;
  CHECK_TRUE(ok(pretrain(rig.network, rig.sink, 2, report)));
  CHECK_EQUAL(24u, report.learned);  // seed 000: epochs = 2
  CHECK_EQUAL(24, rig.network.learn_calls);
  rig.robot.cell.x_um = -300;
  rig.robot.cell.y_um = 200;
  rig.robot.cell.hole_depth_um = 1e9;
  CHECK_TRUE(ok(c.start_insertion(t)));
  rig.robot.run(c, t, t + 60000000, [&] { return c.status().mode != Mode::kInsertion; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_TRUE(c.status().alignment_motions >= 3);
  DOUBLES_EQUAL(0.0, rig.robot.cell.x_um, 50.0);
  DOUBLES_EQUAL(0.0, rig.robot.cell.y_um, 50.0);
}

TEST(Acquisition, AbortsWithAFaultWhenContactIsNeverMade) {
  rig.robot.cell.surface_present = false;
  acq.max_descent_steps = 30;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Mode::kFault), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kNoContact), static_cast<int>(c.status().fault));
  CHECK_EQUAL(30u, rig.robot.count_motions(MotionPurpose::kAcquisitionDescent));
  CHECK_EQUAL(1u, rig.robot.count(ActionKind::kStop));
  CHECK_EQUAL(0u, rig.sink.entries.size());
}

TEST(Acquisition, ForceLimitAbortsAndIsNotResumed) {
  rig.robot.cell.k_z_N_per_um = 1.0;  // 100 N at the first 0.1 mm of contact
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  std::uint64_t t = rig.robot.run(c, 0, 60000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Mode::kErrorRecovery), static_cast<int>(c.status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(c.status().fault));
  CHECK_EQUAL(0u, rig.sink.entries.size());
  CHECK_TRUE(ok(c.reposition_done(t)));
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(c.status().mode));
}

TEST(Acquisition, GuardEndsTheDescentBeforeTheLimit) {
  rig.robot.cell.k_z_N_per_um = 0.2;  // 20 N after one step into contact: over the 15 N guard
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 200000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(12u, rig.sink.entries.size());
}

TEST(Acquisition, IsBoundedInTime) {
  acq.timeout_us = 100000;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 10000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Fault::kAcquisitionTimeout), static_cast<int>(c.status().fault));
}

TEST(Acquisition, RulesThatNameNothingAreCountedAsMisses) {
  rig.rules.silent = true;
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 200000000, [&] { return c.status().mode != Mode::kAcquisition; });
  CHECK_EQUAL(static_cast<int>(Mode::kDone), static_cast<int>(c.status().mode));
  CHECK_EQUAL(12u, c.status().acquisition_misses);
  CHECK_EQUAL(0u, rig.sink.entries.size());
}

TEST(Acquisition, RecordsOnlyOnceTheContactPressesWithTheRecordForce) {
  auto c = rig.make();
  CHECK_TRUE(ok(c.start_acquisition(0, acq)));
  rig.robot.run(c, 0, 200000000, [&] { return c.status().mode != Mode::kAcquisition; });
  // X+ pair: at 0.02 N/um the settled merit first reaches 8 N 0.4 mm into the contact.
  test::CellModel at = rig.robot.cell;
  at.x_um = -acq.offset_um;
  at.z_um = -400;
  const NormalisedWrench expected = test::percept_of(at, 0).pattern;
  for (int i = 0; i < 6; ++i) CHECK_EQUAL(expected.v[i], rig.sink.entries[0].p.v[i]);
  // Retreat: by the whole descent, 500 um of free space plus 400 um of pressing.
  for (const Action& a : rig.robot.actions) {
    if (a.kind == ActionKind::kMotion && a.purpose == MotionPurpose::kAcquisitionRetreat) {
      CHECK_EQUAL(900, a.amount);
      break;
    }
  }
}

TEST(Acquisition, InvalidSettingsAreRefused) {
  auto c = rig.make();
  acq.guard_merit_milli = acq.record_merit_milli - 1;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(c.start_acquisition(0, acq)));
  acq = KnowledgeAcquisitionSettings{};
  acq.offset_um = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(c.start_acquisition(0, acq)));
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(c.status().mode));
}
