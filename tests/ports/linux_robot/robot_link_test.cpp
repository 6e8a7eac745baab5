#include "can_sim/can_sim.hpp"
#include "doubles/can_bus_spy.hpp"
#include "doubles/fake_clock.hpp"
#include "proto/board_link.hpp"
#include "robot/robot_link.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::proto;

TEST_GROUP(RobotLink){};

TEST(RobotLink, BoardAndRobotRunAMotionRoundTripOverTheSimulatedBus) {
  test::FakeClock clock;
  can_sim::SimCanNetwork net(clock);
  BoardLinkConfig bc;
  BoardLink board(net.endpoint(0), bc);
  RobotLink robot(net.endpoint(1), RobotLinkConfig{});
  robot.poll(0);
  CHECK_TRUE(ok(robot.send_command(RobotCommandCode::kInsert, 0, 0)));
  board.poll(0);
  const Result<std::uint16_t> seq = board.queue_motion(MotionPrimitive::kRzPlus, MotionPhase::kAlignment, 100);
  CHECK_TRUE(seq.ok());
  board.poll(0);
  robot.poll(1000);
  RobotEvent e;
  bool motion = false;
  while (robot.next_event(e)) {
    if (e.kind == RobotEventKind::kMotion) {
      motion = true;
      CHECK_FALSE(e.repeated);
      CHECK_TRUE(e.message.motion.primitive == MotionPrimitive::kRzPlus);
      CHECK_TRUE(ok(robot.send_ack(e.message.motion.sequence, AckResult::kDone)));
    }
  }
  CHECK_TRUE(motion);
  board.poll(2000);
  LinkEvent le;
  bool acked = false;
  while (board.next_event(le)) acked = acked || le.kind == LinkEventKind::kMotionAcked;
  CHECK_TRUE(acked);
  CHECK_EQUAL(0u, robot.counters().rx_rejected + robot.counters().rx_counter_errors);
}

TEST(RobotLink, RetransmittedMotionIsDeliveredAsRepeatedAndCorruptOnesAreRefused) {
  test::CanBusSpy bus;
  RobotLink robot(bus, RobotLinkConfig{});
  CanFrame f;
  CHECK_TRUE(ok(encode(FtMotion{0, MotionPrimitive::kXPlus, MotionPhase::kAlignment, 100, 5}, 1, f)));
  bus.inject(f, 0);
  CHECK_TRUE(ok(encode(FtMotion{1, MotionPrimitive::kXPlus, MotionPhase::kAlignment, 100, 5}, 1, f)));
  bus.inject(f, 0);
  bus.inject(f, 0);  // same counter again: refused
  f.data[3] ^= 1;
  bus.inject(f, 0);  // CRC broken: refused
  robot.poll(0);
  RobotEvent e;
  CHECK_TRUE(robot.next_event(e) && !e.repeated);
  CHECK_TRUE(robot.next_event(e) && e.repeated);
  CHECK_FALSE(robot.next_event(e));
  CHECK_EQUAL(1u, robot.counters().rx_counter_errors);
  CHECK_EQUAL(1u, robot.counters().rx_rejected);
}
