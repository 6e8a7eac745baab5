// firmware/app: the whole core over CAN — task table, boot (GVN-PKB), insertion, acquisition and the
// safety paths, against a scripted robot on a CanBusSpy and a scripted gauge front end.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "app/application.hpp"
#include "app/stored_configuration.hpp"
#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "doubles/can_bus_spy.hpp"
#include "firmware/som/board_map.hpp"
#include "doubles/fake_clock.hpp"
#include "firmware/skill/fake_cell.hpp"
#include "platform/ram_flash.hpp"
#include "proto/messages.hpp"
#include "proto/fault_wire.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

struct ConsoleCapture final : SerialPort {
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    text.append(reinterpret_cast<const char*>(data), len);
    return len;
  }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }
  std::string text;
};

// Gauge counts of the cell's wrench on the development calibration (1 mN, 0.1 mN·m per count).
struct CellFrontEnd final : FtFrontEnd {
  const Clock& clock;
  const test::CellModel& cell;
  std::uint64_t next_us = 0;
  std::uint32_t sequence = 0;
  bool stalled = false;
  CellFrontEnd(const Clock& c, const test::CellModel& m) : clock(c), cell(m) {}
  bool data_ready() const override { return !stalled && clock.now_us() >= next_us; }
  Status read(RawGaugeSample& out) override {
    if (!data_ready()) return Status::kEmpty;
    double f[3], m[3];
    cell.wrench(f, m);
    out = RawGaugeSample{};
    out.timestamp_us = clock.now_us();
    out.channels = 6;
    for (int i = 0; i < 3; ++i) {
      out.counts[i] = static_cast<std::int32_t>(std::lround(f[i] * 1000.0));
      out.counts[3 + i] = static_cast<std::int32_t>(std::lround(m[i] * 10000.0));
    }
    out.sequence = sequence++;
    next_us = clock.now_us() + 1000;
    return Status::kOk;
  }
};

// The robot controller: heartbeat every 20 ms, executes FT_MOTION at once and acknowledges it
// 2 ms later, stops on FT_STOP.
struct ScriptedRobot {
  test::CanBusSpy& bus;
  test::CellModel& cell;
  std::size_t seen = 0;
  bool heartbeat = true;
  std::uint8_t alive = 0;
  std::uint8_t command_counter = 0;
  std::uint64_t next_heartbeat_us = 0;
  bool ack_due = false;
  std::uint16_t ack_sequence = 0;
  std::uint64_t ack_at_us = 0;
  std::vector<proto::FtMotion> motions;
  std::vector<proto::FtStop> stops;
  std::vector<proto::FtFault> faults;
  std::vector<proto::FtStatus> statuses;
  std::vector<proto::FtProgress> progresses;
  std::vector<proto::FtHeartbeat> heartbeats;
  std::vector<proto::FtTransfer> transfers;
  std::vector<proto::FtIdentity> identities;
  std::vector<proto::FtProgress> progresses_after_stop;  // FT_PROGRESS frames after the first FT_STOP
  std::size_t status_not_followed_by_progress = 0;
  std::size_t motions_after_stop = 0;  // FT_MOTION frames sent after the first FT_STOP

  ScriptedRobot(test::CanBusSpy& b, test::CellModel& c) : bus(b), cell(c) {}

  void send_command(proto::RobotCommandCode code, std::uint64_t now, std::uint8_t option = 0, std::uint32_t arg = 0) {
    proto::RobotCommand c{command_counter, code, option, arg};
    command_counter = static_cast<std::uint8_t>((command_counter + 1) % 15);
    CanFrame f;
    CHECK_TRUE(ok(proto::encode(c, proto::kDefaultNodeId, f)));
    bus.inject(f, now);
  }

  void tick(std::uint64_t now) {
    if (heartbeat && now >= next_heartbeat_us) {
      CanFrame f;
      CHECK_TRUE(ok(proto::encode(proto::RobotHeartbeat{1, alive++}, proto::kDefaultNodeId, f)));
      bus.inject(f, now);
      next_heartbeat_us = now + 20000;
    }
    for (; seen < bus.sent.size(); ++seen) {
      proto::AnyMessage m;
      if (proto::decode_any(bus.sent[seen], proto::kDefaultNodeId, m) != proto::DecodeResult::kOk) continue;
      if (m.kind == proto::MessageKind::kFtMotion && !stops.empty()) ++motions_after_stop;
      if (m.kind == proto::MessageKind::kFtMotion) {
        const bool retry = !motions.empty() && motions.back().sequence == m.motion.sequence;
        if (!retry) {
          motions.push_back(m.motion);
          cell.apply(m.motion.primitive, m.motion.step);
        }
        ack_due = true;
        ack_sequence = m.motion.sequence;
        ack_at_us = now + 2000;
      } else if (m.kind == proto::MessageKind::kFtStop) {
        stops.push_back(m.stop);
        ack_due = false;
      } else if (m.kind == proto::MessageKind::kFtFault) {
        faults.push_back(m.fault);
      } else if (m.kind == proto::MessageKind::kFtStatus) {
        statuses.push_back(m.status);
        proto::AnyMessage next{};
        const bool followed =
            seen + 1 < bus.sent.size() &&
            proto::decode_any(bus.sent[seen + 1], proto::kDefaultNodeId, next) == proto::DecodeResult::kOk &&
            next.kind == proto::MessageKind::kFtProgress;
        if (!followed) ++status_not_followed_by_progress;
      } else if (m.kind == proto::MessageKind::kFtHeartbeat) {
        heartbeats.push_back(m.heartbeat);
      } else if (m.kind == proto::MessageKind::kFtTransfer) {
        transfers.push_back(m.transfer);
      } else if (m.kind == proto::MessageKind::kFtIdentity) {
        identities.push_back(m.identity);
      } else if (m.kind == proto::MessageKind::kFtProgress) {
        progresses.push_back(m.progress);
        if (!stops.empty()) progresses_after_stop.push_back(m.progress);
      }
    }
    if (ack_due && now >= ack_at_us) {
      CanFrame f;
      CHECK_TRUE(ok(proto::encode(proto::RobotMotionAck{ack_sequence, proto::AckResult::kDone}, proto::kDefaultNodeId, f)));
      bus.inject(f, now);
      ack_due = false;
    }
  }
};

struct Cell {
  test::FakeClock clock;
  ConsoleCapture console;
  test::CanBusSpy bus;
  // A NOR-flash partition in RAM (platform RamFlash: erase to 0xFF, program clears bits) over
  // bytes a test may corrupt directly.
  std::vector<std::uint8_t> storage_bytes = std::vector<std::uint8_t>(64 * 1024, 0xFF);
  RamFlash storage{storage_bytes.data(), 4, 16 * 1024, 4};
  test::CellModel model;
  CellFrontEnd front_end{clock, model};
  ScriptedRobot robot{bus, model};
  ApplicationConfig config;

  Cell() {
    config.report_to_console = false;
    model.x_um = 0;
    model.z_um = 500;
  }

  // Run the application and the robot in 1 ms steps until `until_us` or the predicate holds.
  template <typename Pred>
  void run(Application& app, std::uint64_t until_us, Pred done) {
    while (clock.now_us() < until_us) {
      robot.tick(clock.now_us());
      while (app.step()) {
      }
      if (done()) return;
      clock.set_us(app.next_release_us());
    }
  }
  void run(Application& app, std::uint64_t until_us) {
    run(app, until_us, [] { return false; });
  }
};

}  // namespace

TEST_GROUP(Application){Cell cell;};

TEST(Application, RunsItsTasksAtTheirPeriodsAndReportsCounters) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.robot.heartbeat = false;
  while (cell.clock.now_us() < 1000000) {
    if (!app.step()) cell.clock.set_us(app.next_release_us());
  }
  CHECK_EQUAL(1000u, app.scheduler().status(0).runs);
  CHECK_EQUAL(Application::kFtRateHz, app.scheduler().status(1).runs);
  CHECK_EQUAL(1000u, app.scheduler().status(2).runs);
  CHECK_EQUAL(100u, app.scheduler().status(3).runs);
  CHECK_EQUAL(10u, app.heartbeats());
  CHECK_TRUE(cell.console.text.empty());  // periodic report off

  app.write_report();
  CHECK_TRUE(cell.console.text.find("task safety runs=1000 overruns=0 skipped=0") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("task heartbeat runs=10 ") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("uptime_ms=1000 ") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("skill mode=idle ") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("kb entries=16 kind=given") != std::string::npos);
}

