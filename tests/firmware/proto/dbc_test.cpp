// The DBC, the prose and the codec cannot drift: this suite reads docs/ftskill.dbc with its own
// reader and bit packer (dbc_reader.hpp) and checks every encoder and decoder against it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "any_codec.hpp"
#include "dbc_reader.hpp"
#include "proto/e2e.hpp"
#include "proto/fault_wire.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::test;

namespace {

const std::vector<DbcMessage>& dbc() {
  static const std::vector<DbcMessage> messages = read_dbc(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  return messages;
}

const DbcMessage& dbc_message(const char* name) {
  for (const DbcMessage& m : dbc()) {
    if (m.name == name) return m;
  }
  FAIL(("DBC has no message " + std::string(name)).c_str());
  return dbc().front();
}

// Bitwise CRC-8, poly 0x1D, init 0, no XOR: written here from the profile-1 definition, not
// shared with firmware/core's table-driven one.
std::uint8_t reference_crc8(const std::uint8_t* p, std::size_t n) {
  std::uint8_t crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
  }
  return crc;
}
std::uint8_t reference_e2e_crc(std::uint32_t id, const std::uint8_t* data) {
  std::uint8_t buf[9] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (int i = 1; i < 8; ++i) buf[i + 1] = data[i];
  return reference_crc8(buf, 9);
}

// The multiplexor values a test picks from: the VAL_ table of the message's multiplexor (the
// commands; a transfer's data segments are not DBC values and have tests of their own); {-1} for
// a message without a multiplexor.
std::vector<std::int64_t> mux_values(const DbcMessage& m) {
  const DbcSignal* mux = m.multiplexor();
  if (mux == nullptr) return {-1};
  std::vector<std::int64_t> v;
  for (const auto& entry : m.values.at(mux->name)) v.push_back(entry.first);
  return v;
}

// Random raw values inside the DBC's range for every signal of a message present with multiplexor
// value `mux` (the multiplexor itself holds mux), a random unit vector for the tool orientation,
// whose decoder also checks the length.
std::map<std::string, std::int64_t> random_raw(const DbcMessage& m, std::mt19937& rng, std::int64_t mux = -1) {
  std::map<std::string, std::int64_t> v;
  for (const DbcSignal& s : m.signals) {
    if (!DbcMessage::present(s, mux)) continue;
    std::uniform_int_distribution<std::int64_t> d(s.raw_min(), s.raw_max());
    v[s.name] = s.multiplexor ? mux : d(rng);
  }
  if (m.name == "ROBOT_TOOL_ORIENTATION") {
    std::normal_distribution<double> n(0.0, 1.0);
    double x = n(rng), y = n(rng), z = n(rng);
    const double len = std::sqrt(x * x + y * y + z * z) + 1e-12;
    v["Gx"] = std::lround(x / len * 16384);
    v["Gy"] = std::lround(y / len * 16384);
    v["Gz"] = std::lround(z / len * 16384);
  }
  if (m.name == "FT_PROGRESS") {  // the decoder refuses Motions != AlignmentMotions + ZMinusMotions
    v["ZMinusMotions"] = std::uniform_int_distribution<std::int64_t>(0, 65535 - v["AlignmentMotions"])(rng);
    v["Motions"] = v["AlignmentMotions"] + v["ZMinusMotions"];
  }
  return v;
}

// The frame the DBC describes for these raw values (E2E CRC computed by the reference).
CanFrame frame_of(const DbcMessage& m, const std::map<std::string, std::int64_t>& raw, std::int64_t mux) {
  CanFrame frame;
  frame.id = m.id;
  frame.dlc = static_cast<std::uint8_t>(m.dlc);
  for (const DbcSignal& s : m.signals) {
    if (s.name != "Crc" && DbcMessage::present(s, mux)) insert(s, raw.at(s.name), frame.data);
  }
  bool e2e = false;
  for (const DbcSignal& s : m.signals) e2e = e2e || s.name == "Crc";
  if (e2e) frame.data[0] = reference_e2e_crc(frame.id, frame.data);
  return frame;
}

// A multiplexor value for iteration i: every command in turn.
std::int64_t mux_for(const DbcMessage& m, int iteration) {
  const std::vector<std::int64_t> v = mux_values(m);
  return v[static_cast<std::size_t>(iteration) % v.size()];
}

proto::MessageKind kind_of(const DbcMessage& m) {
  for (const proto::MessageInfo& i : proto::kMessages) {
    if (m.name == i.name) return i.kind;
  }
  FAIL(("code has no message " + m.name).c_str());
  return proto::MessageKind::kFtFault;
}

constexpr std::uint8_t kNode = 1;  // the DBC lists node 1

// Read the DBC and build the field tables before CppUTest's leak check starts.
const bool kLoadedBeforeTests = !dbc().empty() && !field_tables().empty();

}  // namespace

