// tests/ports/linux_capture/analysis_test.cpp — SessionAnalysis on frames made by the firmware's
// own encoders (firmware/proto), an independent producer of the layouts the analyser reads
// through the DBC: E2E checks, supervision gaps, and the reconstruction of insertions.
#include <cmath>
#include <string>
#include <vector>

#include "capture/dbc.hpp"
#include "capture/session_analysis.hpp"
#include "proto/e2e.hpp"
#include "proto/messages.hpp"

#include <CppUTest/TestHarness.h>

using namespace ftskill;
using namespace ftskill::capture;

namespace {

constexpr std::int64_t kMs = 1000000;

// Parsed per test (setup/teardown) so CppUTest's leak check sees it come and go.
const Dbc* g_dbc = nullptr;
const Dbc& protocol_dbc() { return *g_dbc; }
void load_dbc() { g_dbc = new Dbc(parse_dbc_file(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc")); }
void free_dbc() {
  delete g_dbc;
  g_dbc = nullptr;
}

CaptureFrame to_capture(const CanFrame& c, std::int64_t t_ns) {
  CaptureFrame f;
  f.time_ns = t_ns;
  f.id = c.id;
  f.extended = c.extended;
  f.kind = c.remote ? FrameKind::kRemote : FrameKind::kData;
  f.len = c.dlc;
  for (int i = 0; i < c.dlc; ++i) f.data[i] = c.data[i];
  return f;
}

template <typename M>
CaptureFrame encoded(const M& m, std::int64_t t_ns, std::uint8_t node = 1) {
  CanFrame c;
  const Status s = proto::encode(m, node, c);
  CHECK(s == Status::kOk);
  return to_capture(c, t_ns);
}

proto::FtMotion motion(std::uint8_t counter, MotionPrimitive p, proto::MotionPhase phase, std::uint16_t seq) {
  return proto::FtMotion{counter, p, phase, 100, seq};
}

class Recorder final : public AnalysisObserver {
 public:
  void on_wrench(std::int64_t, const double*, const double*, double tf, double tm, double merit) override {
    forces.push_back(tf);
    torques.push_back(tm);
    merits.push_back(merit);
  }
  void on_motion(int, std::int64_t, int, int, double x, double y) override {
    xs.push_back(x);
    ys.push_back(y);
  }
  std::vector<double> forces, torques, merits, xs, ys;
};

}  // namespace

TEST_GROUP(SessionAnalysisE2e) {
  void setup() override { load_dbc(); }
  void teardown() override { free_dbc(); }
};

TEST(SessionAnalysisE2e, FramesProtectedByTheFirmwareE2ePass) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  for (std::uint8_t i = 0; i < 40; ++i) {
    a.add(encoded(motion(static_cast<std::uint8_t>(i % 15), MotionPrimitive::kZMinus, proto::MotionPhase::kInsertion, i),
                  i * 10 * kMs));
  }
  const int m = protocol_dbc().index_of(0x101, false);
  const E2eTally& t = a.result().e2e[static_cast<std::size_t>(m)];
  CHECK_EQUAL(40u, t.checked);
  CHECK_EQUAL(0u, t.crc_failures + t.counter_gaps + t.repeats + t.invalid_counter);
  CHECK_EQUAL(40u, a.result().by_message[static_cast<std::size_t>(m)].frames);
}

TEST(SessionAnalysisE2e, CountsCrcFailuresGapsRepeatsAndInvalidCounters) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  const proto::RobotCommand cmd{0, proto::RobotCommandCode::kTare, 0, 0};
  auto with_counter = [&](std::uint8_t c) {
    proto::RobotCommand x = cmd;
    x.counter = c;
    return x;
  };
  a.add(encoded(with_counter(13), 0));
  a.add(encoded(with_counter(14), 1 * kMs));
  a.add(encoded(with_counter(0), 2 * kMs));   // wraps 14 -> 0: in order
  a.add(encoded(with_counter(3), 3 * kMs));   // 2 lost
  a.add(encoded(with_counter(3), 4 * kMs));   // repeat
  CaptureFrame bad = encoded(with_counter(4), 5 * kMs);
  bad.data[5] ^= 0x01;                        // payload changed after the CRC
  a.add(bad);
  CaptureFrame fifteen = encoded(with_counter(4), 6 * kMs);
  fifteen.data[1] = 0x0F;                     // counter 15 with a CRC that matches it
  const Dbc& db = protocol_dbc();
  (void)db;
  CanFrame c;
  c.id = fifteen.id;
  c.dlc = 8;
  for (int i = 0; i < 8; ++i) c.data[i] = fifteen.data[i];
  c.data[0] = proto::e2e_crc(static_cast<std::uint16_t>(c.id), c.data, 8);
  a.add(to_capture(c, 6 * kMs));
  const int m = protocol_dbc().index_of(0x0A1, false);
  const E2eTally& t = a.result().e2e[static_cast<std::size_t>(m)];
  CHECK_EQUAL(1u, t.counter_gaps);
  CHECK_EQUAL(2u, t.frames_lost);
  CHECK_EQUAL(1u, t.repeats);
  CHECK_EQUAL(1u, t.crc_failures);
  CHECK_EQUAL(1u, t.invalid_counter);
  CHECK_EQUAL(4u, a.result().error_count());
}

TEST(SessionAnalysisE2e, AFrameOfAnotherNodeFailsTheCrc) {
  AnalysisOptions o;
  o.node_id = 2;
  SessionAnalysis a(protocol_dbc(), o);
  CaptureFrame f = encoded(motion(0, MotionPrimitive::kXPlus, proto::MotionPhase::kAlignment, 1), 0, 1);
  f.id = 0x102;  // node 1's frame moved to node 2's id: the Data ID differs
  a.add(f);
  a.add(encoded(motion(1, MotionPrimitive::kXPlus, proto::MotionPhase::kAlignment, 2), kMs, 2));
  const int m = protocol_dbc().index_of(0x101, false);
  CHECK_EQUAL(2u, a.result().by_message[static_cast<std::size_t>(m)].frames);
  CHECK_EQUAL(1u, a.result().e2e[static_cast<std::size_t>(m)].crc_failures);
}

TEST_GROUP(SessionAnalysisBus) {
  void setup() override { load_dbc(); }
  void teardown() override { free_dbc(); }
};

TEST(SessionAnalysisBus, FlagsRobotHeartbeatGapsBeyondTheTimeoutOnly) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  const std::int64_t times[] = {0, 50, 100, 199, 350, 400};  // gaps 99 ms (ok) and 151 ms (late)
  std::uint8_t alive = 0;
  for (auto t : times) a.add(encoded(proto::RobotHeartbeat{1, alive++}, t * kMs));
  CHECK_EQUAL(1u, a.result().heartbeat_gaps);
  CHECK_EQUAL(1u, a.result().events.size());
  STRCMP_EQUAL("heartbeat_gap", a.result().events[0].kind.c_str());
  CHECK(a.result().events[0].message.find("151.0 ms") != std::string::npos);
}