TEST(Application, SafetyTaskIsTheMostUrgent) {
  for (std::size_t i = 1; i < Application::kTaskCount; ++i) {
    CHECK_TRUE(Application::kTaskSpecs[i].priority > Application::kTaskSpecs[0].priority);
  }
  STRCMP_EQUAL("safety", Application::kTaskSpecs[0].name);
}

TEST(Application, BootsWithTheGivenPkbPretrainedWhenStorageIsBlank) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(app.nnc().boot_report().given_pkb);
  CHECK_FALSE(app.boot().loaded_image);
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());
  CHECK_EQUAL(32u, app.nnc().boot_report().pretrained_pairs);  // 16 pairs x 2 epochs (seed 000)
  CHECK_TRUE(app.nnc().network().categories_a() >= 12);
  CHECK_TRUE(ok(app.boot().ft_config));
}

TEST(Application, RefusedFtConfigurationIsASensorFault) {
  cell.config.ft.calibration.channels = 3;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(ok(app.boot().ft_config));
  cell.run(app, 20000);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kFault), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kSensorFault), static_cast<int>(app.nnc().controller().status().fault));
  CHECK_FALSE(cell.robot.faults.empty());
}

TEST(Application, InsertsOverCanAndEndsWithInsertionComplete) {
  cell.model.x_um = -300;
  // Normalised to the largest contact force this cell shows at the hole (seed 000 §4.2.1, as
  // `ftskill sim --full-scale 2,0.04` does): its chamfer presses 2 N at the first 0.1 mm. At the
  // 40 N default such a contact reads as zero on every axis, which the GVN-PKB's free-space entry
  // (Z-) answers: the peg would press 20 N before any component reached the given patterns.
  for (int i = 0; i < 3; ++i) cell.config.ft.normalisation.full_scale[i] = 2.0f;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);  // tare (256 samples) and heartbeat supervision armed
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, 60000000, [&] { return app.nnc().controller().status().mode == skill::Mode::kDone; });
  cell.run(app, cell.clock.now_us() + 200000);
  const skill::ControllerStatus& s = app.nnc().controller().status();
  CHECK_EQUAL(static_cast<int>(skill::Mode::kDone), static_cast<int>(s.mode));
  // 141 Z- went out: the one that met the chamfer pressed and moved nothing, so the end condition
  // counted the other 140. The three X+ are the cell's 0.3 mm offset.
  CHECK_EQUAL(140u, s.z_minus_progress);
  CHECK_EQUAL(141u, s.z_minus_motions);
  CHECK_EQUAL(3u, s.alignment_motions);
  CHECK_EQUAL(0u, s.recurrences);
  CHECK_EQUAL(static_cast<std::size_t>(s.motions), cell.robot.motions.size());
  DOUBLES_EQUAL(0.0, cell.model.x_um, 50.0);
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::StopReason::kInsertionComplete), static_cast<int>(cell.robot.stops[0].reason));
  CHECK_TRUE(cell.robot.faults.empty());
  // Status frames told the robot what was going on.
  bool saw_inserting = false;
  for (const auto& st : cell.robot.statuses) saw_inserting = saw_inserting || st.mode == proto::BoardMode::kInserting;
  CHECK_TRUE(saw_inserting);
  CHECK_EQUAL(200, cell.robot.statuses.back().progress_half_percent);
  // Every FT_STATUS came with its FT_PROGRESS, and the pair right behind FT_STOP carried the final
  // counts of the insertion (seed 000 §3: motions, alignment motions, patterns learned; FT_PROGRESS in docs/can-protocol.md).
  CHECK_FALSE(cell.robot.progresses.empty());
  CHECK_EQUAL(0u, cell.robot.status_not_followed_by_progress);
  CHECK_FALSE(cell.robot.progresses_after_stop.empty());
  const proto::FtProgress& last = cell.robot.progresses_after_stop.front();
  CHECK_EQUAL(cell.robot.motions.size(), static_cast<std::size_t>(last.motions));
  CHECK_EQUAL(s.alignment_motions, last.alignment_motions);
  CHECK_EQUAL(s.patterns_learned, last.patterns_learned);
  CHECK_EQUAL(141u, last.z_minus_motions);
  std::size_t alignment_frames = 0;
  for (const auto& m : cell.robot.motions) alignment_frames += m.phase == proto::MotionPhase::kAlignment ? 1 : 0;
  CHECK_EQUAL(alignment_frames, static_cast<std::size_t>(last.alignment_motions));
}

TEST(Application, InsertArgumentSetsTheDepth) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us(), 0, 1050);  // 1.05 mm
  cell.run(app, 60000000, [&] { return app.nnc().controller().status().mode == skill::Mode::kDone; });
  CHECK_EQUAL(11u, app.nnc().controller().status().z_minus_motions);
}

TEST(Application, LostRobotHeartbeatStopsMotionOutput) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 300000);
  const std::size_t motions = cell.robot.motions.size();
  CHECK_TRUE(motions > 0);
  cell.robot.heartbeat = false;
  cell.run(app, cell.clock.now_us() + 1000000);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kFault), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kHeartbeatLost), static_cast<int>(app.nnc().controller().status().fault));
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::StopReason::kHeartbeatLost), static_cast<int>(cell.robot.stops[0].reason));
  CHECK_EQUAL(0u, cell.robot.motions_after_stop);
  const std::size_t after = cell.robot.motions.size();
  cell.run(app, cell.clock.now_us() + 1000000);
  CHECK_EQUAL(after, cell.robot.motions.size());
}

TEST(Application, OverLimitForceSendsStopAndFaultThenSilence) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 200000);
  cell.model.extra_fz_N = 45;
  cell.run(app, cell.clock.now_us() + 50000);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kErrorRecovery), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::StopReason::kOverload), static_cast<int>(cell.robot.stops[0].reason));
  CHECK_EQUAL(1u, cell.robot.faults.size());
  CHECK_EQUAL(static_cast<int>(proto::FaultCode::kForceOverload), static_cast<int>(cell.robot.faults[0].fault_code));
  const std::size_t motions = cell.robot.motions.size();
  cell.run(app, cell.clock.now_us() + 500000);
  CHECK_EQUAL(motions, cell.robot.motions.size());
  CHECK_EQUAL(0u, cell.robot.motions_after_stop);
  CHECK_EQUAL(1u, cell.robot.faults.size());
  // Reposition: the insertion resumes.
  cell.model.extra_fz_N = 0;
  cell.run(app, cell.clock.now_us() + 100000);  // the filtered wrench settles first
  cell.robot.send_command(proto::RobotCommandCode::kRepositionDone, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kInsertion), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_TRUE(cell.robot.motions.size() > motions);
}

TEST(Application, StalledSensorIsASensorFault) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 100000);
  cell.front_end.stalled = true;
  cell.run(app, cell.clock.now_us() + 100000);
  CHECK_EQUAL(static_cast<int>(Fault::kSensorFault), static_cast<int>(app.nnc().controller().status().fault));
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::StopReason::kSensorFault), static_cast<int>(cell.robot.stops[0].reason));
}