TEST_GROUP(Dbc){};

TEST(Dbc, ListsExactlyTheMessagesOfTheCodeWithTheirIdsLengthsAndSenders) {
  CHECK_EQUAL(proto::kMessageCount, dbc().size());
  for (const proto::MessageInfo& i : proto::kMessages) {
    const DbcMessage& m = dbc_message(i.name);
    CHECK_EQUAL(proto::can_id(i.kind, kNode), m.id);
    CHECK_EQUAL(i.dlc, m.dlc);
    STRCMP_EQUAL(i.direction == proto::Direction::kBoardToRobot ? "FTSKILL" : "ROBOT", m.sender.c_str());
    const bool has_crc = std::any_of(m.signals.begin(), m.signals.end(), [](const DbcSignal& s) { return s.name == "Crc"; });
    CHECK_EQUAL(i.e2e, has_crc);
  }
}

TEST(Dbc, EverySignalIsAFieldAndEveryFieldASignal) {
  for (const DbcMessage& m : dbc()) {
    const FieldTable& fields = field_tables().at(kind_of(m));
    std::set<std::string> signal_names;
    for (const DbcSignal& s : m.signals) {
      CHECK_TRUE_TEXT(s.intel, (m.name + "." + s.name + " must be Intel byte order").c_str());
      if (s.name == "Crc") continue;
      signal_names.insert(s.name);
      CHECK_TEXT(fields.count(s.name) == 1, (m.name + "." + s.name + " has no field").c_str());
    }
    for (const auto& f : fields) CHECK_TEXT(signal_names.count(f.first) == 1, (m.name + "." + f.first + " not in DBC").c_str());
  }
}

TEST(Dbc, EncoderPutsEveryFieldWhereTheDbcSaysAndLeavesOtherBitsZero) {
  std::mt19937 rng(4);
  for (const DbcMessage& m : dbc()) {
    const proto::MessageKind kind = kind_of(m);
    const FieldTable& fields = field_tables().at(kind);
    for (int iteration = 0; iteration < 300; ++iteration) {
      const std::int64_t mux = mux_for(m, iteration);
      const auto raw = random_raw(m, rng, mux);
      proto::AnyMessage msg{};
      msg.kind = kind;
      for (const auto& r : raw) {
        if (r.first != "Crc") fields.at(r.first).set(msg, r.second);
      }
      CanFrame frame;
      CHECK_TEXT(ok(proto::encode_any(msg, kNode, frame)), m.name.c_str());
      CHECK_EQUAL(m.id, frame.id);
      CHECK_EQUAL(m.dlc, frame.dlc);
      std::uint8_t covered[8] = {};
      for (const DbcSignal& s : m.signals) {
        if (!DbcMessage::present(s, mux)) continue;  // its bits belong to another command
        const std::int64_t got = extract(s, frame.data);
        if (s.name == "Crc") {
          CHECK_EQUAL_TEXT(reference_e2e_crc(frame.id, frame.data), got, m.name.c_str());
        } else {
          CHECK_EQUAL_TEXT(raw.at(s.name), got, (m.name + "." + s.name).c_str());
        }
        insert(s, -1, covered);
      }
      for (int b = 0; b < 8; ++b) CHECK_EQUAL_TEXT(0, frame.data[b] & ~covered[b], (m.name + " reserved bits").c_str());
    }
  }
}

TEST(Dbc, DecoderReadsEveryFieldFromWhereTheDbcSays) {
  std::mt19937 rng(5);
  for (const DbcMessage& m : dbc()) {
    const proto::MessageKind kind = kind_of(m);
    const FieldTable& fields = field_tables().at(kind);
    for (int iteration = 0; iteration < 300; ++iteration) {
      const std::int64_t mux = mux_for(m, iteration);
      const auto raw = random_raw(m, rng, mux);
      proto::AnyMessage msg{};
      const proto::DecodeResult r = proto::decode_any(frame_of(m, raw, mux), kNode, msg);
      STRCMP_EQUAL_TEXT("ok", proto::to_string(r), m.name.c_str());
      CHECK_TRUE(msg.kind == kind);
      for (const auto& f : fields) {
        if (raw.count(f.first) == 1) CHECK_EQUAL_TEXT(raw.at(f.first), f.second.get(msg), (m.name + "." + f.first).c_str());
      }
    }
  }
}