TEST(SessionAnalysisBus, FlagsAHeartbeatThatStopsBeforeTheEndOfTheCapture) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::RobotHeartbeat{1, 0}, 0));
  a.add(encoded(proto::RobotHeartbeat{1, 1}, 50 * kMs));
  a.add(encoded(proto::FtWrenchForce{0, 0, 0, 1}, 140 * kMs));  // 90 ms after: not yet late
  a.finish();
  CHECK_EQUAL(0u, a.result().heartbeat_gaps);
  SessionAnalysis b(protocol_dbc(), AnalysisOptions{});
  b.add(encoded(proto::RobotHeartbeat{1, 0}, 0));
  b.add(encoded(proto::FtWrenchForce{0, 0, 0, 1}, 300 * kMs));
  b.finish();
  CHECK_EQUAL(1u, b.result().heartbeat_gaps);
  CHECK(b.result().events[0].message.find("of the capture") != std::string::npos);
}

TEST(SessionAnalysisBus, BoardHeartbeatTimeoutIsTwiceItsCycleTime) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::FtHeartbeat{proto::kNmtOperational, proto::BoardMode::kIdle, 0}, 0));
  a.add(encoded(proto::FtHeartbeat{proto::kNmtOperational, proto::BoardMode::kIdle, 0}, 190 * kMs));
  a.add(encoded(proto::FtHeartbeat{proto::kNmtOperational, proto::BoardMode::kIdle, 0}, 401 * kMs));
  CHECK_EQUAL(1u, a.result().heartbeat_gaps);
}