TEST(Application, AcquiresTheKnowledgeBaseOverCanAndRetrainsTheNetwork) {
  cell.model.hole_depth_um = 2000;
  cell.model.k_rot_Nm_per_um = 0.004;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kAcquireKnowledgeBase, cell.clock.now_us());
  cell.run(app, 300000000, [&] { return app.nnc().controller().status().mode != skill::Mode::kAcquisition &&
                                        cell.clock.now_us() > 500000; });
  const skill::ControllerStatus& s = app.nnc().controller().status();
  CHECK_EQUAL(static_cast<int>(skill::Mode::kDone), static_cast<int>(s.mode));
  CHECK_EQUAL(static_cast<int>(kb::Kind::kAcquired), static_cast<int>(app.nnc().knowledge_base().kind()));
  CHECK_EQUAL(static_cast<std::size_t>(s.acquired_pairs), app.nnc().knowledge_base().size());
  CHECK_TRUE(app.nnc().knowledge_base().size() >= 6);
  for (const auto& m : cell.robot.motions) CHECK_EQUAL(static_cast<int>(proto::MotionPhase::kExploration), static_cast<int>(m.phase));
  DOUBLES_EQUAL(0.0, cell.model.x_um, 1e-9);
  DOUBLES_EQUAL(500.0, cell.model.z_um, 1e-9);
  CHECK_TRUE(app.nnc().network().categories_a() >= 1);
  CHECK_TRUE(cell.robot.faults.empty());
}

TEST(Application, SameInputsGiveTheSameFramesByteForByte) {
  std::vector<CanFrame> first;
  for (int run = 0; run < 2; ++run) {
    Cell c;
    c.model.x_um = -300;
    Application app(c.clock, c.console, nullptr, c.bus, c.front_end, c.storage, c.config);
    c.run(app, 400000);
    c.robot.send_command(proto::RobotCommandCode::kInsert, c.clock.now_us());
    c.run(app, 3000000);
    if (run == 0) {
      first = c.bus.sent;
    } else {
      CHECK_EQUAL(first.size(), c.bus.sent.size());
      for (std::size_t i = 0; i < first.size(); ++i) CHECK_TRUE(first[i] == c.bus.sent[i]);
    }
  }
  CHECK_TRUE(first.size() > 100);
}

TEST(Application, SavesWhatItLearnedAndTheNextBootLoadsIt) {
  cell.model.x_um = -300;
  std::size_t kb_entries = 0;
  std::uint16_t categories = 0;
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 400000);
    cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
    cell.run(app, 60000000, [&] { return app.nnc().controller().status().mode == skill::Mode::kDone; });
    CHECK_EQUAL(0u, app.counters().saves);  // never while moving
    cell.run(app, cell.clock.now_us() + 300000);
    CHECK_TRUE(app.nnc().controller().status().patterns_learned_total >= 1);
    CHECK_EQUAL(1u, app.counters().saves);
    CHECK_EQUAL(0u, app.counters().save_failures);
    CHECK_EQUAL(static_cast<int>(kb::Kind::kEnhanced), static_cast<int>(app.nnc().knowledge_base().kind()));
    kb_entries = app.nnc().knowledge_base().size();
    categories = app.nnc().network().categories_a();
    CHECK_EQUAL(17u, kb_entries);  // the GVN-PKB plus the learned pair: the EKB
  }
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(again.boot().loaded_image);
  CHECK_FALSE(again.nnc().boot_report().given_pkb);
  CHECK_EQUAL(kb_entries, again.nnc().knowledge_base().size());
  CHECK_EQUAL(categories, again.nnc().network().categories_a());
  CHECK_EQUAL(static_cast<int>(kb::Kind::kEnhanced), static_cast<int>(again.nnc().knowledge_base().kind()));
}

TEST(Application, CorruptImageFallsBackToTheGivenPkb) {
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 400000);
    cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
    cell.run(app, cell.clock.now_us() + 300000);
    CHECK_EQUAL(1u, app.counters().saves);
  }
  // Damage every byte of both slots' payload area a little: no valid image remains.
  for (std::size_t i = 40; i < cell.storage_bytes.size(); i += 4096) cell.storage_bytes[i] ^= 0x01;
  for (std::size_t s = 0; s < 2; ++s) cell.storage_bytes[s * cell.storage_bytes.size() / 2 + 33] ^= 0x10;
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(again.boot().loaded_image);
  CHECK_TRUE(again.nnc().boot_report().given_pkb);
  CHECK_EQUAL(16u, again.nnc().knowledge_base().size());
}

namespace {
// A three-entry acquired base (chamferless source, so it cannot be mistaken for the GVN-PKB).
kb::KnowledgeBase three_entry_base() {
  kb::KnowledgeBase base(kb::Kind::kAcquired, kb::Source::kChamferlessRules);
  const Unorm h = kUnormHalf, one = kUnormOne;
  CHECK_TRUE(ok(base.add({one, h, one, h, one, h}, MotionPrimitive::kXPlus)));
  CHECK_TRUE(ok(base.add({h, h, one, h, h, one}, MotionPrimitive::kRzPlus)));
  CHECK_TRUE(ok(base.add({h, h, h, h, h, h}, MotionPrimitive::kZMinus)));
  return base;
}
}  // namespace

TEST(Application, BootsFromAProvisionedKbAndPretrainsOnIt) {
  const kb::KnowledgeBase base = three_entry_base();
  CHECK_TRUE(ok(nnc::write_kb_provisioning_image(cell.storage, base)));
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(app.boot().loaded_image);
  CHECK_TRUE(app.nnc().boot_report().provisioned);
  CHECK_FALSE(app.nnc().boot_report().given_pkb);
  CHECK_EQUAL(6u, app.nnc().boot_report().pretrained_pairs);  // 3 pairs x 2 epochs
  CHECK_EQUAL(3u, app.nnc().knowledge_base().size());
  CHECK_EQUAL(static_cast<int>(kb::Kind::kAcquired), static_cast<int>(app.nnc().knowledge_base().kind()));
  CHECK_EQUAL(static_cast<int>(kb::Source::kChamferlessRules), static_cast<int>(app.nnc().knowledge_base().source()));
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kRzPlus), static_cast<int>(app.nnc().knowledge_base().entry(1).motion));
  CHECK_EQUAL(3u, app.nnc().network().categories_a());  // one category a distinct pattern
}

TEST(Application, AProvisionedBoardSavesTheFullLayoutAndBootsFromItNext) {
  CHECK_TRUE(ok(nnc::write_kb_provisioning_image(cell.storage, three_entry_base())));
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 400000);
    cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
    cell.run(app, cell.clock.now_us() + 300000);
    CHECK_EQUAL(1u, app.counters().saves);
  }
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(again.boot().loaded_image);
  CHECK_FALSE(again.nnc().boot_report().provisioned);  // the saved image (KB + weights) is the newer one
  CHECK_EQUAL(0u, again.nnc().knowledge_base().size());
}

TEST(Application, AProvisioningImageWithABadKbFallsBackToTheGivenPkb) {
  // A valid store image (CRC right) of the provisioning layout whose KB image is not one.
  persist::FlashImageStore store(cell.storage);
  (void)store.mount();
  CHECK_TRUE(ok(store.save(nnc::kPersistLayoutKbOnly, [](persist::ImageWriter& w) {
    std::uint8_t payload[8] = {4, 0, 0, 0, 'F', 'T', 'K', 'X'};
    return w.write(payload, sizeof payload);
  })));
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(app.boot().loaded_image);
  CHECK_FALSE(app.nnc().boot_report().provisioned);
  CHECK_TRUE(app.nnc().boot_report().given_pkb);
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());
}

TEST(Application, AProvisioningImageWithTrailingBytesIsRefused) {
  const kb::KnowledgeBase base = three_entry_base();
  std::uint8_t image[kb::kMaxImageSize];
  const Result<std::size_t> n = base.serialise(image, sizeof image);
  CHECK_TRUE(n.ok());
  persist::FlashImageStore store(cell.storage);
  (void)store.mount();
  CHECK_TRUE(ok(store.save(nnc::kPersistLayoutKbOnly, [&](persist::ImageWriter& w) {
    std::uint8_t length[4];
    put_le32(length, static_cast<std::uint32_t>(n.value()));
    Status s = w.write(length, sizeof length);
    if (ok(s)) s = w.write(image, n.value());
    const std::uint8_t extra[4] = {1, 2, 3, 4};
    return ok(s) ? w.write(extra, sizeof extra) : s;
  })));
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(app.boot().loaded_image);
  CHECK_TRUE(app.nnc().boot_report().given_pkb);
}

