// drivers/ft_replay: CSV traces of counts and wrenches, errors naming line and column, and the
// replay source feeding the acquisition task.
#include <cmath>
#include <sstream>
#include <string>

#include "doubles/fake_clock.hpp"
#include "ft/acquisition.hpp"
#include "ft_replay/ft_replay.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft_replay;

namespace {
Trace parse(const std::string& text) {
  std::istringstream in(text);
  return read_trace(in, "t.csv");
}
// The message of the TraceError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text, std::size_t* line = nullptr, std::size_t* col = nullptr) {
  try {
    (void)parse(text);
  } catch (const TraceError& e) {
    if (line) *line = e.line();
    if (col) *col = e.column();
    return e.what();
  }
  return "";
}
}  // namespace

TEST_GROUP(FtReplay) {};

TEST(FtReplay, ReadsACountsTraceWithCommentsAndBlankLines) {
  const Trace t = parse("# recorded on the bench\n"
                        "timestamp_us,g0,g1,g2,g3,g4,g5\n"
                        "\n"
                        "1000, 1, -2, 3, -4, 5, -6\n"
                        "2000,10,20,30,40,50,2147483647\n");
  CHECK_TRUE(t.kind == TraceKind::kCounts);
  CHECK_EQUAL(6, t.channels);
  CHECK_EQUAL(2u, t.records.size());
  CHECK_EQUAL(1000u, t.records[0].counts.timestamp_us);
  CHECK_EQUAL(-6, t.records[0].counts.counts[5]);
  CHECK_EQUAL(2147483647, t.records[1].counts.counts[5]);
  CHECK_EQUAL(2u, t.records[1].counts.sequence);
  CHECK_EQUAL(5u, t.records[1].line);
}

TEST(FtReplay, ReadsEightGaugeChannels) {
  const Trace t = parse("timestamp_us,g0,g1,g2,g3,g4,g5,g6,g7\n0,1,2,3,4,5,6,7,8\n");
  CHECK_EQUAL(8, t.channels);
  CHECK_EQUAL(8, t.records[0].counts.counts[7]);
}

TEST(FtReplay, ReadsAWrenchTraceAndKeepsNanForThePipeline) {
  const Trace t = parse("timestamp_us,fx,fy,fz,mx,my,mz\n0,1.5,-2,3e1,0.1,0,0\n1000,nan,0,0,0,0,inf\n");
  CHECK_TRUE(t.kind == TraceKind::kWrench);
  DOUBLES_EQUAL(30.0, t.records[0].wrench.fz, 1e-6);
  CHECK_TRUE(std::isnan(t.records[1].wrench.fx));
  CHECK_TRUE(std::isinf(t.records[1].wrench.mz));
  CHECK_EQUAL(1000u, t.records[1].wrench.timestamp_us);
}

TEST(FtReplay, BadCountNamesLineAndColumn) {
  std::size_t line = 0, col = 0;
  const std::string msg = error_of("timestamp_us,g0,g1,g2,g3,g4,g5\n0,1,2,3,4,5,6\n10,1,2,x3,4,5,6\n", &line, &col);
  CHECK_EQUAL(3u, line);
  CHECK_EQUAL(8u, col);  // "10,1,2," is 7 characters
  STRCMP_CONTAINS("t.csv:3:8:", msg.c_str());
  STRCMP_CONTAINS("'x3'", msg.c_str());
}

TEST(FtReplay, CountBeyondThirtyTwoBitsIsRefused) {
  std::size_t col = 0;
  const std::string msg = error_of("timestamp_us,g0,g1,g2,g3,g4,g5\n0,1,2,3,4,5,4294967296\n", nullptr, &col);
  CHECK_EQUAL(13u, col);
  STRCMP_CONTAINS("not a 32-bit integer", msg.c_str());
}

TEST(FtReplay, WrongFieldCountNamesTheLine) {
  std::size_t line = 0;
  STRCMP_CONTAINS("expected 7 fields, found 6", error_of("timestamp_us,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5\n", &line).c_str());
  CHECK_EQUAL(2u, line);
  STRCMP_CONTAINS("expected 7 fields, found 8", error_of("timestamp_us,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6,7\n").c_str());
}

TEST(FtReplay, TimestampGoingBackwardsIsRefused) {
  std::size_t line = 0, col = 0;
  const std::string msg = error_of("timestamp_us,fx,fy,fz,mx,my,mz\n100,0,0,0,0,0,0\n99,0,0,0,0,0,0\n", &line, &col);
  CHECK_EQUAL(3u, line);
  CHECK_EQUAL(1u, col);
  STRCMP_CONTAINS("earlier", msg.c_str());
  STRCMP_CONTAINS("not a non-negative integer", error_of("timestamp_us,fx,fy,fz,mx,my,mz\n-5,0,0,0,0,0,0\n").c_str());
}

TEST(FtReplay, BadHeadersAreNamed) {
  STRCMP_CONTAINS("t.csv:1:1: header must start with timestamp_us", error_of("time,fx,fy,fz,mx,my,mz\n").c_str());
  STRCMP_CONTAINS("t.csv:1:20: expected column 'fz', found 'fq'", error_of("timestamp_us,fx,fy,fq,mx,my,mz\n").c_str());
  STRCMP_CONTAINS("6 to 8 gauge columns", error_of("timestamp_us,g0,g1,g2\n").c_str());
  STRCMP_CONTAINS("no header", error_of("# only a comment\n").c_str());
  STRCMP_CONTAINS("'1.5.2' is not a number", error_of("timestamp_us,fx,fy,fz,mx,my,mz\n0,1.5.2,0,0,0,0,0\n").c_str());
}

TEST(FtReplay, MissingFileIsAnError) {
  try {
    (void)read_trace_file("/nonexistent/trace.csv");
    FAIL("no error");
  } catch (const TraceError& e) {
    STRCMP_CONTAINS("/nonexistent/trace.csv", e.what());
    STRCMP_CONTAINS("cannot open", e.what());
  }
}

TEST(FtReplay, ReplaySourceFeedsTheAcquisitionTask) {
  const Trace t = parse("timestamp_us,g0,g1,g2,g3,g4,g5\n0,1000,0,0,0,0,0\n1000,2000,0,0,0,0,0\n2000,0,0,-5000,0,0,100000\n");
  ReplaySource source(t);
  test::FakeClock clock;
  ft::FtPipeline pipeline;
  ft::FtConfig cfg;
  cfg.calibration = ft::diagonal_calibration(1000.0f, 100000.0f);
  cfg.tare.at_startup = false;
  for (float& f : cfg.filter.cutoff_hz) f = 0.0f;
  cfg.health.stuck_window = 0;
  CHECK_TRUE(ok(pipeline.configure(cfg)));
  ft::FtAcquisition acq(source, clock, pipeline);
  acq.step();
  DOUBLES_EQUAL(1.0, acq.latest().wrench.fx, 1e-6);
  acq.step();
  acq.step();
  DOUBLES_EQUAL(-5.0, acq.latest().wrench.fz, 1e-6);
  DOUBLES_EQUAL(1.0, acq.latest().wrench.mz, 1e-6);
  CHECK_FALSE(source.data_ready());
  CHECK_EQUAL(3u, acq.counters().samples);
  CHECK_EQUAL(0u, acq.counters().lost_samples);
}