TEST(SessionAnalysisBus, CountsUnknownIdsWrongLengthsRemoteAndErrorFrames) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  CaptureFrame f;
  f.id = 0x555;
  f.len = 1;
  a.add(f);
  a.add(f);
  f.id = 0x281;
  f.len = 3;
  a.add(f);
  f.kind = FrameKind::kRemote;
  f.len = 8;
  a.add(f);
  f.kind = FrameKind::kError;
  f.id = error_class::kBusOff | error_class::kNoAck;
  a.add(f);
  f.kind = FrameKind::kData;
  f.extended = true;
  f.id = 0x281;  // the right number, but extended: not ours
  f.len = 8;
  a.add(f);
  const AnalysisResult& r = a.result();
  CHECK_EQUAL(3u, r.unknown_frames);
  CHECK_EQUAL(2u, r.unknown_ids.at(0x555));
  CHECK_EQUAL(1u, r.unknown_ids.at(0x80000281u));
  const auto& t = r.by_message[static_cast<std::size_t>(protocol_dbc().index_of(0x281, false))];
  CHECK_EQUAL(1u, t.wrong_length);
  CHECK_EQUAL(1u, t.remote);
  CHECK_EQUAL(1u, r.error_frames);
  CHECK_EQUAL(1u, r.bus_errors.at("bus_off"));
  CHECK_EQUAL(1u, r.bus_errors.at("no_ack"));
  CHECK_EQUAL(3u, r.error_count());
}

TEST(SessionAnalysisBus, NodeIdShiftsEveryIdentifier) {
  AnalysisOptions o;
  o.node_id = 5;
  SessionAnalysis a(protocol_dbc(), o);
  a.add(encoded(proto::FtWrenchForce{100, 0, 0, 1}, 0, 5));
  a.add(encoded(proto::FtWrenchForce{100, 0, 0, 1}, 0, 1));  // node 1 is someone else now
  CHECK_EQUAL(1u, a.result().by_message[static_cast<std::size_t>(protocol_dbc().index_of(0x281, false))].frames);
  CHECK_EQUAL(1u, a.result().unknown_frames);
}

TEST_GROUP(SessionAnalysisInsertion) {
  void setup() override { load_dbc(); }
  void teardown() override { free_dbc(); }
};