// ---- the composition: monitors beside the strategy, and another strategy selected ---------------

namespace {

// A monitor that records what it sees; it vetoes learning from every sample when told to, and asks
// for a stop for `stop` from the `stop_after`-th sample on.
struct RecordingMonitor final : Monitor {
  std::uint32_t percepts = 0;
  std::uint32_t vetoed_seen = 0;  // samples that already carried a veto when they reached it
  std::vector<CompletedStep> steps;
  bool veto = false;
  Fault stop = Fault::kNone;
  std::uint32_t stop_after = 0;
  std::uint32_t reports_queued = 0;
  bool report_pending = false;

  MonitorVerdict on_percept(const Percept& p) override {
    ++percepts;
    if (p.learning_vetoed) ++vetoed_seen;
    if (percepts % 100 == 0) report_pending = true;
    MonitorVerdict v;
    v.veto_learning = veto;
    if (stop != Fault::kNone && percepts >= stop_after) v.stop = stop;
    return v;
  }
  void on_step(const CompletedStep& s) override { steps.push_back(s); }
  bool take_report(MonitorReport& out) override {
    if (!report_pending) return false;
    report_pending = false;
    ++reports_queued;
    out = MonitorReport{};
    out.unit = static_cast<std::uint16_t>(percepts);
    return true;
  }
  bool write_report_line(std::size_t line, TextWriter& w) const override {
    if (line != 0) return false;
    w.str("monitor recording percepts=").u64(percepts).ch('\n');
    return true;
  }
};

// A strategy that, once started, asks for one X+ of 100 um, then a velocity reference; it records
// what the board told it.
struct ScriptedStrategy final : Strategy {
  Activity activity = Activity::kIdle;
  std::vector<Request> queued;
  std::vector<Fault> faults;
  std::vector<RobotState> robot_states;
  std::uint32_t percepts = 0;
  std::uint32_t motions_done = 0;

  Status on_command(const Command& c, std::uint64_t) override {
    if (c.kind != CommandKind::kStart || activity != Activity::kIdle) return Status::kRefused;
    activity = Activity::kInserting;
    Request r;
    r.kind = RequestKind::kMotion;
    r.primitive = MotionPrimitive::kXPlus;
    r.amount = 100;
    r.phase = MotionPhase::kAlignment;
    queued.push_back(r);
    return Status::kOk;
  }
  void on_motion_done(std::uint64_t) override {
    ++motions_done;
    Request r;
    r.kind = RequestKind::kVelocity;
    r.velocity.linear_um_s[2] = -500;
    queued.push_back(r);
  }
  void on_robot_state(RobotState s, std::uint64_t) override { robot_states.push_back(s); }
  void on_fault(Fault cause, std::uint64_t) override {
    faults.push_back(cause);
    activity = Activity::kFault;
    Request stop;
    stop.kind = RequestKind::kStop;
    stop.fault = cause;
    queued.push_back(stop);
  }
  void on_percept(const Percept&) override { ++percepts; }
  void on_tick(std::uint64_t) override {}
  bool take_request(Request& out) override {
    if (queued.empty()) return false;
    out = queued.front();
    queued.erase(queued.begin());
    return true;
  }
  StrategyStatus status() const override {
    StrategyStatus s;
    s.activity = activity;
    s.fault = faults.empty() ? Fault::kNone : faults.back();
    return s;
  }
  bool write_report_line(std::size_t line, TextWriter& w) const override {
    if (line != 0) return false;
    w.str("scripted percepts=").u64(percepts).ch('\n');
    return true;
  }
};

}  // namespace

TEST(Application, MonitorsSeeEverySampleAndEveryAcknowledgedStepAndReport) {
  RecordingMonitor a;
  RecordingMonitor b;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(ok(app.attach(a)));
  CHECK_TRUE(ok(app.attach(b)));
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_TRUE(a.percepts > 0);
  CHECK_EQUAL(app.counters().percepts, a.percepts);
  CHECK_EQUAL(app.counters().percepts, b.percepts);
  // Every motion the robot acknowledged reached the monitors as a step, in order, as requested.
  CHECK_TRUE(a.steps.size() >= 2);
  CHECK_TRUE(cell.robot.motions.size() - a.steps.size() <= 1);  // the last may still be in flight
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    CHECK_EQUAL(static_cast<int>(cell.robot.motions[i].primitive), static_cast<int>(a.steps[i].primitive));
    CHECK_EQUAL(static_cast<int>(cell.robot.motions[i].phase), static_cast<int>(a.steps[i].phase));
    CHECK_EQUAL(static_cast<std::int32_t>(cell.robot.motions[i].step), a.steps[i].amount);
  }
  CHECK_EQUAL(a.reports_queued + b.reports_queued, app.counters().monitor_reports);
  CHECK_TRUE(a.reports_queued > 0);
  app.write_report();
  CHECK_TRUE(cell.console.text.find("skill mode=insertion ") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("monitor recording percepts=") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("store saves=0 save_failures=0 loaded=0 erases=0 records=0\n") != std::string::npos);
}

TEST(Application, AttachIsBoundedByTheMonitorCapacity) {
  RecordingMonitor m[Application::kMaxMonitors + 1];
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  for (std::size_t i = 0; i < Application::kMaxMonitors; ++i) CHECK_TRUE(ok(app.attach(m[i])));
  CHECK_TRUE(app.attach(m[Application::kMaxMonitors]) == Status::kFull);
  cell.run(app, 100000);
  CHECK_EQUAL(0u, m[Application::kMaxMonitors].percepts);
}

TEST(Application, AMonitorsVetoKeepsTheNncFromLearningAndMovesNothingElse) {
  cell.model.x_um = -300;
  RecordingMonitor veto;
  veto.veto = true;
  RecordingMonitor after;  // attached second: sees the first one's veto on the sample
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(ok(app.attach(veto)));
  CHECK_TRUE(ok(app.attach(after)));
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, 60000000, [&] { return app.nnc().controller().status().mode == skill::Mode::kDone; });
  const skill::ControllerStatus& s = app.nnc().controller().status();
  CHECK_EQUAL(static_cast<int>(skill::Mode::kDone), static_cast<int>(s.mode));
  // Without the monitor this insertion learns (SavesWhatItLearnedAndTheNextBootLoadsIt).
  CHECK_EQUAL(0u, s.patterns_learned_total);
  CHECK_TRUE(s.learn_vetoed >= 1);
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());
  CHECK_EQUAL(app.counters().percepts, app.counters().monitor_vetoes);
  CHECK_EQUAL(after.percepts, after.vetoed_seen);
}

TEST(Application, AMonitorsStopStopsMotionBeforeTheSampleReachesTheStrategy) {
  RecordingMonitor m;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(ok(app.attach(m)));
  cell.run(app, 400000);
  m.stop = Fault::kSensorFault;
  m.stop_after = m.percepts + 150;  // 150 ms into the insertion
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 600000);
  CHECK_FALSE(cell.robot.motions.empty());
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::on_the_wire(Fault::kSensorFault).stop), static_cast<int>(cell.robot.stops[0].reason));
  CHECK_EQUAL(0u, cell.robot.motions_after_stop);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kFault), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_EQUAL(static_cast<int>(Fault::kSensorFault), static_cast<int>(app.nnc().controller().status().fault));
  CHECK_TRUE(app.counters().monitor_stops >= 1);
}

