// tests/ports/linux_capture/bus_test.cpp — the cell's other nodes (BusTraffic): which file
// decodes an id, what is counted and decoded, and how it sits behind the session analysis.
#include <cmath>
#include <string>

#include "capture/bus_traffic.hpp"
#include "capture/dbc.hpp"
#include "capture/session_analysis.hpp"

#include <CppUTest/TestHarness.h>

using namespace ftskill::capture;

namespace {
const char* const kProtocol =
    "BO_ 129 FT_FAULT: 8 FTSKILL\n SG_ FaultCode : 0|8@1+ (1,0) [0|255] \"\" ROBOT\n"
    "BO_ 417 ROBOT_HEARTBEAT: 2 ROBOT\n SG_ Counter : 0|8@1+ (1,0) [0|255] \"\" FTSKILL\n";
const char* const kRobot =
    "BO_ 130 ROBOT_IO: 8 PLC\n SG_ Word : 0|16@1+ (1,0) [0|0] \"\" X\n"              // 0x082: ours for node 2
    "BO_ 1536 DRIVE_STATUS: 4 DRV\n SG_ Speed : 7|16@0- (0.5,0) [0|0] \"rpm\" X\n"
    " SG_ Mode : 16|8@1+ (1,0) [0|0] \"\" X\n"
    "VAL_ 1536 Mode 3 \"run\" ;\n";
const char* const kGripper =
    "BO_ 1536 GRIPPER_OLD: 8 GRP\n SG_ X : 0|8@1+ (1,0) [0|0] \"\" X\n"              // 0x600 again
    "BO_ 2566852736 GRIPPER_STATE: 8 GRP\n SG_ Page M : 0|8@1+ (1,0) [0|0] \"\" X\n"
    " SG_ Force m1 : 8|16@1- (0.1,0) [0|0] \"N\" X\n SG_ Jaw m2 : 8|16@1+ (0.01,0) [0|0] \"mm\" X\n";

struct Bus {
  Dbc protocol = parse_dbc(kProtocol, "ftskill.dbc");
  Dbc robot = parse_dbc(kRobot, "robot.dbc");
  Dbc gripper = parse_dbc(kGripper, "gripper.dbc");
  BusTraffic bus;
  explicit Bus(int node) : bus(protocol, node) {
    bus.add_dbc(robot);
    bus.add_dbc(gripper);
  }
};

CaptureFrame frame(std::uint32_t id, bool ext, std::initializer_list<std::uint8_t> data, std::int64_t t = 0) {
  CaptureFrame f;
  f.id = id;
  f.extended = ext;
  f.time_ns = t;
  for (auto b : data) f.data[f.len++] = b;
  return f;
}
}  // namespace

TEST_GROUP(BusTraffic){};

TEST(BusTraffic, TheFirstFileGivenWinsAnIdAndTheClashIsListed) {
  Bus b(1);
  CHECK_EQUAL(3u, b.bus.messages().messages.size());  // ROBOT_IO, DRIVE_STATUS, GRIPPER_STATE
  CHECK_EQUAL(1u, b.bus.clashes().size());
  const BusClash& c = b.bus.clashes()[0];
  CHECK_EQUAL(0x600u, c.id);
  STRCMP_EQUAL("GRIPPER_OLD", c.dropped_message.c_str());
  STRCMP_EQUAL("gripper.dbc", c.dropped_file.c_str());
  STRCMP_EQUAL("DRIVE_STATUS", c.kept_message.c_str());
  STRCMP_EQUAL("robot.dbc", c.kept_file.c_str());
  CHECK_EQUAL(1u, b.bus.file_of(static_cast<std::size_t>(b.bus.messages().index_of(0x18FF1080u, true))));
}

TEST(BusTraffic, TheProtocolsIdsAtTheNodeWinOverTheBusFiles) {
  Bus b(2);  // FT_FAULT is 0x082 on node 2: ROBOT_IO of robot.dbc clashes with it
  CHECK_EQUAL(2u, b.bus.clashes().size());
  STRCMP_EQUAL("FT_FAULT", b.bus.clashes()[0].kept_message.c_str());
  STRCMP_EQUAL("ftskill.dbc", b.bus.clashes()[0].kept_file.c_str());
  CHECK(b.bus.messages().find(0x82, false) == nullptr);
}

TEST(BusTraffic, CountsAndDecodesFramesOfItsMessages) {
  Bus b(1);
  CHECK(b.bus.on_foreign_frame(frame(0x600, false, {0xFF, 0x38, 3, 0}, 1000)));  // Speed -100 rpm, Mode run
  CHECK(b.bus.on_foreign_frame(frame(0x600, false, {0, 20, 1, 0}, 2000)));
  CHECK(b.bus.on_foreign_frame(frame(0x600, false, {0, 20, 1}, 3000)));  // 3 bytes: a DLC error
  CaptureFrame rtr = frame(0x600, false, {});
  rtr.kind = FrameKind::kRemote;
  CHECK(b.bus.on_foreign_frame(rtr));
  CHECK_FALSE(b.bus.on_foreign_frame(frame(0x601, false, {1})));
  const int i = b.bus.messages().index_of(0x600, false);
  const BusMessageTally& t = b.bus.tallies()[static_cast<std::size_t>(i)];
  CHECK_EQUAL(4u, t.frames);
  CHECK_EQUAL(1u, t.wrong_length);
  CHECK_EQUAL(1u, t.remote);
  CHECK_EQUAL(2u, t.signals[0].count);
  DOUBLES_EQUAL(-100.0, t.signals[0].min, 1e-12);
  DOUBLES_EQUAL(10.0, t.signals[0].max, 1e-12);
  DOUBLES_EQUAL(10.0, t.signals[0].last, 1e-12);
  CHECK_EQUAL(1, t.signals[1].last_raw);
  CHECK_EQUAL(4u, b.bus.frames());
}

TEST(BusTraffic, DecodesOnlyTheSignalsAMultiplexedFrameCarries) {
  Bus b(1);
  CHECK(b.bus.on_foreign_frame(frame(0x18FF1080u, true, {1, 0xF6, 0xFF, 0, 0, 0, 0, 0})));  // Force -1.0 N
  CHECK(b.bus.on_foreign_frame(frame(0x18FF1080u, true, {7, 0, 0, 0, 0, 0, 0, 0})));        // a page with no signal
  const int i = b.bus.messages().index_of(0x18FF1080u, true);
  const BusMessageTally& t = b.bus.tallies()[static_cast<std::size_t>(i)];
  CHECK_EQUAL(2u, t.signals[0].count);
  CHECK_EQUAL(1u, t.signals[1].count);
  DOUBLES_EQUAL(-1.0, t.signals[1].last, 1e-12);
  CHECK_EQUAL(0u, t.signals[2].count);
}

TEST(BusTraffic, FramesItKnowsAreNotUnknownToTheAnalysis) {
  Bus b(1);
  AnalysisOptions o;
  SessionAnalysis with(b.protocol, o, nullptr, &b.bus), without(b.protocol, o);
  for (SessionAnalysis* a : {&with, &without}) {
    a->add(frame(0x600, false, {0, 1, 2, 3}));
    a->add(frame(0x555, false, {1}));
    a->add(frame(0x1A1, false, {1, 2}));
    a->finish();
  }
  CHECK_EQUAL(1u, with.result().unknown_frames);
  CHECK_EQUAL(1u, with.result().unknown_ids.count(0x555));
  CHECK_EQUAL(2u, without.result().unknown_frames);
  CHECK_EQUAL(3u, with.result().frames);
  CHECK_EQUAL(1u, with.result().by_message[1].frames);  // ours as before
}