TEST(SessionAnalysisInsertion, RebuildsAnInsertionFromCommandMotionsAcksAndStop) {
  Recorder rec;
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{}, &rec);
  using proto::MotionPhase;
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kInsert, 1, 25000}, 0));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 0, 12, 40, 0}, 10 * kMs));
  // wrench at 20 ms (3, 4, 12 N -> 13 N; 0.3, 0.4, 1.2 N·m -> 1.3 N·m), correction at 25 ms, ack at 32 ms
  a.add(encoded(proto::FtWrenchForce{300, 400, 1200, 7}, 20 * kMs));
  a.add(encoded(proto::FtWrenchTorque{300, 400, 1200, 7}, 20 * kMs));
  a.add(encoded(motion(0, MotionPrimitive::kXPlusYMinus, MotionPhase::kAlignment, 1), 25 * kMs));
  a.add(encoded(proto::RobotMotionAck{1, proto::AckResult::kDone}, 32 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kRecall, 50, 12, 41, 0}, 110 * kMs));
  a.add(encoded(proto::FtWrenchForce{0, 0, -500, 8}, 120 * kMs));
  a.add(encoded(proto::FtWrenchTorque{0, 0, 0, 8}, 120 * kMs));
  a.add(encoded(motion(1, MotionPrimitive::kZMinus, MotionPhase::kInsertion, 2), 130 * kMs));
  a.add(encoded(motion(2, MotionPrimitive::kZMinus, MotionPhase::kInsertion, 2), 330 * kMs));  // retry
  a.add(encoded(proto::RobotMotionAck{2, proto::AckResult::kDone}, 333 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 100, 12, 43, 0}, 340 * kMs));
  a.add(encoded(proto::FtStop{0, proto::StopReason::kInsertionComplete, proto::FaultCode::kNone, 2}, 400 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kIdle, proto::Zone::kNone, 200, 12, 43, 0}, 450 * kMs));
  a.finish();
  const AnalysisResult& r = a.result();
  CHECK_EQUAL(1u, r.insertions.size());
  const Insertion& in = r.insertions[0];
  STRCMP_EQUAL("insert", in.kind.c_str());
  STRCMP_EQUAL("complete", in.outcome.c_str());
  CHECK_FALSE(in.failed());
  CHECK(in.started_by_command);
  CHECK_EQUAL(1, in.option);
  DOUBLES_EQUAL(25000.0, in.target_depth_um, 0.0);
  CHECK_EQUAL(0, in.start_ns);
  CHECK_EQUAL(400 * kMs, in.end_ns);
  CHECK_EQUAL(2u, in.motions);
  CHECK_EQUAL(1u, in.retries);
  CHECK_EQUAL(1u, in.motions_by_primitive[static_cast<std::size_t>(MotionPrimitive::kXPlusYMinus)]);
  CHECK_EQUAL(1u, in.motions_by_primitive[static_cast<std::size_t>(MotionPrimitive::kZMinus)]);
  CHECK_EQUAL(1u, in.motions_by_phase[0]);
  CHECK_EQUAL(3, in.patterns_learned());
  CHECK_EQUAL(2u, in.zone_entries[1]);
  CHECK_EQUAL(1u, in.zone_entries[2]);
  DOUBLES_EQUAL(0.1 + 0.06, in.zone_time_s[1], 1e-9);  // 10..110 ms and 340..400 ms
  DOUBLES_EQUAL(0.23, in.zone_time_s[2], 1e-9);
  DOUBLES_EQUAL(50.0, in.progress_max, 0.0);
  // seed 000 Eqs. (3), (4)
  DOUBLES_EQUAL(13.0, in.force.max, 1e-9);
  DOUBLES_EQUAL((13.0 + 5.0) / 2, in.force.mean(), 1e-9);
  DOUBLES_EQUAL(1.3, in.torque.max, 1e-9);
  // Eq. (2) with S = 100: sqrt(13^2 + 100 * 1.3^2)
  DOUBLES_EQUAL(std::sqrt(169.0 + 169.0), in.merit.max, 1e-9);
  // latencies: 20 -> 25 ms and 120 -> 130 ms; acks 25 -> 32 ms and 330 (retry) -> 333 ms
  CHECK_EQUAL(2u, in.wrench_to_correction.stats.count);
  DOUBLES_EQUAL(0.005, in.wrench_to_correction.stats.min, 1e-12);
  DOUBLES_EQUAL(0.010, in.wrench_to_correction.stats.max, 1e-12);
  DOUBLES_EQUAL(0.007, in.correction_to_ack.stats.max, 1e-12);
  DOUBLES_EQUAL(0.003, in.correction_to_ack.stats.min, 1e-12);
  CHECK_EQUAL(2u, in.acks_done);
  CHECK_EQUAL(0u, in.unacknowledged);
  CHECK_EQUAL(4u, in.every_wrench_to_correction.count);  // two frames before each correction
  DOUBLES_EQUAL((0.005 * 2 + 0.010 * 2) / 4, in.every_wrench_to_correction.mean(), 1e-12);
  // path: X+Y- then Z- (z only)
  DOUBLES_EQUAL(100.0, in.x_um, 0.0);
  DOUBLES_EQUAL(-100.0, in.y_um, 0.0);
  DOUBLES_EQUAL(-100.0, in.z_um, 0.0);
  CHECK_EQUAL(2u, rec.merits.size());
  CHECK_EQUAL(2u, rec.xs.size());
  CHECK_EQUAL(0u, r.error_count());
}

TEST(SessionAnalysisInsertion, OpensFromStatusWhenTheCaptureStartsInTheMiddle) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kRecall, 100, 12, 10, 0}, 5 * kMs));
  a.add(encoded(motion(3, MotionPrimitive::kZMinus, proto::MotionPhase::kInsertion, 77), 10 * kMs));
  a.finish();
  CHECK_EQUAL(1u, a.result().insertions.size());
  const Insertion& in = a.result().insertions[0];
  CHECK_FALSE(in.started_by_command);
  STRCMP_EQUAL("status", in.start_reason.c_str());
  STRCMP_EQUAL("unfinished", in.outcome.c_str());
  CHECK_FALSE(in.failed());
  CHECK_EQUAL(1u, in.unacknowledged);
}

