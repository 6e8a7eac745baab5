#include <string>

#include "can_sim/can_sim.hpp"
#include "doubles/can_bus_spy.hpp"
#include "doubles/fake_clock.hpp"
#include "fake_serial_port.hpp"
#include "slcan/slcan.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::slcan;

namespace {

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool ext = false) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  for (std::uint8_t b : bytes) f.data[f.dlc++] = b;
  return f;
}

std::string format(const CanFrame& f, std::int32_t ts = -1) {
  char buf[kMaxLine + 1];
  const std::size_t n = format_frame(f, buf, sizeof buf, ts);
  return std::string(buf, n);
}

ParseResult parse(const std::string& line, CanFrame& f, std::int32_t* ts = nullptr) {
  return parse_frame(line.data(), line.size(), f, ts);
}

}  // namespace

TEST_GROUP(SlcanCodec){};

TEST(SlcanCodec, FormatsStandardExtendedAndRemoteFramesAsLawicelSays) {
  STRCMP_EQUAL("t1012C301\r", format(frame(0x101, {0xC3, 0x01})).c_str());
  STRCMP_EQUAL("T1FFFFFFF0\r", format(frame(0x1FFFFFFF, {}, true)).c_str());
  CanFrame r = frame(0x7FF, {});
  r.remote = true;
  r.dlc = 8;
  STRCMP_EQUAL("r7FF8\r", format(r).c_str());
  STRCMP_EQUAL("t0001111234\r", format(frame(0x000, {0x11}), 0x1234 % 60000).c_str());
}

TEST(SlcanCodec, RefusesToFormatInvalidFramesOrIntoSmallBuffers) {
  CanFrame bad = frame(0x800, {});
  char buf[kMaxLine + 1];
  CHECK_EQUAL(0u, format_frame(bad, buf, sizeof buf));
  CHECK_EQUAL(0u, format_frame(frame(0x1, {1, 2}), buf, 5));
}

TEST(SlcanCodec, ParsesWhatItFormatsForEveryLength) {
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    CanFrame f;
    f.id = 0x123u + dlc;
    f.dlc = dlc;
    for (int i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
    for (bool ext : {false, true}) {
      f.extended = ext;
      std::string line = format(f);
      line.pop_back();
      CanFrame back;
      CHECK_TRUE(parse(line, back) == ParseResult::kOk);
      CHECK_TRUE(back == f);
    }
  }
}

TEST(SlcanCodec, AcceptsLowerCaseHexAndATimestamp) {
  CanFrame f;
  std::int32_t ts = 0;
  CHECK_TRUE(parse("t1a12beefEA5F", f, &ts) == ParseResult::kOk);
  CHECK_EQUAL(0x1A1u, f.id);
  CHECK_EQUAL(0xBE, f.data[0]);
  CHECK_EQUAL(0xEA5F, ts);
  CHECK_TRUE(parse("t1a12beef", f, &ts) == ParseResult::kOk);
  CHECK_EQUAL(-1, ts);
}

TEST(SlcanCodec, NamesWhatIsWrongWithABadLine) {
  CanFrame f;
  CHECK_TRUE(parse("x123", f) == ParseResult::kNotAFrame);
  CHECK_TRUE(parse("", f) == ParseResult::kNotAFrame);
  CHECK_TRUE(parse("t12", f) == ParseResult::kBadLength);
  CHECK_TRUE(parse("t1232AB", f) == ParseResult::kBadLength);
  CHECK_TRUE(parse("t1232ABCDE", f) == ParseResult::kBadLength);
  CHECK_TRUE(parse("t12G1AB", f) == ParseResult::kBadHex);
  CHECK_TRUE(parse("t8001AB", f) == ParseResult::kBadId);
  CHECK_TRUE(parse("T200000000", f) == ParseResult::kBadId);
  CHECK_TRUE(parse("t1239", f) == ParseResult::kBadDlc);
  CHECK_TRUE(parse("t1231ZZ", f) == ParseResult::kBadHex);
}