TEST(Application, ASelectedStrategyRunsItsMotionsGoOutAndUnsupportedRequestsAreRefused) {
  ScriptedStrategy scripted;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(ok(app.select(scripted, proto::StrategyId::kContactFormation)));
  cell.run(app, 400000);
  CHECK_TRUE(scripted.percepts > 0);
  CHECK_EQUAL(app.counters().percepts, scripted.percepts);
  CHECK_EQUAL(1u, scripted.robot_states.size());  // the scripted robot's heartbeat: ready
  CHECK_EQUAL(static_cast<int>(RobotState::kReady), static_cast<int>(scripted.robot_states[0]));
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 100000);
  CHECK_EQUAL(1u, cell.robot.motions.size());
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kXPlus), static_cast<int>(cell.robot.motions[0].primitive));
  CHECK_EQUAL(100, cell.robot.motions[0].step);
  CHECK_EQUAL(1u, scripted.motions_done);
  // The velocity reference has no frame yet: refused, and the strategy told as for a refused motion.
  CHECK_EQUAL(1u, app.counters().requests_refused);
  CHECK_EQUAL(1u, scripted.faults.size());
  CHECK_EQUAL(static_cast<int>(Fault::kLinkFault), static_cast<int>(scripted.faults[0]));
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_EQUAL(static_cast<int>(proto::BoardMode::kFault), static_cast<int>(cell.robot.statuses.back().mode));
  app.write_report();
  CHECK_TRUE(cell.console.text.find("scripted percepts=") != std::string::npos);
  CHECK_TRUE(cell.console.text.find("skill mode=") == std::string::npos);  // the NNC does not run
}

TEST(Application, AnotherStrategyIsNotSelectedWhileTheCurrentOneMoves) {
  ScriptedStrategy scripted;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 50000);
  CHECK_TRUE(app.select(scripted, proto::StrategyId::kContactFormation) == Status::kRefused);
  cell.run(app, cell.clock.now_us() + 50000);
  CHECK_EQUAL(0u, scripted.percepts);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kInsertion), static_cast<int>(app.nnc().controller().status().mode));
}

TEST(Application, TheRobotSelectsAnOfferedStrategyAndTheHeartbeatSaysWhichInVersionTwo) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  CHECK_FALSE(cell.robot.heartbeats.empty());
  const proto::FtHeartbeat& h = cell.robot.heartbeats.back();
  CHECK_EQUAL(proto::kProtocolVersion, h.protocol_version);
  CHECK_TRUE(h.strategy == proto::StrategyId::kNeuralNetwork);
  CHECK_EQUAL(0, h.monitors);
  CHECK_TRUE(h.configuration == proto::ConfigurationState::kDevelopmentDefaults);
  // A strategy this board does not offer is refused; the one it offers is selected (idle).
  cell.robot.send_command(proto::RobotCommandCode::kSelectStrategy, cell.clock.now_us(),
                          static_cast<std::uint8_t>(proto::StrategyId::kContactFormation));
  cell.run(app, cell.clock.now_us() + 20000);
  CHECK_EQUAL(1u, app.counters().commands_refused);
  cell.robot.send_command(proto::RobotCommandCode::kSelectStrategy, cell.clock.now_us(),
                          static_cast<std::uint8_t>(proto::StrategyId::kNeuralNetwork));
  cell.run(app, cell.clock.now_us() + 20000);
  CHECK_EQUAL(1u, app.counters().commands_refused);
  // Not while it moves the robot.
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 50000);
  cell.robot.send_command(proto::RobotCommandCode::kSelectStrategy, cell.clock.now_us(), 0);
  cell.run(app, cell.clock.now_us() + 20000);
  CHECK_EQUAL(2u, app.counters().commands_refused);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kInsertion), static_cast<int>(app.nnc().controller().status().mode));
  // A monitor this board does not have (bit 1, the quality evaluator) is refused.
  cell.robot.send_command(proto::RobotCommandCode::kMonitors, cell.clock.now_us(), 2);
  cell.run(app, cell.clock.now_us() + 20000);
  CHECK_EQUAL(3u, app.counters().commands_refused);
}

// ---- the record store: every image kind, and the first firmware's two-slot image ----------------

namespace {

// A board that boots, clears its KB and saves that: an empty KB as its knowledge record.
void save_an_empty_knowledge_base(Cell& cell) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_EQUAL(1u, app.counters().saves);
}

}  // namespace

TEST(Application, TheFirstFirmwaresTwoSlotImageBootsAndBecomesARecordAtTheFirstIdlePersist) {
  const kb::KnowledgeBase base = three_entry_base();
  std::uint8_t image[kb::kMaxImageSize];
  const Result<std::size_t> n = base.serialise(image, sizeof image);
  CHECK_TRUE(n.ok());
  {
    persist::FlashImageStore legacy(cell.storage);  // what the first firmware's flashing wrote
    (void)legacy.mount();
    CHECK_TRUE(ok(legacy.save(nnc::kPersistLayoutKbOnly, [&](persist::ImageWriter& w) {
      std::uint8_t length[4];
      put_le32(length, static_cast<std::uint32_t>(n.value()));
      const Status s = w.write(length, sizeof length);
      return ok(s) ? w.write(image, n.value()) : s;
    })));
  }
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    CHECK_TRUE(app.boot().loaded_image);
    CHECK_TRUE(app.boot().legacy_image);
    CHECK_TRUE(app.nnc().boot_report().provisioned);
    CHECK_EQUAL(3u, app.nnc().knowledge_base().size());
    cell.run(app, 300000);
    CHECK_EQUAL(1u, app.counters().saves);  // migrated while nothing moves
  }
  persist::RecordStore records(cell.storage);
  CHECK_TRUE(ok(records.mount()));
  CHECK_TRUE(records.has(persist::kKindKnowledge));
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(again.boot().loaded_image);
  CHECK_FALSE(again.boot().legacy_image);
  CHECK_FALSE(again.nnc().boot_report().provisioned);  // the record holds KB and weights
  CHECK_EQUAL(3u, again.nnc().knowledge_base().size());
}

TEST(Application, AProvisioningRecordNewerThanTheKnowledgeRecordWins) {
  save_an_empty_knowledge_base(cell);
  CHECK_TRUE(ok(nnc::write_kb_provisioning_image(cell.storage, three_entry_base())));  // flashed later
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(again.boot().loaded_image);
  CHECK_TRUE(again.nnc().boot_report().provisioned);
  CHECK_EQUAL(3u, again.nnc().knowledge_base().size());
}

TEST(Application, KnowledgeRecordsThatNoLongerCheckSetTheKnowledgeBaseCorruptBit) {
  save_an_empty_knowledge_base(cell);
  persist::RecordStore records(cell.storage);
  CHECK_TRUE(ok(records.mount()));
  const std::size_t slot = records.active_slot() * records.slot_size();
  cell.storage_bytes[slot + persist::kSlotHeaderSize + persist::kRecordHeaderSize + 2] ^= 0x40;  // the payload
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(again.boot().loaded_image);
  CHECK_TRUE(again.nnc().boot_report().given_pkb);
  CHECK_TRUE((again.status_frame().fault_bits & proto::kFaultBitKnowledgeBaseCorrupt) != 0);
}

TEST(Application, ABoardOnTheDevelopmentDefaultsSaysSoInItsStatusAndHeartbeat) {
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 300000);
    CHECK_FALSE(cell.robot.statuses.empty());
    CHECK_TRUE((cell.robot.statuses.back().fault_bits & proto::kFaultBitConfigurationDefault) != 0);
    CHECK_TRUE(cell.robot.heartbeats.back().configuration == proto::ConfigurationState::kDevelopmentDefaults);
  }
  cell.robot.statuses.clear();
  cell.robot.heartbeats.clear();
  cell.config.configuration = proto::ConfigurationState::kConfigured;  // a stored record, or the cell's
  Application configured(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(configured, cell.clock.now_us() + 300000);
  CHECK_FALSE(cell.robot.statuses.empty());
  CHECK_EQUAL(0, cell.robot.statuses.back().fault_bits & proto::kFaultBitConfigurationDefault);
  CHECK_TRUE(cell.robot.heartbeats.back().configuration == proto::ConfigurationState::kConfigured);
}

TEST(Application, AStopCommandDuringAnInsertionGivesOneFtStop) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_FALSE(cell.robot.motions.empty());
  cell.robot.send_command(proto::RobotCommandCode::kStop, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_EQUAL(1u, cell.robot.stops.size());  // the link's, not a second one from the strategy
  CHECK_EQUAL(static_cast<int>(proto::StopReason::kRobotCommand), static_cast<int>(cell.robot.stops[0].reason));
  CHECK_EQUAL(0u, cell.robot.motions_after_stop);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kIdle), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_FALSE(cell.robot.progresses_after_stop.empty());  // the final counts still follow the stop
}

