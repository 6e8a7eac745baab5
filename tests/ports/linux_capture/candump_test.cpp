// tests/ports/linux_capture/candump_test.cpp — the can-utils log line parser and the streaming
// candump reader (line numbers, time order, buffer boundaries).
#include <cstring>
#include <string>
#include <vector>

#include "capture/candump_reader.hpp"
#include "capture/frame_source.hpp"
#include "capture_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace ftskill::capture;

namespace {
struct Parsed {
  CandumpLineResult result;
  CaptureFrame frame;
  std::string iface;
  CandumpLineError error;
  CandumpLineForm form;
  std::string date;  // form.date points into the line, which is gone when this is returned
};
Parsed parse(const std::string& line) {
  Parsed p;
  std::string_view iface;
  p.result = parse_candump_line(line.data(), line.data() + line.size(), p.frame, iface, p.error, p.form);
  p.iface = std::string(iface);
  if (p.form.date != nullptr) p.date.assign(p.form.date, 19);
  p.form.date = nullptr;
  return p;
}
// The screen format's lines, read by the same parser.
Parsed screen(const std::string& line) { return parse(line); }
}  // namespace

TEST_GROUP(CandumpLine){};

TEST(CandumpLine, ParsesClassicFrameWithTimestampAndInterface) {
  const Parsed p = parse("(1700000000.123456) can0 101#C3010564");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(1700000000123456000LL, p.frame.time_ns);
  STRCMP_EQUAL("can0", p.iface.c_str());
  CHECK_EQUAL(0x101u, p.frame.id);
  CHECK_FALSE(p.frame.extended);
  CHECK(p.frame.kind == FrameKind::kData);
  CHECK_EQUAL(4, p.frame.len);
  CHECK_EQUAL(0x64, p.frame.data[3]);
}

TEST(CandumpLine, ParsesEightByteFrame) {
  const Parsed p = parse("(1700000000.123456) can0 101#C301056400000100");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(8, p.frame.len);
  CHECK_EQUAL(0xC3, p.frame.data[0]);
  CHECK_EQUAL(0x00, p.frame.data[7]);
  CHECK(p.frame.direction == Direction::kUnknown);
}

TEST(CandumpLine, ParsesExtendedIdAndDirectionSuffix) {
  const Parsed rx = parse("(1.5) vcan1 1ABCDEF0#0102 R");
  CHECK(rx.result == CandumpLineResult::kFrame);
  CHECK(rx.frame.extended);
  CHECK_EQUAL(0x1ABCDEF0u, rx.frame.id);
  CHECK(rx.frame.direction == Direction::kReceived);
  CHECK_EQUAL(1500000000LL, rx.frame.time_ns);
  const Parsed tx = parse("(1.5) vcan1 00000005#  T");
  CHECK(tx.result == CandumpLineResult::kFrame);
  CHECK(tx.frame.extended);
  CHECK_EQUAL(0, tx.frame.len);
  CHECK(tx.frame.direction == Direction::kTransmitted);
}

TEST(CandumpLine, ParsesRemoteFrameWithAndWithoutLength) {
  const Parsed a = parse("(2.000000) can0 123#R");
  CHECK(a.frame.kind == FrameKind::kRemote);
  CHECK_EQUAL(0, a.frame.len);
  const Parsed b = parse("(2.000000) can0 123#R4 R");
  CHECK(b.frame.kind == FrameKind::kRemote);
  CHECK_EQUAL(4, b.frame.len);
  CHECK(b.frame.direction == Direction::kReceived);
}

TEST(CandumpLine, ParsesFdFrameWithFlags) {
  const Parsed p = parse("(3.0) can0 124##1000102030405060708090A0B");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK(p.frame.fd);
  CHECK_EQUAL(1, p.frame.fd_flags);
  CHECK_EQUAL(12, p.frame.len);
  CHECK_EQUAL(0x0B, p.frame.data[11]);
}

TEST(CandumpLine, ParsesErrorFrameClassFromId) {
  const Parsed p = parse("(4.0) can0 20000044#0004000000000000");
  CHECK(p.frame.kind == FrameKind::kError);
  CHECK_EQUAL(error_class::kBusOff | error_class::kController, p.frame.id);
  CHECK_EQUAL(0x04, p.frame.data[1]);
}

