// The simulated robot controller speaks the robot side of docs/can-protocol.md: heartbeat, tool
// orientation, motion execution with acknowledgement, retries, refusals, stop; deterministic.
#include <cmath>
#include <vector>

#include "can_sim/can_sim.hpp"
#include "host/host_clock.hpp"
#include "proto/e2e.hpp"
#include "proto/messages.hpp"
#include "sim/robot_controller.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::sim;

namespace {

struct Rig {
  host::SimulatedClock clock;
  can_sim::SimCanNetwork net{clock};
  Cell cell{SceneParams{}};
  SimRobotController robot{cell, net.endpoint(1), clock};
  CanBus& board = net.endpoint(0);
  proto::E2eCounter motion_counter;
  std::vector<CanRxFrame> seen;

  Rig() { cell.reset({0, 0, 0}); }

  void run_for_us(std::uint64_t us) {
    const std::uint64_t end = clock.now_us() + us;
    while (clock.now_us() < end) {
      clock.advance_by_us(500);
      robot.advance();
      CanRxFrame rx;
      while (board.receive(rx)) seen.push_back(rx);
    }
  }
  void send_motion(MotionPrimitive p, std::uint16_t step, std::uint16_t seq) {
    proto::FtMotion m{};
    m.counter = motion_counter.next();
    m.primitive = p;
    m.phase = proto::MotionPhase::kAlignment;
    m.step = step;
    m.sequence = seq;
    CanFrame f;
    CHECK(ok(proto::encode(m, 1, f)));
    CHECK(board.send(f) == CanSendResult::kSent);
  }
  int acks(std::uint16_t seq, proto::AckResult result) const {
    int n = 0;
    for (const auto& rx : seen) {
      proto::RobotMotionAck a{};
      if (proto::decode(rx.frame, 1, a) == proto::DecodeResult::kOk && a.sequence == seq && a.result == result) ++n;
    }
    return n;
  }
  template <typename M>
  int count() const {
    int n = 0;
    for (const auto& rx : seen) {
      M m{};
      if (proto::decode(rx.frame, 1, m) == proto::DecodeResult::kOk) ++n;
    }
    return n;
  }
};

}  // namespace

TEST_GROUP(SimRobotController) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(SimRobotController, SendsHeartbeatAndToolOrientationPeriodically) {
  Rig r;
  r.run_for_us(1000000);
  CHECK_EQUAL(20, r.count<proto::RobotHeartbeat>());  // 50 ms
  CHECK_EQUAL(10, r.count<proto::RobotToolOrientation>());  // 100 ms
  proto::RobotToolOrientation o{};
  for (const auto& rx : r.seen) {
    if (proto::decode(rx.frame, 1, o) == proto::DecodeResult::kOk) break;
  }
  CHECK_EQUAL(0, o.gx);
  CHECK_EQUAL(0, o.gy);
  CHECK_EQUAL(-16384, o.gz);  // upright tool: gravity along -z of the tool
}

TEST(SimRobotController, ExecutesAMotionAsOneIncrementalMoveAndAcknowledgesIt) {
  Rig r;
  r.send_motion(MotionPrimitive::kXPlusYMinus, 100, 7);
  r.run_for_us(200000);
  CHECK_EQUAL(1, r.acks(7, proto::AckResult::kDone));
  DOUBLES_EQUAL(100e-6, r.cell.pose().x_m, 1e-6);
  DOUBLES_EQUAL(-100e-6, r.cell.pose().y_m, 1e-6);
  CHECK_EQUAL(1u, r.robot.counters().motions_executed);
  CHECK_EQUAL(1u, r.robot.counters().per_primitive[static_cast<int>(MotionPrimitive::kXPlusYMinus)]);
}

TEST(SimRobotController, RotationStepIsInMillidegrees) {
  Rig r;
  r.send_motion(MotionPrimitive::kRzMinus, 250, 1);
  r.run_for_us(200000);
  CHECK_EQUAL(1, r.acks(1, proto::AckResult::kDone));
  DOUBLES_EQUAL(-0.25 * 3.14159265358979 / 180.0, r.cell.pose().rz_rad, 2e-5);
}

TEST(SimRobotController, RetryOfTheLastSequenceIsReacknowledgedWithoutMovingAgain) {
  Rig r;
  r.send_motion(MotionPrimitive::kZMinus, 300, 3);
  r.run_for_us(200000);
  const double z = r.cell.pose().z_m;
  r.send_motion(MotionPrimitive::kZMinus, 300, 3);
  r.run_for_us(100000);
  CHECK_EQUAL(2, r.acks(3, proto::AckResult::kDone));
  DOUBLES_EQUAL(z, r.cell.pose().z_m, 1e-9);
  CHECK_EQUAL(1u, r.robot.counters().retries_reacknowledged);
}

TEST(SimRobotController, RefusesAFrameWithABadCrcAndCountsIt) {
  Rig r;
  proto::FtMotion m{};
  m.counter = 0;
  m.primitive = MotionPrimitive::kXPlus;
  m.step = 100;
  m.sequence = 1;
  CanFrame f;
  CHECK(ok(proto::encode(m, 1, f)));
  f.data[0] ^= 0x5A;
  CHECK(r.board.send(f) == CanSendResult::kSent);
  r.run_for_us(100000);
  CHECK_EQUAL(1u, r.robot.counters().frames_refused);
  CHECK_EQUAL(0u, r.robot.counters().motions_executed);
  DOUBLES_EQUAL(0.0, r.cell.pose().x_m, 1e-9);
}

TEST(SimRobotController, StopsExecutingAfterFtStopUntilItsNextCommand) {
  Rig r;
  proto::FtStop s{};
  s.counter = 0;
  s.reason = proto::StopReason::kInsertionComplete;
  s.fault_code = proto::FaultCode::kNone;
  s.last_sequence = 0;
  CanFrame f;
  CHECK(ok(proto::encode(s, 1, f)));
  CHECK(r.board.send(f) == CanSendResult::kSent);
  r.run_for_us(10000);
  CHECK(r.robot.has_stop());
  CHECK(r.robot.last_stop().reason == proto::StopReason::kInsertionComplete);
  r.send_motion(MotionPrimitive::kXPlus, 100, 1);
  r.run_for_us(100000);
  CHECK_EQUAL(0u, r.robot.counters().motions_executed);
  CHECK(r.robot.command(proto::RobotCommandCode::kInsert, 1, 0));
  r.send_motion(MotionPrimitive::kXPlus, 100, 2);
  r.run_for_us(200000);
  CHECK_EQUAL(1u, r.robot.counters().motions_executed);
}

TEST(SimRobotController, SameScriptGivesIdenticalFrames) {
  auto run = [] {
    Rig r;
    r.cell.reset({0.7, 0.8, 0.8});
    for (std::uint16_t i = 1; i <= 20; ++i) {
      r.send_motion(MotionPrimitive::kZMinus, 300, i);
      r.run_for_us(60000);
    }
    std::vector<std::uint8_t> bytes;
    for (const auto& rx : r.seen) {
      bytes.push_back(static_cast<std::uint8_t>(rx.timestamp_us));
      bytes.push_back(static_cast<std::uint8_t>(rx.frame.id));
      for (int k = 0; k < rx.frame.dlc; ++k) bytes.push_back(rx.frame.data[k]);
    }
    return bytes;
  };
  const auto a = run(), b = run();
  CHECK(a.size() > 100);
  CHECK(a == b);
}