TEST(SessionAnalysisInsertion, AFaultAfterTheStopBelongsToTheInsertionAndFailsIt) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kInsert, 0, 0}, 0));
  a.add(encoded(proto::FtStop{0, proto::StopReason::kOverload, proto::FaultCode::kForceOverload, 0}, 100 * kMs));
  a.add(encoded(proto::make_fault(proto::FaultCode::kForceOverload, 2), 101 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kRecall, 0, 0, 0, 0}, 102 * kMs));  // stale
  a.finish();
  const AnalysisResult& r = a.result();
  CHECK_EQUAL(1u, r.insertions.size());
  const Insertion& in = r.insertions[0];
  STRCMP_EQUAL("overload (force overload)", in.outcome.c_str());
  CHECK(in.failed());
  CHECK_EQUAL(1u, in.faults.size());
  CHECK_EQUAL(5u, in.faults[0].code);
  CHECK_EQUAL(0xFF00u, in.faults[0].emcy);
  CHECK_EQUAL(2u, in.faults[0].data);
  STRCMP_EQUAL("force overload", in.faults[0].name.c_str());
  CHECK_EQUAL(1u, r.faults_total);
}

TEST(SessionAnalysisInsertion, AFrameRefusedByItsReceiverDoesNotCount) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  CaptureFrame cmd = encoded(proto::RobotCommand{0, proto::RobotCommandCode::kInsert, 0, 0}, 0);
  cmd.data[0] ^= 0xFF;  // bad CRC: the board refused it
  a.add(cmd);
  a.finish();
  CHECK_EQUAL(0u, a.result().insertions.size());
}

TEST(SessionAnalysisInsertion, ANewCommandSupersedesAnOpenInsertion) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kAcquireKnowledgeBase, 0, 0}, 0));
  a.add(encoded(proto::RobotCommand{1, proto::RobotCommandCode::kInsert, 0, 0}, 50 * kMs));
  a.finish();
  CHECK_EQUAL(2u, a.result().insertions.size());
  STRCMP_EQUAL("acquire", a.result().insertions[0].kind.c_str());
  STRCMP_EQUAL("superseded", a.result().insertions[0].outcome.c_str());
  CHECK_EQUAL(50 * kMs, a.result().insertions[0].end_ns);
}

TEST(SessionAnalysisInsertion, BoardCountsFromFtProgressReplaceTheEkbGrowthAndTheFrameCount) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  using proto::MotionPhase;
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kInsert, 1, 0}, 0));
  // EkbCount stays 40: learning refined categories, the board learned 2 pairs (FT_PROGRESS).
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 0, 12, 40, 0}, 10 * kMs));
  a.add(encoded(proto::FtProgress{0, 0, 0, 0}, 10 * kMs));
  a.add(encoded(motion(0, MotionPrimitive::kXPlus, MotionPhase::kAlignment, 1), 20 * kMs));
  a.add(encoded(proto::RobotMotionAck{1, proto::AckResult::kDone}, 25 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 10, 12, 40, 0}, 110 * kMs));
  a.add(encoded(proto::FtProgress{3, 2, 1, 1}, 110 * kMs));  // one alignment motion missed by the capture
  a.add(encoded(proto::FtStop{0, proto::StopReason::kInsertionComplete, proto::FaultCode::kNone, 3}, 150 * kMs));
  // The pair behind FT_STOP: the final counts, after the insertion closed.
  a.add(encoded(proto::FtStatus{proto::BoardMode::kIdle, proto::Zone::kLearning, 200, 12, 40, 0}, 151 * kMs));
  a.add(encoded(proto::FtProgress{5, 3, 2, 2}, 151 * kMs));
  // An acquisition afterwards: FT_PROGRESS still carries the insertion's counts, it is ignored.
  a.add(encoded(proto::RobotCommand{1, proto::RobotCommandCode::kAcquireKnowledgeBase, 0, 0}, 300 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kAcquiringKnowledgeBase, proto::Zone::kNone, 0, 12, 40, 0}, 310 * kMs));
  a.add(encoded(proto::FtProgress{5, 3, 2, 2}, 310 * kMs));
  a.finish();
  const AnalysisResult& r = a.result();
  CHECK_EQUAL(2u, r.insertions.size());
  const Insertion& in = r.insertions[0];
  STRCMP_EQUAL("complete", in.outcome.c_str());
  CHECK_TRUE(in.have_progress);
  CHECK_EQUAL(2, in.patterns_learned());  // not the EkbCount growth (0)
  CHECK_EQUAL(3u, in.alignment_motions());  // not the one FT_MOTION of phase alignment captured
  CHECK_EQUAL(1u, in.motions_by_phase[0]);
  CHECK_EQUAL(5u, in.board_motions);
  CHECK_EQUAL(2u, in.board_z_minus);
  const Insertion& acq = r.insertions[1];
  STRCMP_EQUAL("acquire", acq.kind.c_str());
  CHECK_FALSE(acq.have_progress);
}