TEST(Dbc, DecoderRefusesRawValuesJustOutsideTheDbcRange) {
  int refused_checks = 0;
  for (const DbcMessage& m : dbc()) {
    for (const std::int64_t mux : mux_values(m)) {
      for (const DbcSignal& s : m.signals) {
        if (s.name == "Crc" || !DbcMessage::present(s, mux)) continue;
        for (const std::int64_t bad : {s.raw_max() + 1, s.raw_min() - 1}) {
          if (bad > s.bit_max() || bad < s.bit_min()) continue;  // the bits cannot carry it
          std::mt19937 rng(6);
          auto raw = random_raw(m, rng, mux);
          raw[s.name] = bad;
          proto::AnyMessage msg{};
          STRCMP_EQUAL_TEXT("bad value", proto::to_string(proto::decode_any(frame_of(m, raw, mux), kNode, msg)),
                            (m.name + "." + s.name + " = " + std::to_string(bad)).c_str());
          ++refused_checks;
        }
      }
    }
  }
  CHECK(refused_checks >= 15);  // counters, primitives, codes, modes, zones, progress ...
}

// A transfer's byte 0 is a command of the DBC's table or a data segment (128..255, the DBC's
// comment); every other value is refused, whatever the other bytes hold.
TEST(Dbc, TransferDecodersRefuseEveryCommandTheDbcDoesNotName) {
  for (const char* name : {"FT_TRANSFER", "ROBOT_TRANSFER"}) {
    const DbcMessage& m = dbc_message(name);
    const auto& commands = m.values.at(m.multiplexor()->name);
    for (int code = 0; code <= 0xFF; ++code) {
      CanFrame frame;
      frame.id = m.id;
      frame.dlc = 8;
      frame.data[0] = static_cast<std::uint8_t>(code);
      frame.data[2] = 1;  // a valid refusal reason, so only the command decides
      proto::AnyMessage msg{};
      const bool named = commands.count(code) == 1 || code >= 0x80;
      STRCMP_EQUAL_TEXT(named ? "ok" : "bad value", proto::to_string(proto::decode_any(frame, kNode, msg)),
                        (std::string(name) + " command " + std::to_string(code)).c_str());
    }
  }
}

namespace {

// The DBC's comment on a message (CM_ BO_), read here from the file.
std::string message_comment(std::uint32_t id) {
  std::ifstream in(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  std::string line;
  const std::string key = "CM_ BO_ " + std::to_string(id) + " \"";
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  }
  return "";
}

}  // namespace

// Data segments are not DBC signals (multiplexing names single values); the DBC's comment says
// where they are, and the codec puts them there: byte 0 = 128 + sequence, bytes 1-7 the data.
TEST(Dbc, TransferDataSegmentsAreWhereTheDbcCommentSays) {
  for (const char* name : {"FT_TRANSFER", "ROBOT_TRANSFER"}) {
    const std::string comment = message_comment(dbc_message(name).id);
    CHECK_TEXT(comment.find("128..255 is a data segment") != std::string::npos, name);
    CHECK_TEXT(comment.find("sequence = Command - 128") != std::string::npos, name);
    CHECK_TEXT(comment.find("bytes 1-7 the image's bytes") != std::string::npos, name);
  }
  std::mt19937 rng(8);
  for (int sequence = 0; sequence < 128; ++sequence) {
    proto::AnyMessage board{};
    board.kind = proto::MessageKind::kFtTransfer;
    board.transfer.command = proto::FtTransferCommand::kData;
    board.transfer.sequence = static_cast<std::uint8_t>(sequence);
    proto::AnyMessage robot{};
    robot.kind = proto::MessageKind::kRobotTransfer;
    robot.robot_transfer.command = proto::RobotTransferCommand::kData;
    robot.robot_transfer.sequence = static_cast<std::uint8_t>(sequence);
    for (std::size_t i = 0; i < proto::kSegmentBytes; ++i) {
      board.transfer.data[i] = static_cast<std::uint8_t>(rng());
      robot.robot_transfer.data[i] = static_cast<std::uint8_t>(rng());
    }
    for (const proto::AnyMessage* msg : {&board, &robot}) {
      CanFrame frame;
      CHECK_TRUE(ok(proto::encode_any(*msg, kNode, frame)));
      CHECK_EQUAL(128 + sequence, frame.data[0]);
      const std::uint8_t* data = msg == &board ? board.transfer.data : robot.robot_transfer.data;
      for (std::size_t i = 0; i < proto::kSegmentBytes; ++i) CHECK_EQUAL(data[i], frame.data[1 + i]);
      proto::AnyMessage back{};
      CHECK_TRUE(proto::decode_any(frame, kNode, back) == proto::DecodeResult::kOk);
      CanFrame again;
      CHECK_TRUE(ok(proto::encode_any(back, kNode, again)));
      MEMCMP_EQUAL(frame.data, again.data, 8);
    }
  }
  proto::AnyMessage bad{};
  bad.kind = proto::MessageKind::kRobotTransfer;
  bad.robot_transfer.command = proto::RobotTransferCommand::kData;
  bad.robot_transfer.sequence = 128;
  CanFrame frame;
  CHECK_TRUE(proto::encode_any(bad, kNode, frame) == Status::kInvalidArgument);
}