TEST(Application, SavesAreThrottledToTheMinimumInterval) {
  cell.config.min_save_interval_us = 20ull * 1000000u;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_EQUAL(1u, app.counters().saves);  // the first may come at once
  cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 10000000);
  CHECK_EQUAL(1u, app.counters().saves);  // changed again, but within the interval
  cell.run(app, cell.clock.now_us() + 10500000);
  CHECK_EQUAL(2u, app.counters().saves);  // once the interval has passed
}

// ---- images over CAN ----------------------------------------------------------------------------

namespace {

// The robot's side of the transfer protocol, as simple as it may be on a loss-free bus: windows of
// 16 segments, the board's acknowledgements, end write with the CRC-32; a read acknowledged every
// 16 segments and at the end.
struct TransferRobot {
  Cell& cell;
  Application& app;
  explicit TransferRobot(Cell& c, Application& a) : cell(c), app(a) {}

  void send(const proto::RobotTransfer& m) {
    CanFrame f;
    CHECK_TRUE(ok(proto::encode(m, proto::kDefaultNodeId, f)));
    cell.bus.inject(f, cell.clock.now_us());
  }
  // The board's next answer (a data segment of a read counts), within 3 s.
  proto::FtTransfer answer() {
    if (cell.robot.transfers.empty()) {
      cell.run(app, cell.clock.now_us() + 3000000, [&] { return !cell.robot.transfers.empty(); });
    }
    CHECK_TEXT(!cell.robot.transfers.empty(), "the board did not answer");
    const proto::FtTransfer a = cell.robot.transfers.front();
    cell.robot.transfers.erase(cell.robot.transfers.begin());
    return a;
  }
  // The board's final answer to a write: committed, or the refusal.
  proto::FtTransfer write(std::uint8_t kind, std::uint16_t layout, const std::vector<std::uint8_t>& image) {
    cell.robot.transfers.clear();
    proto::RobotTransfer begin{};
    begin.command = proto::RobotTransferCommand::kBeginWrite;
    begin.kind = kind;
    begin.layout = layout;
    begin.length = static_cast<std::uint32_t>(image.size());
    send(begin);
    proto::FtTransfer a = answer();
    if (a.command != proto::FtTransferCommand::kBeginAccepted) return a;
    std::uint32_t offset = 0;
    while (offset < image.size()) {
      for (std::uint32_t n = 0; n < 16 && offset + 7 * n < image.size(); ++n) {
        proto::RobotTransfer seg{};
        seg.command = proto::RobotTransferCommand::kData;
        const std::uint32_t at = offset + 7 * n;
        seg.sequence = static_cast<std::uint8_t>((at / 7) % 128);
        for (std::uint32_t i = 0; i < 7 && at + i < image.size(); ++i) seg.data[i] = image[at + i];
        send(seg);
      }
      a = answer();
      if (a.command != proto::FtTransferCommand::kAcknowledgement) return a;
      offset = a.offset;
    }
    proto::RobotTransfer end{};
    end.command = proto::RobotTransferCommand::kEndWrite;
    end.kind = kind;
    end.crc = crc32(image.data(), image.size());
    send(end);
    return answer();
  }
  // The image of `kind` read back (empty and the refusal in `last` when refused).
  std::vector<std::uint8_t> read(std::uint8_t kind, proto::FtTransfer& last) {
    cell.robot.transfers.clear();
    proto::RobotTransfer begin{};
    begin.command = proto::RobotTransferCommand::kBeginRead;
    begin.kind = kind;
    send(begin);
    last = answer();
    std::vector<std::uint8_t> out;
    if (last.command != proto::FtTransferCommand::kBeginAccepted) return out;
    const std::uint32_t length = last.length;
    std::uint32_t taken = 0;
    while (true) {
      last = answer();
      if (last.command == proto::FtTransferCommand::kCommitted || last.command == proto::FtTransferCommand::kRefused) break;
      CHECK_TRUE(last.command == proto::FtTransferCommand::kData);
      for (std::uint32_t i = 0; i < 7 && out.size() < length; ++i) out.push_back(last.data[i]);
      ++taken;
      if (taken % 16 == 0 || out.size() == length) {
        proto::RobotTransfer ack{};
        ack.command = proto::RobotTransferCommand::kWhereAmI;
        ack.kind = kind;
        ack.offset = static_cast<std::uint32_t>(out.size());
        send(ack);
      }
    }
    return out;
  }
};

// A provisioning payload (nnc::kPersistLayoutKbOnly): u32 KB length, the KB image.
std::vector<std::uint8_t> provisioning_payload(const kb::KnowledgeBase& base) {
  std::uint8_t image[kb::kMaxImageSize];
  const Result<std::size_t> n = base.serialise(image, sizeof image);
  CHECK_TRUE(n.ok());
  std::vector<std::uint8_t> p(4 + n.value());
  put_le32(p.data(), static_cast<std::uint32_t>(n.value()));
  for (std::size_t i = 0; i < n.value(); ++i) p[4 + i] = image[i];
  return p;
}

std::vector<std::uint8_t> configuration_payload(const config::BoardConfig& c) {
  std::vector<std::uint8_t> p(config::kImageSize);
  CHECK_EQUAL(config::kImageSize, config::serialise(c, p.data(), p.size()));
  return p;
}

}  // namespace

TEST(Application, AKnowledgeBasePushedOverCanIsCheckedStoredAppliedAndReadBackByteForByte) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());  // the GVN-PKB
  TransferRobot robot(cell, app);
  const std::vector<std::uint8_t> image = provisioning_payload(three_entry_base());
  const proto::FtTransfer done = robot.write(persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, image);
  CHECK_TRUE(done.command == proto::FtTransferCommand::kCommitted);
  CHECK_EQUAL(crc32(image.data(), image.size()), done.crc);
  // Applied at once, as a board booting from it would: the KB and the ARTMAP pre-trained on it.
  CHECK_EQUAL(3u, app.nnc().knowledge_base().size());
  CHECK_TRUE(app.nnc().boot_report().provisioned);
  CHECK_EQUAL(3u, app.nnc().network().categories_a());
  CHECK_EQUAL(1u, app.counters().images_applied);
  proto::FtTransfer last{};
  const std::vector<std::uint8_t> back = robot.read(persist::kKindKnowledgeBase, last);
  CHECK_TRUE(last.command == proto::FtTransferCommand::kCommitted);
  CHECK_TRUE(back == image);
  CHECK_EQUAL(crc32(image.data(), image.size()), last.crc);
  // And it is the board's knowledge after a reset.
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_TRUE(again.boot().loaded_image);
  CHECK_EQUAL(3u, again.nnc().knowledge_base().size());
}

TEST(Application, TheLearnedKnowledgeIsReadBackAndAnotherBoardTakesItWhole) {
  std::vector<std::uint8_t> learned;
  {
    CHECK_TRUE(ok(nnc::write_kb_provisioning_image(cell.storage, three_entry_base())));
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 300000);
    // The first idle persist period writes nothing (nothing changed): make it save the KB + weights.
    cell.robot.send_command(proto::RobotCommandCode::kClearKnowledgeBase, cell.clock.now_us());
    cell.run(app, cell.clock.now_us() + 300000);
    CHECK_EQUAL(1u, app.counters().saves);
    TransferRobot robot(cell, app);
    proto::FtTransfer last{};
    learned = robot.read(persist::kKindKnowledge, last);
    CHECK_TRUE(last.command == proto::FtTransferCommand::kCommitted);
    CHECK_EQUAL(app.store().info(persist::kKindKnowledge).value().length, learned.size());
  }
  // A blank board takes the record as it is (kind 2: KB and weights).
  std::vector<std::uint8_t> other_bytes(64 * 1024, 0xFF);
  RamFlash other(other_bytes.data(), 4, 16 * 1024, 4);
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, other, cell.config);
  cell.run(app, cell.clock.now_us() + 300000);
  TransferRobot robot(cell, app);
  const proto::FtTransfer done = robot.write(persist::kKindKnowledge, nnc::kPersistLayout, learned);
  CHECK_TRUE(done.command == proto::FtTransferCommand::kCommitted);
  CHECK_TRUE(app.boot().loaded_image);
  CHECK_FALSE(app.nnc().boot_report().provisioned);  // the weights came with it: no pre-training
  CHECK_EQUAL(0u, app.nnc().knowledge_base().size());  // what the first board held after clearing
}