TEST(SlcanCodec, AssemblerSplitsLinesReportsBelAndDropsOverlongLines) {
  SlcanLineAssembler a;
  const std::string stream = std::string("z\r\a") + std::string(40, 'x') + "\rV1013\r";
  std::string lines;
  int errors = 0;
  for (char c : stream) {
    if (a.feed(c)) {
      if (a.error_reply()) {
        ++errors;
      } else {
        lines += std::string(a.line(), a.length()) + "|";
      }
    }
  }
  STRCMP_EQUAL("z|V1013|", lines.c_str());
  CHECK_EQUAL(1, errors);
  CHECK_EQUAL(1u, a.overlong_lines());
}

TEST(SlcanCodec, BitrateCodesFollowLawicel) {
  CHECK_EQUAL(6, bitrate_code(500000));
  CHECK_EQUAL(8, bitrate_code(1000000));
  CHECK_EQUAL(-1, bitrate_code(333333));
}

TEST_GROUP(SlcanBus) {
  test::FakeSerialPort port;
  test::FakeClock clock{5000};
};

TEST(SlcanBus, OpenSendsCloseBitrateOpen) {
  SlcanBus bus(port, clock);
  CHECK_TRUE(bus.open(1000000) == Status::kOk);
  STRCMP_EQUAL("C\rS8\rO\r", port.written.c_str());
  CHECK_TRUE(bus.open(123) == Status::kInvalidArgument);
}

TEST(SlcanBus, SendBeforeOpenIsAnError) {
  SlcanBus bus(port, clock);
  CHECK_TRUE(bus.send(frame(0x101, {1})) == CanSendResult::kError);
  CHECK_EQUAL(1u, bus.counters().tx_dropped);
}

TEST(SlcanBus, SendWritesTheLineEvenThroughPartialWrites) {
  SlcanBus bus(port, clock);
  port.write_limit = 3;
  CHECK_TRUE(bus.open(500000) == Status::kOk);
  port.written.clear();
  CHECK_TRUE(bus.send(frame(0x101, {0xC3, 0x01})) == CanSendResult::kSent);
  for (int i = 0; i < 10; ++i) bus.service();
  STRCMP_EQUAL("t1012C301\r", port.written.c_str());
}

TEST(SlcanBus, FullTransmitRingIsQueueFullNotAPartialLine) {
  SlcanBus bus(port, clock);
  CHECK_TRUE(bus.open(500000) == Status::kOk);
  port.write_limit = 0;
  int sent = 0;
  for (int i = 0; i < 100; ++i) sent += bus.send(frame(0x101, {1, 2, 3, 4, 5, 6, 7, 8})) == CanSendResult::kSent ? 1 : 0;
  CHECK_EQUAL(static_cast<int>(SerialTx::kCapacity / 22), sent);  // 22 bytes a line
  port.write_limit = static_cast<std::size_t>(-1);
  bus.service();
  CHECK_EQUAL(static_cast<std::size_t>(sent) * 22 + 7, port.written.size());
}

TEST(SlcanBus, ReceivesFramesCountsAcksErrorsAndMalformedLines) {
  SlcanBus bus(port, clock);
  CHECK_TRUE(bus.open(500000) == Status::kOk);
  port.incoming = "\r\r\rz\rt1A1201FF\r\at1A12\rZ\rF84\rV1013\r";
  CanRxFrame rx;
  CHECK_TRUE(bus.receive(rx));
  CHECK_EQUAL(0x1A1u, rx.frame.id);
  CHECK_EQUAL(0xFF, rx.frame.data[1]);
  CHECK_EQUAL(5000u, rx.timestamp_us);
  CHECK_FALSE(bus.receive(rx));
  CHECK_EQUAL(3u, bus.slcan_counters().ok_replies);
  CHECK_EQUAL(2u, bus.slcan_counters().tx_acks);
  CHECK_EQUAL(1u, bus.slcan_counters().error_replies);
  CHECK_EQUAL(1u, bus.counters().rx_malformed);
  CHECK_EQUAL(0x84u, bus.slcan_counters().status_flags);
  CHECK_EQUAL(1u, bus.counters().bus_errors);
  CHECK_EQUAL(1u, bus.slcan_counters().other_lines);
}