TEST(Dbc, ValueTablesSpellPrimitivesAndFaultCodesAsTheCodeDoes) {
  const auto& primitives = dbc_message("FT_MOTION").values.at("Primitive");
  CHECK_EQUAL(kMotionPrimitiveCount, static_cast<int>(primitives.size()));
  for (const auto& p : primitives) STRCMP_EQUAL(to_string(static_cast<MotionPrimitive>(p.first)), p.second.c_str());
  const auto& codes = dbc_message("FT_FAULT").values.at("FaultCode");
  CHECK_EQUAL(proto::kFaultCodeCount, codes.size());
  for (const auto& c : codes) STRCMP_EQUAL(proto::to_string(static_cast<proto::FaultCode>(c.first)), c.second.c_str());
}

// Every code's name in the code (proto::to_string) is the DBC's, both ways: the DBC lists each code
// once, and a value just past the table is "invalid".
template <typename Enum>
void check_value_table(const char* message, const char* signal, std::size_t count, std::int64_t first = 0) {
  const auto& table = dbc_message(message).values.at(signal);
  CHECK_EQUAL(count, table.size());
  for (std::int64_t code = first; code < first + static_cast<std::int64_t>(count); ++code) {
    const auto it = table.find(code);
    CHECK_TEXT(it != table.end(), (std::string(message) + "." + signal + " has no value " + std::to_string(code)).c_str());
    STRCMP_EQUAL(it->second.c_str(), proto::to_string(static_cast<Enum>(code)));
  }
  STRCMP_EQUAL("invalid", proto::to_string(static_cast<Enum>(first + static_cast<std::int64_t>(count))));
}

TEST(Dbc, EveryWireCodeIsNamedAsTheDbcNamesIt) {
  check_value_table<proto::FaultCode>("FT_STOP", "FaultCode", proto::kFaultCodeCount);
  check_value_table<proto::StopReason>("FT_STOP", "Reason", proto::kStopReasonCount);
  check_value_table<proto::RobotCommandCode>("ROBOT_COMMAND", "Command", 10, 1);
  STRCMP_EQUAL("invalid", proto::to_string(static_cast<proto::RobotCommandCode>(0)));
  check_value_table<proto::BoardMode>("FT_STATUS", "Mode", proto::kBoardModeCount);
  check_value_table<proto::BoardMode>("FT_HEARTBEAT", "Mode", proto::kBoardModeCount);
  check_value_table<proto::Zone>("FT_STATUS", "Zone", proto::kZoneCount);
  check_value_table<proto::MotionPhase>("FT_MOTION", "Phase", proto::kMotionPhaseCount);
  check_value_table<proto::AckResult>("ROBOT_MOTION_ACK", "Result", 2);
  check_value_table<proto::StrategyId>("FT_HEARTBEAT", "Strategy", proto::kStrategyIdCount);
  check_value_table<proto::ConfigurationState>("FT_HEARTBEAT", "Configuration", 2);
  check_value_table<proto::RobotTransferCommand>("ROBOT_TRANSFER", "Command", 6, 1);
  check_value_table<proto::FtTransferCommand>("FT_TRANSFER", "Command", 6, 0x41);
  check_value_table<proto::TransferRefusal>("FT_TRANSFER", "RefusedReason", proto::kTransferRefusalCount, 1);
  STRCMP_EQUAL("invalid", proto::to_string(static_cast<proto::RobotTransferCommand>(0)));
  STRCMP_EQUAL("invalid", proto::to_string(static_cast<proto::FtTransferCommand>(0x40)));
  STRCMP_EQUAL("invalid", proto::to_string(static_cast<proto::TransferRefusal>(0)));
  for (int code = 0x80; code <= 0xFF; ++code) {  // the data segments: the DBC's comment, not a VAL_
    STRCMP_EQUAL("data", proto::to_string(static_cast<proto::RobotTransferCommand>(code)));
    STRCMP_EQUAL("data", proto::to_string(static_cast<proto::FtTransferCommand>(code)));
  }
}