TEST(CandumpLine, AcceptsDotSeparatedBytesAndRawDlc) {
  const Parsed a = parse("(5.0) can0 321#11.22.33");
  CHECK_EQUAL(3, a.frame.len);
  CHECK_EQUAL(0x33, a.frame.data[2]);
  const Parsed b = parse("(5.0) can0 321#1122334455667788_C");
  CHECK(b.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(8, b.frame.len);
}

TEST(CandumpLine, KeepsNanosecondsAndDropsFurtherDigits) {
  CHECK_EQUAL(7123456789LL, parse("(7.1234567891) c 001#").frame.time_ns);
  CHECK_EQUAL(7000000000LL, parse("(7) c 001#").frame.time_ns);
  CHECK_EQUAL(7100000000LL, parse("(7.1) c 001#\r").frame.time_ns);
}

TEST(CandumpLine, BlankLinesAreNotErrors) {
  CHECK(parse("").result == CandumpLineResult::kBlank);
  CHECK(parse("   \t\r").result == CandumpLineResult::kBlank);
}

TEST(CandumpLine, NamesTheColumnOfEachError) {
  struct Case {
    const char* line;
    std::size_t column;
  } cases[] = {
      {"1.0) can0 123#00", 8},             // no '(': a screen line whose interface is "1.0)", then no frame
      {"(1.0 can0 123#00", 5},             // no ')'
      {"(1.0) can0 123#0G", 16},           // bad hex digit
      {"(1.0) can0 123#001", 18},          // odd digit count
      {"(1.0) can0 1234#00", 12},          // 4-digit id
      {"(1.0) can0 800#00", 12},           // standard id above 7FF
      {"(1.0) can0 123#000102030405060708", 32},  // 9 bytes
      {"(1.0) can0 123#00 X", 19},         // bad direction
      {"(1.0) can0", 11},                  // no frame
      {"(.5) can0 123#00", 2},             // no seconds
      {"(22222222244.0) can0 123#00", 12},  // seconds beyond int64 nanoseconds (found by fuzz_candump)
  };
  for (const auto& c : cases) {
    const Parsed p = parse(c.line);
    CHECK_TEXT(p.result == CandumpLineResult::kError, c.line);
    CHECK_EQUAL_TEXT(c.column, p.error.column, c.line);
    CHECK(p.error.what != nullptr);
  }
}

TEST_GROUP(CandumpScreen){};

TEST(CandumpScreen, ReadsTheDefaultScreenLineWithoutTimestamp) {
  const Parsed p = screen("  can0  601   [8]  2B 17 10 00 00 00 00 00");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK(p.form.screen);
  CHECK(p.form.time == CandumpLineForm::Time::kNone);
  STRCMP_EQUAL("can0", p.iface.c_str());
  CHECK_EQUAL(0x601u, p.frame.id);
  CHECK_EQUAL(8u, p.frame.len);
  CHECK_EQUAL(0x2B, p.frame.data[0]);
  CHECK_EQUAL(0x10, p.frame.data[2]);
  CHECK_FALSE(p.frame.extended);
}

TEST(CandumpScreen, ReadsEachTimestampForm) {
  Parsed p = screen(" (1700000000.123456)  can0  123   [1]  AA");
  CHECK(p.form.time == CandumpLineForm::Time::kGiven);
  CHECK_EQUAL(1700000000123456000LL, p.frame.time_ns);
  p = screen(" (000.001250)  can0  123   [1]  AA");
  CHECK(p.form.time == CandumpLineForm::Time::kRelative);
  CHECK_EQUAL(1250000LL, p.frame.time_ns);
  p = screen(" (2023-11-14 22:13:20.500000)  vcan1  123   [0]");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK(p.form.time == CandumpLineForm::Time::kLocalDate);
  STRCMP_EQUAL("2023-11-14 22:13:20", p.date.c_str());
  CHECK_EQUAL(500000000LL, p.frame.time_ns);
  STRCMP_EQUAL("vcan1", p.iface.c_str());
}

TEST(CandumpScreen, ReadsExtendedRemoteFdAndErrorFrames) {
  Parsed p = screen("  can0  18FEF100   [3]  11 22 33");
  CHECK(p.frame.extended);
  CHECK_EQUAL(0x18FEF100u, p.frame.id);
  p = screen("  can0  123   [4]  remote request");
  CHECK(p.frame.kind == FrameKind::kRemote);
  CHECK_EQUAL(4u, p.frame.len);
  p = screen("  can0  123  [12]  00 11 22 33 44 55 66 77 88 99 AA BB");
  CHECK(p.frame.fd);
  CHECK_EQUAL(12u, p.frame.len);
  CHECK_EQUAL(0xBB, p.frame.data[11]);
  p = screen("  can0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK(p.frame.kind == FrameKind::kError);
  CHECK_EQUAL(0x004u, p.frame.id);
  p = screen("  can0  123   {C}  00 11 22 33 44 55 66 77");
  CHECK_EQUAL(8u, p.frame.len);
}

TEST(CandumpScreen, ReadsExtraColumnsAsciiBinaryAndAnyWhitespace) {
  Parsed p = screen("  can0  TX B E  123  [02]  0A 0B");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK(p.frame.direction == Direction::kTransmitted);
  CHECK(p.frame.fd);
  CHECK_EQUAL(0x03, p.frame.fd_flags);
  p = screen("  can0  RX - -  123   [2]  0A 0B");
  CHECK(p.frame.direction == Direction::kReceived);
  CHECK_EQUAL(0, p.frame.fd_flags);
  p = screen("  can0  14B0DC51   [8]  4A 94 E8 2A EC 58 55 62   'J..*.XUb'");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(0x62, p.frame.data[7]);
  p = screen("\tcan0\t123\t[2]\t10101010   00001111");
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(0xAA, p.frame.data[0]);
  CHECK_EQUAL(0x0F, p.frame.data[1]);
}

TEST(CandumpScreen, NamesTheColumnOfScreenErrors) {
  struct Case {
    const char* line;
    std::size_t column;
  } cases[] = {
      {"  can0  123   [9]  00", 16},            // classic length above 8
      {"  can0  123   [2]  00", 22},            // fewer bytes than the length
      {"  can0  123   [1]  00 11", 23},         // more bytes than the length
      {"  can0  123   8  00", 15},              // no [len]
      {"  can0  1234   [1]  00", 9},            // 4-digit id
      {"  can0  RX X -  123   [1]  00", 12},    // bad -x flag
      {"  can0  123  [12]  remote request", 20},  // FD cannot be remote
  };
  for (const auto& c : cases) {
    const Parsed p = screen(c.line);
    CHECK_TEXT(p.result == CandumpLineResult::kError, c.line);
    CHECK_EQUAL_TEXT(c.column, p.error.column, c.line);
  }
}

TEST(CandumpScreen, FileWithDeltaTimesIsSummedAndErrorDetailsSkipped) {
  IssueLog issues;
  const auto r = capture_test::read_all(
      " (000.000000)  can0  101   [1]  00\n"
      " (000.010000)  can0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME\n"
      "\tcontroller-problem{rx-error-warning}\n"
      "\terror-counter-tx-rx{{0}{97}}\n"
      " (000.005000)  can0  102   [1]  01\n",
      issues);
  CHECK_EQUAL(0u, issues.total());
  STRCMP_EQUAL("candump-screen", r.format.c_str());
  CHECK_EQUAL(3u, r.frames.size());
  CHECK_EQUAL(15000000LL, r.frames[2].time_ns);
  CHECK_EQUAL(5u, r.frames[2].record);
}

TEST(CandumpScreen, FileWithZeroBasedTimesIsTakenAsIs) {
  IssueLog issues;
  const auto r = capture_test::read_all(
      " (000.000000)  can0  101   [1]  00\n (000.010000)  can0  101   [1]  01\n (000.025000)  can0  102   [1]  01\n",
      issues);
  CHECK_EQUAL(3u, r.frames.size());
  CHECK_EQUAL(25000000LL, r.frames[2].time_ns);
}

TEST(CandumpScreen, ForcedDeltaTimesOverrideTheGuess) {
  capture_test::TempFile f(" (000.000000)  can0  101   [1]  00\n (000.010000)  can0  101   [1]  01\n (000.025000)  can0  102   [1]  01\n");
  IssueLog issues;
  ReadOptions o;
  o.relative_times = RelativeTimes::kDelta;
  auto src = open_capture(f.path(), 0, issues, o);
  CaptureFrame fr;
  std::int64_t last = 0;
  while (src->next(fr)) last = fr.time_ns;
  CHECK_EQUAL(35000000LL, last);
}

TEST(CandumpScreen, ALocalDateBeyondInt64NanosecondsIsMalformed) {  // found by fuzz_candump
  IssueLog issues;
  const auto r = capture_test::read_all(
      " (6728-11-14 22:13:20.500000)  can0  123   [4]  remote request\n (2023-11-14 22:13:20.5)  can0  123   [0]\n", issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
  CHECK(issues.kept()[0].message.find("out of range") != std::string::npos);
}

TEST(CandumpScreen, ErrorDetailWithoutAnErrorFrameIsMalformed) {
  IssueLog issues;
  const auto r = capture_test::read_all("  can0  101   [1]  00\n\tbus-off\n", issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
  CHECK_EQUAL(2u, issues.kept()[0].where);
}

TEST(CandumpLine, TooManyClassicBytesIsAnErrorButFdTakes64) {
  CHECK(parse("(1700000000.123456) can0 101#C3010564000001002A").result == CandumpLineResult::kError);
  std::string fd = "(1.0) can0 101##0";
  for (int i = 0; i < 64; ++i) fd += "AB";
  const Parsed p = parse(fd);
  CHECK(p.result == CandumpLineResult::kFrame);
  CHECK_EQUAL(64, p.frame.len);
  CHECK(parse(fd + "AB").result == CandumpLineResult::kError);
}

TEST_GROUP(CandumpFile){};

TEST(CandumpFile, ReportsMalformedLineNumberAndKeepsTheRest) {
  IssueLog issues;
  const auto r = capture_test::read_all("(1.0) can0 101#00\n\n(1.1) can0 10#00\ngarbage\n(1.2) can0 102#01\n", issues);
  STRCMP_EQUAL("candump", r.format.c_str());
  CHECK_EQUAL(2u, r.frames.size());
  CHECK_EQUAL(1u, r.frames[0].record);
  CHECK_EQUAL(5u, r.frames[1].record);
  CHECK_EQUAL(2u, issues.count(IssueKind::kMalformed));
  CHECK_EQUAL(3u, issues.kept()[0].where);
  CHECK_EQUAL(4u, issues.kept()[1].where);
  CHECK(issues.kept()[0].message.find("column 12") != std::string::npos);
}

TEST(CandumpFile, FlagsTimestampGoingBackwardsAndStillDeliversTheFrame) {
  IssueLog issues;
  const auto r = capture_test::read_all("(2.0) can0 101#00\n(1.5) can0 101#01\n(2.5) can0 101#02\n", issues);
  CHECK_EQUAL(3u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kTimeBackwards));
  CHECK_EQUAL(2u, issues.kept()[0].where);
}

TEST(CandumpFile, ReadsLastLineWithoutNewlineAndCrLfLines) {
  IssueLog issues;
  const auto r = capture_test::read_all("(1.0) can0 101#00\r\n(1.1) can1 102#01", issues);
  CHECK_EQUAL(2u, r.frames.size());
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(0x102u, r.frames[1].id);
  CHECK(r.frames[0].iface != r.frames[1].iface);
}

TEST(CandumpFile, ReadsLinesAcrossTheBufferBoundary) {
  std::string text;
  int n = 0;
  while (text.size() < ByteInput::kBufferSize * 2 + 1000) {
    char line[64];
    std::snprintf(line, sizeof line, "(%d.%06d) can0 %03X#%02X\n", 1000 + n / 1000, n % 1000, n % 0x7FF, n % 256);
    text += line;
    ++n;
  }
  IssueLog issues;
  const auto r = capture_test::read_all(text, issues);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(static_cast<std::size_t>(n), r.frames.size());
  CHECK_EQUAL(static_cast<std::uint32_t>((n - 1) % 0x7FF), r.frames.back().id);
}

TEST(CandumpFile, SkipsALineLongerThanTheBuffer) {
  std::string text = "(1.0) can0 101#00\n" + std::string(ByteInput::kBufferSize + 10, 'x') + "\n(1.1) can0 102#00\n";
  IssueLog issues;
  const auto r = capture_test::read_all(text, issues);
  CHECK_EQUAL(2u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
  CHECK_EQUAL(3u, r.frames[1].record);
}

TEST(CandumpFile, MissingFileThrowsNamingIt) {
  IssueLog issues;
  try {
    (void)open_capture("/nonexistent/x.log", 0, issues);
    FAIL("no exception");
  } catch (const CaptureOpenError& e) {
    CHECK(std::string(e.what()).find("/nonexistent/x.log") != std::string::npos);
  }
}
