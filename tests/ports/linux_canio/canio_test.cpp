#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include "canio/canio.hpp"
#include "canio/capture.hpp"
#include "canio/demo.hpp"
#include "canio/message_fields.hpp"
#include "canio/serial.hpp"
#include "capture/candump_reader.hpp"
#include "doubles/fake_clock.hpp"
#include "firmware/proto/dbc_reader.hpp"
#include "host/exit_code.hpp"
#include "slcan/slcan.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::canio;

namespace {

std::string temp_path(const char* suffix) {
  return "/tmp/ftskill_canio_test_" + std::to_string(::getpid()) + suffix;
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.dlc++] = b;
  return f;
}
int usage_error(const std::string& text, std::string& message) {
  try {
    (void)parse_can_spec(text);
  } catch (const host::CommandError& e) {
    message = e.what();
    return e.code();
  }
  return 0;
}

}  // namespace

TEST_GROUP(Canio){};

TEST(Canio, CandumpLineHasTheExactCanUtilsFormat) {
  char line[64];
  format_candump_line(frame(0x101, {0xC3, 0x01, 0xAB}), 1700000000123456ull, "can0", line);
  STRCMP_EQUAL("(1700000000.123456) can0 101#C301AB", line);
  format_candump_line(frame(0x7, {}), 5, "sim0", line);
  STRCMP_EQUAL("(0.000005) sim0 007#", line);
  CanFrame ext = frame(0x1ABCDEF, {0});
  ext.extended = true;
  format_candump_line(ext, 0, "can0", line);
  STRCMP_EQUAL("(0.000000) can0 01ABCDEF#00", line);
  CanFrame rtr = frame(0x123, {});
  rtr.remote = true;
  rtr.dlc = 8;
  format_candump_line(rtr, 0, "can0", line);
  STRCMP_EQUAL("(0.000000) can0 123#R8", line);
}

// The writer's lines read back through the one candump parser (the capture library's).
TEST(Canio, CandumpLinesReadBackThroughTheCaptureReader) {
  char line[96];
  const CanFrame sent = frame(0x101, {0xC3, 0x01, 0xAB});
  const std::size_t n = format_candump_line(sent, 1700000000123456ull, "can0", line);
  capture::CaptureFrame cf;
  std::string_view iface;
  capture::CandumpLineError error;
  CHECK_TRUE(capture::parse_candump_line(line, line + n, cf, iface, error) == capture::CandumpLineResult::kFrame);
  CHECK_EQUAL(1700000000123456000ll, cf.time_ns);
  STRCMP_EQUAL("can0", std::string(iface).c_str());
  CanFrame back;
  CHECK_TRUE(capture::to_can_frame(cf, back));
  CHECK_TRUE(back == sent);
}

TEST(Canio, OnlyClassicFramesBecomeCanFrames) {
  capture::CaptureFrame cf;
  cf.len = 3;
  CanFrame out = frame(0x7FF, {1});
  cf.fd = true;
  CHECK_FALSE(capture::to_can_frame(cf, out));
  cf.fd = false;
  cf.kind = capture::FrameKind::kError;
  CHECK_FALSE(capture::to_can_frame(cf, out));
  CHECK_TRUE(out == frame(0x7FF, {1}));  // untouched
  cf.kind = capture::FrameKind::kRemote;
  cf.id = 0x123;
  CHECK_TRUE(capture::to_can_frame(cf, out));
  CHECK_TRUE(out.remote);
  LONGS_EQUAL(3, out.dlc);
  LONGS_EQUAL(0, out.data[0]);  // a remote frame carries no data
}

TEST(Canio, PcapHasLinktype227AndBigEndianSocketCanIds) {
  const std::string path = temp_path(".pcap");
  {
    PcapWriter w(path);
    CanFrame ext = frame(0x1ABCDEF, {0x11, 0x22});
    ext.extended = true;
    w.write(ext, 1700000000000001ull);
  }
  const std::string b = slurp(path);
  std::remove(path.c_str());
  CHECK_EQUAL(24u + 16u + 16u, b.size());
  CHECK_EQUAL(0xD4, static_cast<unsigned char>(b[0]));  // a1b2c3d4 little-endian
  CHECK_EQUAL(227, static_cast<unsigned char>(b[20]));
  CHECK_EQUAL(0x01, static_cast<unsigned char>(b[28]));  // usec = 1
  CHECK_EQUAL(16, static_cast<unsigned char>(b[32]));    // incl_len
  CHECK_EQUAL(0x81, static_cast<unsigned char>(b[40]));  // 0x81ABCDEF: EFF flag, big-endian
  CHECK_EQUAL(0xAB, static_cast<unsigned char>(b[41]));
  CHECK_EQUAL(0xEF, static_cast<unsigned char>(b[43]));
  CHECK_EQUAL(2, static_cast<unsigned char>(b[44]));     // len
  CHECK_EQUAL(0x22, static_cast<unsigned char>(b[49]));
}