TEST(Application, AnImageTheStrategyWouldNotReadIsRefusedAndTheKnowledgeStays) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  TransferRobot robot(cell, app);
  std::vector<std::uint8_t> image = provisioning_payload(three_entry_base());
  image[4 + 20] ^= 0x01;  // the KB image's first entry: its own CRC no longer matches
  const proto::FtTransfer refused = robot.write(persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, image);
  CHECK_TRUE(refused.command == proto::FtTransferCommand::kRefused);
  CHECK_TRUE(refused.reason == proto::TransferRefusal::kLayoutVersion);
  CHECK_EQUAL(nnc::kPersistLayoutKbOnly, refused.detail);
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());  // the GVN-PKB, untouched
  CHECK_FALSE(app.store().has(persist::kKindKnowledgeBase));
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_TRUE((cell.robot.statuses.back().fault_bits & proto::kFaultBitImageRefused) != 0);
  // The next good image clears the bit.
  const proto::FtTransfer done =
      robot.write(persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, provisioning_payload(three_entry_base()));
  CHECK_TRUE(done.command == proto::FtTransferCommand::kCommitted);
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_EQUAL(0, cell.robot.statuses.back().fault_bits & proto::kFaultBitImageRefused);
}

TEST(Application, NoImageIsWrittenWhileTheStrategyMovesTheRobot) {
  cell.model.x_um = -300;
  for (int i = 0; i < 3; ++i) cell.config.ft.normalisation.full_scale[i] = 2.0f;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 50000);
  CHECK_TRUE(moving(app.strategy().status().activity));
  TransferRobot robot(cell, app);
  const proto::FtTransfer refused =
      robot.write(persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, provisioning_payload(three_entry_base()));
  CHECK_TRUE(refused.command == proto::FtTransferCommand::kRefused);
  CHECK_TRUE(refused.reason == proto::TransferRefusal::kBusy);
  CHECK_FALSE(app.store().has(persist::kKindKnowledgeBase));
  CHECK_EQUAL(16u, app.nnc().knowledge_base().size());
}

TEST(Application, AConfigurationPushedOverCanIsCheckedFieldByFieldAndTakesEffectAtTheNextReset) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  TransferRobot robot(cell, app);
  config::BoardConfig c;
  const std::size_t node = config::find_field("can.node_id", std::strlen("can.node_id"));
  CHECK_TRUE(node != config::kNoField);
  std::vector<std::uint8_t> image = configuration_payload(c);
  // A node id of 0 with a CRC that matches: the board's own check names the field.
  const std::uint16_t at = config::field(node).image_offset;
  put_le32(&image[at], 0);
  put_le32(&image[image.size() - 4], crc32(image.data(), image.size() - 4));
  const proto::FtTransfer refused = robot.write(persist::kKindConfiguration, config::kImageFormat, image);
  CHECK_TRUE(refused.command == proto::FtTransferCommand::kRefused);
  CHECK_TRUE(refused.reason == proto::TransferRefusal::kConfigurationMismatch);
  CHECK_EQUAL(node, refused.detail & 0xFFFFu);
  CHECK_EQUAL(static_cast<std::uint32_t>(config::FieldProblem::kOutOfRange), refused.detail >> 16);
  CHECK_FALSE(app.store().has(persist::kKindConfiguration));
  // A good one is stored and waits for the reset.
  CHECK_TRUE(config::parse_field(c, "limits.force_n", 14, "25", 2).ok());
  const std::vector<std::uint8_t> good = configuration_payload(c);
  const proto::FtTransfer done = robot.write(persist::kKindConfiguration, config::kImageFormat, good);
  CHECK_TRUE(done.command == proto::FtTransferCommand::kCommitted);
  CHECK_TRUE(app.configuration_pending());
  CHECK_TRUE((app.identity_frame(2).configuration_flags & proto::kConfigurationFlagPending) != 0);
  CHECK_EQUAL(0, app.identity_frame(2).configuration_flags & proto::kConfigurationFlagConfigured);
  // The next boot runs it, and says which one.
  ApplicationConfig next;
  next.report_to_console = false;
  const ConfigurationBoot boot = load_stored_configuration(cell.storage, next);
  CHECK_TRUE(boot.stored);
  CHECK_EQUAL(crc32(good.data(), good.size() - 4), next.configuration_crc);  // the record's own CRC
  CHECK_EQUAL(get_le32(&good[good.size() - 4]), next.configuration_crc);
  Application again(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, next);
  const proto::FtIdentity row2 = again.identity_frame(2);
  CHECK_EQUAL(proto::kConfigurationFlagConfigured, row2.configuration_flags);
  CHECK_EQUAL(get_le32(&good[good.size() - 4]), row2.configuration_crc);
}

TEST(Application, IdentifyAnswersTheFourIdentityRowsAndTheListNamesEveryImage) {
  CHECK_TRUE(ok(nnc::write_kb_provisioning_image(cell.storage, three_entry_base())));
  CHECK_TRUE(ok(write_configuration_record(cell.storage, config::BoardConfig{})));
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  cell.robot.send_command(proto::RobotCommandCode::kIdentify, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 20000);
  CHECK_EQUAL(4u, cell.robot.identities.size());
  for (std::uint8_t row = 0; row < 4; ++row) CHECK_EQUAL(row, cell.robot.identities[row].row);
  const proto::FtIdentity& r0 = cell.robot.identities[0];
  CHECK_EQUAL(proto::kProtocolVersion, r0.protocol_version);
  CHECK_EQUAL(proto::kDefaultNodeId, r0.node_id);
  CHECK_TRUE(r0.strategy == proto::StrategyId::kNeuralNetwork);
  CHECK_EQUAL(2u, cell.robot.identities[3].image_count);
  CHECK_EQUAL(app.store().max_sector_erases(), cell.robot.identities[3].max_sector_erases);
  CHECK_EQUAL(0u, app.counters().commands_refused);
  // The list: one entry and its CRC per record, then the end (kind 0, the count).
  TransferRobot robot(cell, app);
  proto::RobotTransfer list{};
  list.command = proto::RobotTransferCommand::kList;
  cell.robot.transfers.clear();
  robot.send(list);
  std::vector<proto::FtTransfer> answers;
  for (int i = 0; i < 5; ++i) answers.push_back(robot.answer());
  CHECK_TRUE(answers[0].command == proto::FtTransferCommand::kListEntry);
  CHECK_EQUAL(persist::kKindKnowledgeBase, answers[0].kind);
  CHECK_EQUAL(app.store().info(persist::kKindKnowledgeBase).value().crc, answers[1].crc);
  CHECK_EQUAL(persist::kKindConfiguration, answers[2].kind);
  CHECK_EQUAL(config::kImageSize, answers[2].length);
  CHECK_EQUAL(0, answers[4].kind);
  CHECK_EQUAL(2u, answers[4].length);
}

TEST(Application, ThePoseReachesTheStrategy) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  CanFrame f;
  CHECK_TRUE(ok(proto::encode(proto::RobotPoseXy{0, 9, 450000, -120000}, proto::kDefaultNodeId, f)));
  cell.bus.inject(f, cell.clock.now_us());
  CHECK_TRUE(ok(proto::encode(proto::RobotPoseZ{0, 9, 310000}, proto::kDefaultNodeId, f)));
  cell.bus.inject(f, cell.clock.now_us());
  CHECK_TRUE(ok(proto::encode(proto::RobotPoseRotation{0, 9, 0, 18000, -4500}, proto::kDefaultNodeId, f)));
  cell.bus.inject(f, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 5000);
  CHECK_EQUAL(1u, app.counters().poses);
  CHECK_EQUAL(450000, app.pose().x_um);
  CHECK_EQUAL(-120000, app.pose().y_um);
  CHECK_EQUAL(310000, app.pose().z_um);
  CHECK_EQUAL(18000, app.pose().pitch_cdeg);
  CHECK_EQUAL(-4500, app.pose().yaw_cdeg);
}