TEST(SessionAnalysisInsertion, AnAcquisitionEndedByItsVersionTwoStopIsComplete) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kAcquireKnowledgeBase, 0, 0}, 0));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kAcquiringKnowledgeBase, proto::Zone::kNone, 0, 0, 0, 0}, 10 * kMs));
  a.add(encoded(motion(0, MotionPrimitive::kXPlus, proto::MotionPhase::kExploration, 1), 20 * kMs));
  a.add(encoded(proto::FtStop{0, proto::StopReason::kAcquisitionComplete, proto::FaultCode::kNone, 1}, 150 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kIdle, proto::Zone::kNone, 0, 12, 12, 0}, 150 * kMs));
  a.finish();
  CHECK_EQUAL(1u, a.result().insertions.size());
  const Insertion& in = a.result().insertions.at(0);
  STRCMP_EQUAL("acquire", in.kind.c_str());
  STRCMP_EQUAL("complete", in.outcome.c_str());
}

TEST(SessionAnalysisInsertion, WithoutFtProgressCountsComeFromEkbAndMotionFrames) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  a.add(encoded(proto::RobotCommand{0, proto::RobotCommandCode::kInsert, 1, 0}, 0));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 0, 12, 40, 0}, 10 * kMs));
  a.add(encoded(motion(0, MotionPrimitive::kXPlus, proto::MotionPhase::kAlignment, 1), 20 * kMs));
  a.add(encoded(proto::FtStatus{proto::BoardMode::kInserting, proto::Zone::kLearning, 10, 12, 44, 0}, 110 * kMs));
  a.add(encoded(proto::FtStop{0, proto::StopReason::kInsertionComplete, proto::FaultCode::kNone, 1}, 150 * kMs));
  a.finish();
  const Insertion& in = a.result().insertions.at(0);
  CHECK_FALSE(in.have_progress);
  CHECK_EQUAL(4, in.patterns_learned());
  CHECK_EQUAL(1u, in.alignment_motions());
}

TEST_GROUP(LatencyStats){};

TEST(LatencyStats, PercentilesAreWithinTheBucketWidth) {
  LatencyStats l;
  for (int i = 1; i <= 1000; ++i) l.add(i * 1e-4);  // 0.1 .. 100 ms
  DOUBLES_EQUAL(0.050, l.percentile(50), 0.050 * 0.03);
  DOUBLES_EQUAL(0.095, l.percentile(95), 0.095 * 0.03);
  DOUBLES_EQUAL(0.1, l.percentile(100), 1e-12);
  DOUBLES_EQUAL(0.0, LatencyStats{}.percentile(50), 0.0);
}

TEST_GROUP(SessionAnalysisBoard) {
  void setup() override { load_dbc(); }
  void teardown() override { free_dbc(); }
};

TEST(SessionAnalysisBoard, AVersionTwoHeartbeatTellsTheStrategyMonitorsAndConfiguration) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  proto::FtHeartbeat h{proto::kNmtOperational, proto::BoardMode::kIdle, 1};
  h.configuration = proto::ConfigurationState::kConfigured;
  h.monitors = 0x01;
  a.add(encoded(h, 0));
  h.strategy = proto::StrategyId::kContactFormation;
  a.add(encoded(h, 100 * kMs));
  a.finish();
  const BoardAnnouncement& b = a.result().board;
  CHECK_EQUAL(2, b.protocol_version);
  STRCMP_EQUAL("contact formation", b.strategy.c_str());
  CHECK_EQUAL(1, b.monitors);
  STRCMP_EQUAL("configured", b.configuration.c_str());
  CHECK_EQUAL(1u, b.strategy_changes);
}

TEST(SessionAnalysisBoard, AFourByteHeartbeatIsAVersionOneBoardAndNoError) {
  SessionAnalysis a(protocol_dbc(), AnalysisOptions{});
  proto::FtHeartbeat h{proto::kNmtOperational, proto::BoardMode::kIdle, 1};
  h.protocol_version = 1;
  a.add(encoded(h, 0));
  a.finish();
  CHECK_EQUAL(1, a.result().board.protocol_version);
  CHECK_TRUE(a.result().board.strategy.empty());
  CHECK_EQUAL(0u, a.result().error_count());
}