TEST(Canio, CaptureIsChosenByTheFileNameAndOtherNamesAreAUsageError) {
  std::string m;
  try {
    (void)open_capture("/tmp/x.txt");
  } catch (const std::invalid_argument& e) {
    m = e.what();
  }
  CHECK(m.find("--capture") != std::string::npos);
  CHECK(m.find(".log") != std::string::npos);
}

TEST(Canio, CanSpecAcceptsTheThreeFormsAndNamesTheOptionOtherwise) {
  CHECK_TRUE(parse_can_spec("sim").kind == CanSpec::Kind::kSim);
  const CanSpec s = parse_can_spec("socketcan:can0");
  CHECK_TRUE(s.kind == CanSpec::Kind::kSocketCan);
  STRCMP_EQUAL("can0", s.target.c_str());
  CHECK_TRUE(parse_can_spec("slcan:/dev/ttyACM0").kind == CanSpec::Kind::kSlcan);
  std::string m;
  CHECK_EQUAL(host::kExitUsage, usage_error("vcan:can0", m));
  CHECK(m.find("--can") != std::string::npos && m.find("socketcan:IFACE") != std::string::npos);
  CHECK_EQUAL(host::kExitUsage, usage_error("slcan:", m));
  CHECK(m.find("missing the device") != std::string::npos);
}

TEST(Canio, OpeningSocketCanHereFailsWithTheKernelMessage) {
  test::FakeClock clock;
  int code = 0;
  std::string m;
  try {
    (void)open_can(parse_can_spec("socketcan:ftskillnone0"), clock, 500000);
  } catch (const host::CommandError& e) {
    code = e.code();
    m = e.what();
  }
  CHECK_EQUAL(host::kExitIoError, code);
  CHECK(m.find("--can socketcan:ftskillnone0") != std::string::npos);
}

TEST(Canio, SlcanOverAPtyReachesTheSimulatedBus) {
  test::FakeClock clock;
  PtyEndpoint pty;  // adapter end
  can_sim::SimCanNetwork net(clock);
  slcan::SlcanAdapter adapter(pty, net.endpoint(0));
  can_sim::SimCanEndpoint& robot = net.endpoint(1);  // connected before any frame flows
  auto host_end = open_can(parse_can_spec("slcan:" + pty.slave_path()), clock, 1000000);
  for (int i = 0; i < 20; ++i) {
    host_end->service();
    adapter.poll();
  }
  CHECK_TRUE(adapter.is_open());
  CHECK_EQUAL(1000000u, adapter.bitrate());
  CHECK_TRUE(host_end->bus().send(frame(0x0A1, {1, 2, 3})) == CanSendResult::kSent);
  CanRxFrame rx;
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) {
    host_end->service();
    adapter.poll();
    got = robot.receive(rx);
  }
  CHECK_EQUAL(1u, adapter.frames_to_bus());
  CHECK_EQUAL(0u, adapter.refused_commands());
  CHECK_TRUE(got);
  CHECK_TRUE(rx.frame == frame(0x0A1, {1, 2, 3}));
}

TEST(Canio, SlcanRefusesABitrateItCannotSet) {
  test::FakeClock clock;
  int code = 0;
  try {
    (void)open_can(parse_can_spec("slcan:/dev/null"), clock, 333333);
  } catch (const host::CommandError& e) {
    code = e.code();
  }
  CHECK_EQUAL(host::kExitUsage, code);
}