TEST(Application, AStoreErasedToItsWarningLevelSetsTheFlashWearBit) {
  {
    // Records large enough that the second save compacts: one erase of the spare slot.
    persist::RecordStore store(cell.storage);
    (void)store.mount();
    const std::vector<std::uint8_t> big(20 * 1024, 0x5A);
    // Blank slots need no erase: the third save compacts into the first slot and erases it.
    for (int i = 0; i < 3; ++i) {
      CHECK_TRUE(ok(store.save(persist::kKindSkillGraph, 1, [&](persist::RecordWriter& w) {
        return w.write(big.data(), big.size());
      })));
    }
    CHECK_EQUAL(1u, store.max_sector_erases());
  }
  {
    Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
    cell.run(app, 300000);
    CHECK_EQUAL(0, cell.robot.statuses.back().fault_bits & proto::kFaultBitFlashWear);  // 1 of 8,000
  }
  cell.config.flash_wear_warning_erases = 1;
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_TRUE((cell.robot.statuses.back().fault_bits & proto::kFaultBitFlashWear) != 0);
  CHECK_EQUAL(1u, app.identity_frame(3).max_sector_erases);
}

// ---- the contact-state monitor (seed 003) -------------------------------------------------------

namespace {

// The cell's two contact states at a 2 N / 0.04 N·m full scale: the chamfer pressed straight, and
// pressed with a lateral force.
constexpr double kPressed[6] = {0, 0, -2000, 0, 0, 0};
constexpr double kPressedSideways[6] = {1500, 0, -2000, 0, 0, 0};

void normalise_to_the_chamfer(ApplicationConfig& c) {
  for (int i = 0; i < 3; ++i) c.ft.normalisation.full_scale[i] = 2.0f;
}

}  // namespace

TEST(Application, AMapPushedOverCanRunsTheMonitorOnEveryContactSampleAndItsFramesGoOut) {
  cell.model.x_um = -300;
  normalise_to_the_chamfer(cell.config);
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  CHECK_FALSE(app.contact_monitor().running());
  CHECK_EQUAL(0, cell.robot.heartbeats.back().monitors);
  TransferRobot robot(cell, app);
  const std::vector<std::uint8_t> map =
      test::two_state_map(kPressed, kPressedSideways, cell.config.ft.normalisation.full_scale, 4000);
  CHECK_TRUE(robot.write(persist::kKindContactStateMap, som::kImageVersion, map).command ==
             proto::FtTransferCommand::kCommitted);
  CHECK_TRUE(app.contact_monitor().running());
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, 60000000, [&] { return app.nnc().controller().status().mode == skill::Mode::kDone; });
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_EQUAL(static_cast<int>(skill::Mode::kDone), static_cast<int>(app.nnc().controller().status().mode));
  CHECK_EQUAL(1, cell.robot.heartbeats.back().monitors);  // FT_HEARTBEAT says the map runs
  CHECK_EQUAL(1, app.identity_frame(0).monitors);
  const som::MonitorCounters& m = app.contact_monitor().counters();
  CHECK_TEXT(m.samples > 20, std::to_string(m.samples).c_str());  // every contact sample, at 1 kHz
  CHECK_TRUE(app.counters().monitor_frames > 0);
  CHECK_EQUAL(m.reports, app.counters().monitor_frames);
  int in_contact = 0;
  for (const CanFrame& f : cell.bus.sent) {
    proto::AnyMessage any;
    if (proto::decode_any(f, proto::kDefaultNodeId, any) != proto::DecodeResult::kOk) continue;
    if (any.kind != proto::MessageKind::kFtMonitor) continue;
    if ((any.monitor.flags & proto::kMonitorFlagInContact) != 0) ++in_contact;
    CHECK_TRUE(any.monitor.label <= 1);
  }
  CHECK_TRUE(in_contact > 0);
  // The robot switches it off: the heartbeat says so.
  cell.robot.send_command(proto::RobotCommandCode::kMonitors, cell.clock.now_us(), 0);
  cell.run(app, cell.clock.now_us() + 300000);
  CHECK_FALSE(app.contact_monitor().running());
  CHECK_EQUAL(0, cell.robot.heartbeats.back().monitors);
}

TEST(Application, AnUnknownContactStateStopsTheInsertionWhenTheRobotAsksForIt) {
  cell.model.x_um = -300;
  normalise_to_the_chamfer(cell.config);
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 400000);
  TransferRobot robot(cell, app);
  // mu 0: every contact sample is unknown to this map.
  const std::vector<std::uint8_t> map =
      test::two_state_map(kPressed, kPressedSideways, cell.config.ft.normalisation.full_scale, 0);
  CHECK_TRUE(robot.write(persist::kKindContactStateMap, som::kImageVersion, map).command ==
             proto::FtTransferCommand::kCommitted);
  cell.robot.send_command(proto::RobotCommandCode::kMonitors, cell.clock.now_us(), 1, 1);  // run it, stop on unknown
  cell.run(app, cell.clock.now_us() + 20000);
  cell.robot.send_command(proto::RobotCommandCode::kInsert, cell.clock.now_us());
  cell.run(app, cell.clock.now_us() + 20000000, [&] { return !cell.robot.stops.empty(); });
  CHECK_EQUAL(1u, cell.robot.stops.size());
  CHECK_TRUE(cell.robot.stops[0].reason == proto::StopReason::kMonitor);
  CHECK_TRUE(cell.robot.stops[0].fault_code == proto::FaultCode::kMonitorUnknownState);
  CHECK_FALSE(cell.robot.faults.empty());
  CHECK_TRUE(cell.robot.faults[0].fault_code == proto::FaultCode::kMonitorUnknownState);
  CHECK_EQUAL(1u, app.contact_monitor().counters().stops);
  cell.run(app, cell.clock.now_us() + 200000);
  CHECK_TRUE((cell.robot.statuses.back().fault_bits & proto::kFaultBitMonitorUnknownState) != 0);
}

TEST(Application, AMapTrainedWithOtherFullScalesIsRefusedAndAStoredOneIsNotUsed) {
  Application app(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  cell.run(app, 300000);
  TransferRobot robot(cell, app);
  float other[6] = {2.0f, 40.0f, 40.0f, 2.0f, 2.0f, 2.0f};
  const std::vector<std::uint8_t> map = test::two_state_map(kPressed, kPressedSideways, other, 4000);
  const proto::FtTransfer refused = robot.write(persist::kKindContactStateMap, som::kImageVersion, map);
  CHECK_TRUE(refused.command == proto::FtTransferCommand::kRefused);
  CHECK_TRUE(refused.reason == proto::TransferRefusal::kConfigurationMismatch);
  CHECK_EQUAL(3u, refused.detail >> 28);            // another full scale
  CHECK_EQUAL(0u, (refused.detail >> 24) & 0xFu);   // of Fx
  CHECK_EQUAL(40000u, refused.detail & 0xFFFFFFu);  // the board's, in mN
  CHECK_FALSE(app.contact_monitor().has_map());
  // A map stored for this board is not used by a board configured otherwise.
  const std::vector<std::uint8_t> good =
      test::two_state_map(kPressed, kPressedSideways, cell.config.ft.normalisation.full_scale, 4000);
  CHECK_TRUE(robot.write(persist::kKindContactStateMap, som::kImageVersion, good).command ==
             proto::FtTransferCommand::kCommitted);
  normalise_to_the_chamfer(cell.config);
  Application other_board(cell.clock, cell.console, nullptr, cell.bus, cell.front_end, cell.storage, cell.config);
  CHECK_FALSE(other_board.boot().map_loaded);
  CHECK_TRUE(other_board.boot().map_check.fit == som::MapFit::kFullScaleMismatch);
  CHECK_FALSE(other_board.contact_monitor().running());
}