TEST(SlcanBus, ReceiveQueueOverrunIsCounted) {
  SlcanBus bus(port, clock);
  for (int i = 0; i < 40; ++i) port.incoming += "t1010\r";
  bus.service();
  bus.service();
  CHECK_EQUAL(8u, bus.counters().rx_overruns);
}

TEST_GROUP(SlcanAdapter) {
  test::FakeSerialPort port;
  test::FakeClock clock{0};
  test::CanBusSpy spy;
};

TEST(SlcanAdapter, AnswersTheLawicelCommandSet) {
  SlcanAdapter adapter(port, spy);
  port.incoming = "S6\rO\rS8\rV\rN\rF\rZ1\rC\rQ\r";
  adapter.poll();
  STRCMP_EQUAL("\r\r\aV1013\rNFT01\rF00\r\r\r\a", port.written.c_str());
  CHECK_EQUAL(500000u, adapter.bitrate());
  CHECK_EQUAL(2u, adapter.refused_commands());
  CHECK_FALSE(adapter.is_open());
}

TEST(SlcanAdapter, TransmitsOnlyWhenOpenAndAcknowledgesWithZ) {
  SlcanAdapter adapter(port, spy);
  port.incoming = "t1012C301\rO\rt1012C301\rT000001230\rt10\r";
  adapter.poll();
  STRCMP_EQUAL("\a\rz\rZ\r\a", port.written.c_str());
  CHECK_EQUAL(2u, spy.sent.size());
  CHECK_TRUE(spy.sent[0] == frame(0x101, {0xC3, 0x01}));
  CHECK_TRUE(spy.sent[1].extended);
}

TEST(SlcanAdapter, BusRefusalIsABelAndSetsTheStatusFlag) {
  SlcanAdapter adapter(port, spy);
  spy.next_send_result = CanSendResult::kQueueFull;
  port.incoming = "O\rt1010\rF\r";
  adapter.poll();
  STRCMP_EQUAL("\r\aF02\r", port.written.c_str());
}

TEST(SlcanAdapter, ForwardsBusFramesWithTimestampsWhenAsked) {
  SlcanAdapter adapter(port, spy);
  port.incoming = "O\rZ1\r";
  adapter.poll();
  port.written.clear();
  spy.inject(frame(0x281, {1, 2}), 61234000);  // 61234 ms -> 1234 after the 60000 wrap
  adapter.poll();
  STRCMP_EQUAL("t2812010204D2\r", port.written.c_str());
  CHECK_EQUAL(1u, adapter.frames_to_serial());
}

TEST(SlcanAdapter, HostEndAndAdapterEndTalkOverANullModem) {
  test::SerialPair cable;
  can_sim::SimCanNetwork net(clock);
  SlcanAdapter adapter(cable.b, net.endpoint(0));
  SlcanBus host(cable.a, clock);
  can_sim::SimCanEndpoint& robot = net.endpoint(1);
  CHECK_TRUE(host.open(500000) == Status::kOk);
  adapter.poll();
  CHECK_TRUE(adapter.is_open());
  CHECK_TRUE(host.send(frame(0x101, {9, 8, 7})) == CanSendResult::kSent);
  adapter.poll();
  CanRxFrame rx;
  CHECK_TRUE(robot.receive(rx));
  CHECK_TRUE(rx.frame == frame(0x101, {9, 8, 7}));
  CHECK_TRUE(robot.send(frame(0x1A1, {1, 0})) == CanSendResult::kSent);
  adapter.poll();
  CHECK_TRUE(host.receive(rx));
  CHECK_TRUE(rx.frame == frame(0x1A1, {1, 0}));
  CHECK_EQUAL(1u, host.slcan_counters().tx_acks);
}