TEST(Canio, DemoSessionCarriesEveryMessageAndDecodesCleanly) {
  const std::string path = temp_path(".log");
  DemoResult r;
  {
    auto cap = open_capture(path);
    r = run_demo(*cap, DemoOptions{});
  }
  CHECK_TRUE(r.heartbeat_loss_seen);
  CHECK_EQUAL(1u, r.retries);
  std::istringstream lines(slurp(path));
  std::remove(path.c_str());
  std::string line;
  bool seen[proto::kMessageCount] = {};
  std::uint64_t n = 0;
  while (std::getline(lines, line)) {
    capture::CaptureFrame cf;
    std::string_view iface;
    capture::CandumpLineError error;
    CHECK_TRUE(capture::parse_candump_line(line.data(), line.data() + line.size(), cf, iface, error) ==
               capture::CandumpLineResult::kFrame);
    CanFrame rec;
    CHECK_TRUE(capture::to_can_frame(cf, rec));
    proto::AnyMessage m{};
    CHECK_TRUE(proto::decode_any(rec, 1, m) == proto::DecodeResult::kOk);
    seen[static_cast<std::size_t>(m.kind)] = true;
    ++n;
  }
  CHECK_EQUAL(r.frames, n);
  // Every message but the image transfer's: the demo's board does not take transfers yet.
  for (std::size_t k = 0; k < proto::kMessageCount; ++k) {
    const auto kind = static_cast<proto::MessageKind>(k);
    if (kind == proto::MessageKind::kFtTransfer || kind == proto::MessageKind::kRobotTransfer) continue;
    CHECK_TEXT(seen[k], proto::info(kind).name);
  }
}

TEST(Canio, MessageFieldsRoundTripThroughTheEncoder) {
  const proto::AnyMessage m =
      message_from_fields(proto::MessageKind::kFtMotion, {{"Primitive", 9}, {"Step", 250}, {"Sequence", 42}, {"Counter", 3}});
  CanFrame f;
  CHECK_TRUE(proto::encode_any(m, 1, f) == Status::kOk);
  proto::AnyMessage back{};
  CHECK_TRUE(proto::decode_any(f, 1, back) == proto::DecodeResult::kOk);
  const auto fields = fields_of(back);
  STRCMP_EQUAL("Primitive", fields[1].name);
  STRCMP_EQUAL("X+Y-", fields[1].text);
  CHECK_EQUAL(42, fields[4].raw);
  CHECK_THROWS(std::invalid_argument, message_from_fields(proto::MessageKind::kFtMotion, {{"Speed", 1}}));
}


namespace {
const std::vector<test::DbcMessage>& dbc_messages() {
  static const std::vector<test::DbcMessage> m = test::read_dbc(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  return m;
}
const bool kDbcLoaded = !dbc_messages().empty();  // before CppUTest's leak check
}  // namespace

TEST(Canio, FieldNamesOfTheHostToolsAreTheDbcSignalNamesInOrder) {
  for (const test::DbcMessage& m : dbc_messages()) {
    proto::MessageKind kind;
    CHECK_TRUE(kind_from_name(m.name, kind));
    // A multiplexed message is checked once per multiplexor value the DBC names: the fields of a
    // frame of that command are the multiplexor, the plain signals and that value's mN signals.
    std::vector<std::int64_t> muxes;
    const test::DbcSignal* mux = m.multiplexor();
    for (const test::DbcSignal& s : m.signals) {
      if (s.multiplexed_by >= 0 && std::find(muxes.begin(), muxes.end(), s.multiplexed_by) == muxes.end()) {
        muxes.push_back(s.multiplexed_by);
      }
    }
    if (mux == nullptr) muxes.push_back(-1);
    for (const std::int64_t value : muxes) {
      proto::AnyMessage msg{};
      msg.kind = kind;
      if (mux != nullptr) msg = message_from_fields(kind, {{mux->name, value}});
      const auto fields = fields_of(msg);
      std::vector<std::string> want;
      for (const test::DbcSignal& s : m.signals) {
        if (s.name != "Crc" && test::DbcMessage::present(s, value)) want.push_back(s.name);
      }
      CHECK_EQUAL_TEXT(want.size(), fields.size(), (m.name + " " + std::to_string(value)).c_str());
      for (std::size_t i = 0; i < want.size() && i < fields.size(); ++i) STRCMP_EQUAL(want[i].c_str(), fields[i].name);
      for (const test::DbcSignal& s : m.signals) {
        if (s.name == "Crc" || s.multiplexor || !test::DbcMessage::present(s, value)) continue;
        for (const FieldValue& f : fields) {
          if (want.size() == fields.size() && s.name == f.name) {
            // physical = raw * DBC factor, checked on raw 1
            std::vector<std::pair<std::string, std::int64_t>> one_field = {{s.name, 1}};
            if (mux != nullptr) one_field.insert(one_field.begin(), {mux->name, value});
            for (const FieldValue& g : fields_of(message_from_fields(kind, one_field))) {
              if (s.name == g.name) DOUBLES_EQUAL(s.factor, g.physical, 1e-12);
            }
          }
        }
      }
    }
  }
}