namespace {

// The fault bits' names, from the DBC's comment on FT_STATUS.FaultBits ("bit0 ARTMAP full, 1
// heartbeat lost, ..."), read here independently of the code.
std::map<int, std::string> fault_bit_names() {
  std::ifstream in(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  std::string line;
  std::map<int, std::string> names;
  while (std::getline(in, line)) {
    const std::string key = "CM_ SG_ 401 FaultBits \"";
    if (line.rfind(key, 0) != 0) continue;
    std::string text = line.substr(key.size(), line.rfind('"') - key.size());
    if (text.rfind("bit", 0) == 0) text = text.substr(3);
    if (!text.empty() && text.back() == '.') text.pop_back();
    std::stringstream items(text);
    std::string item;
    while (std::getline(items, item, ',')) {
      std::stringstream words(item);
      int bit = -1;
      words >> bit;
      std::string name, word;
      while (words >> word) name += (name.empty() ? "" : " ") + word;
      names[bit] = name;
    }
  }
  return names;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

// The one table from the board's fault causes to the wire: every row's codes are DBC values, and
// a row's status bit is the bit the DBC names after the row's stop reason or fault code.
TEST(Dbc, EveryFaultCauseGoesOnTheWireAsTheDbcNamesIt) {
  const std::map<int, std::string> bits = fault_bit_names();
  CHECK_EQUAL(16u, bits.size());
  const auto& reasons = dbc_message("FT_STOP").values.at("Reason");
  const auto& codes = dbc_message("FT_FAULT").values.at("FaultCode");
  int with_a_bit = 0;
  for (std::uint8_t f = 0; f < kFaultCount; ++f) {
    const proto::FaultOnTheWire& w = proto::on_the_wire(static_cast<Fault>(f));
    const std::string cause = to_string(static_cast<Fault>(f));
    CHECK_TEXT(reasons.count(static_cast<std::int64_t>(w.stop)) == 1, cause.c_str());
    CHECK_TEXT(codes.count(static_cast<std::int64_t>(w.code)) == 1, cause.c_str());
    if (w.status_bit == 0) continue;
    ++with_a_bit;
    CHECK_TEXT((w.status_bit & (w.status_bit - 1)) == 0, (cause + ": one bit").c_str());
    int bit = 0;
    while ((1u << bit) != w.status_bit) ++bit;
    const std::string name = lower(bits.at(bit));
    CHECK_TEXT(name == proto::to_string(w.stop) || name == proto::to_string(w.code),
               (cause + " sets bit " + std::to_string(bit) + " '" + name + "'").c_str());
  }
  CHECK_EQUAL(8, with_a_bit);  // three overloads, sensor, motion failed, two unknown contacts, the monitor
  // A value outside the causes goes out as a contract violation, never as "none".
  CHECK_TRUE(proto::on_the_wire(static_cast<Fault>(kFaultCount)).code == proto::FaultCode::kContractViolation);
}

// Protocol version 2: every cause has a fault code of its own, so a robot (and a capture) tells
// each apart (docs/can-protocol.md, "Fault codes"). Version 1 shared five of them.
TEST(Dbc, EveryFaultCauseHasAFaultCodeOfItsOwn) {
  int shared = 0;
  for (std::uint8_t a = 0; a < kFaultCount; ++a) {
    for (std::uint8_t b = static_cast<std::uint8_t>(a + 1); b < kFaultCount; ++b) {
      if (proto::on_the_wire(static_cast<Fault>(a)).code == proto::on_the_wire(static_cast<Fault>(b)).code) ++shared;
    }
  }
  CHECK_EQUAL(0, shared);
  CHECK_TRUE(proto::on_the_wire(Fault::kMeritLimit).code == proto::FaultCode::kMeritLimit);
  CHECK_TRUE(proto::on_the_wire(Fault::kLinkFault).code == proto::FaultCode::kMotionRefused);
  CHECK_TRUE(proto::on_the_wire(Fault::kNoContact).code == proto::FaultCode::kNoContact);
  CHECK_TRUE(proto::on_the_wire(Fault::kAcquisitionTimeout).code == proto::FaultCode::kAcquisitionTimeout);
  CHECK_TRUE(proto::on_the_wire(Fault::kMotionBudget).code == proto::FaultCode::kMotionBudget);
}
