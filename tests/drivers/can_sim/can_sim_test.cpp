#include "can_sim/can_sim.hpp"
#include "doubles/fake_clock.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::can_sim;

namespace {
CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.dlc = 1;
  f.data[0] = b0;
  return f;
}
}  // namespace

TEST_GROUP(CanSim) {
  test::FakeClock clock{100};
};

TEST(CanSim, FrameReachesEveryOtherEndpointInSendOrderStampedWithTheClock) {
  SimCanNetwork net(clock);
  SimCanEndpoint& a = net.endpoint(0);
  SimCanEndpoint& b = net.endpoint(1);
  SimCanEndpoint& c = net.endpoint(2);
  CHECK_TRUE(a.send(frame(0x10, 1)) == CanSendResult::kSent);
  clock.advance_us(50);
  CHECK_TRUE(b.send(frame(0x20, 2)) == CanSendResult::kSent);
  CanRxFrame rx;
  CHECK_TRUE(c.receive(rx));
  CHECK_EQUAL(0x10u, rx.frame.id);
  CHECK_EQUAL(100u, rx.timestamp_us);
  CHECK_TRUE(c.receive(rx));
  CHECK_EQUAL(0x20u, rx.frame.id);
  CHECK_EQUAL(150u, rx.timestamp_us);
  CHECK_TRUE(b.receive(rx));
  CHECK_EQUAL(0x10u, rx.frame.id);
  CHECK_FALSE(b.receive(rx));  // never its own frame
  CHECK_TRUE(a.receive(rx));
  CHECK_EQUAL(0x20u, rx.frame.id);
  CHECK_EQUAL(2u, net.frames_carried());
}

TEST(CanSim, FullReceiveQueueCountsOverrunsAndKeepsOldFrames) {
  SimCanNetwork net(clock);
  SimCanEndpoint& a = net.endpoint(0);
  SimCanEndpoint& b = net.endpoint(1);
  for (int i = 0; i < 70; ++i) CHECK_TRUE(a.send(frame(0x10, static_cast<std::uint8_t>(i))) == CanSendResult::kSent);
  CHECK_EQUAL(6u, b.counters().rx_overruns);
  CanRxFrame rx;
  CHECK_TRUE(b.receive(rx));
  CHECK_EQUAL(0, rx.frame.data[0]);
}

TEST(CanSim, BusOffEndpointRefusesToSendAndHearsNothing) {
  SimCanNetwork net(clock);
  SimCanEndpoint& a = net.endpoint(0);
  SimCanEndpoint& b = net.endpoint(1);
  a.set_bus_off(true);
  CHECK_TRUE(a.bus_off());
  CHECK_TRUE(a.send(frame(0x10, 1)) == CanSendResult::kBusOff);
  CHECK_TRUE(b.send(frame(0x11, 1)) == CanSendResult::kSent);
  CHECK_EQUAL(0u, a.pending());
  CHECK_EQUAL(1u, a.counters().bus_off_events);
  a.set_bus_off(false);
  CHECK_TRUE(a.send(frame(0x10, 1)) == CanSendResult::kSent);
}

TEST(CanSim, BlockedTransmitIsQueueFullAndInvalidFrameAnError) {
  SimCanNetwork net(clock);
  SimCanEndpoint& a = net.endpoint(0);
  a.set_tx_blocked(true);
  CHECK_TRUE(a.send(frame(0x10, 1)) == CanSendResult::kQueueFull);
  a.set_tx_blocked(false);
  CanFrame bad = frame(0x900, 1);
  CHECK_TRUE(a.send(bad) == CanSendResult::kError);
  CHECK_EQUAL(2u, a.counters().tx_dropped);
}
