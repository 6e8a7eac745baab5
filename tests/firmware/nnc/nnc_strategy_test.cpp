// firmware/nnc: seed 000's controller behind the core's Strategy seam — commands, the requests its
// actions become, the status it reports, its console lines, and its knowledge image.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "nnc/nnc_strategy.hpp"
#include "platform/ram_flash.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

// A free-space sample: no force, half-scale pattern.
Percept free_space(std::uint64_t t_us) {
  Percept p;
  p.time_us = t_us;
  return p;
}

std::vector<Request> drain(nnc::NncStrategy& s) {
  std::vector<Request> out;
  Request r;
  while (s.take_request(r)) out.push_back(r);
  return out;
}

// Free-space samples at 1 kHz, every motion acknowledged 2 ms after it was asked for, until a
// request of `kind` (returned) or `until_us`.
std::vector<Request> run_until(nnc::NncStrategy& s, RequestKind kind, std::uint64_t& t, std::uint64_t until_us) {
  std::vector<Request> all;
  std::uint64_t ack_at = 0;
  for (; t < until_us; t += 1000) {
    if (ack_at != 0 && t >= ack_at) {
      ack_at = 0;
      s.on_motion_done(t);
    }
    s.on_percept(free_space(t));
    for (const Request& r : drain(s)) {
      all.push_back(r);
      if (r.kind == RequestKind::kMotion) ack_at = t + 2000;
    }
    for (const Request& r : all) {
      if (r.kind == kind) return all;
    }
  }
  return all;
}

std::string line_of(const nnc::NncStrategy& s, std::size_t line) {
  char buffer[200];
  TextWriter w(buffer, sizeof buffer);
  if (!s.write_report_line(line, w)) return "";
  return std::string(w.c_str(), w.length());
}

}  // namespace

TEST_GROUP(NncStrategy) {
  nnc::NncConfig config;
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(64 * 1024, 0xFF);
  RamFlash flash{bytes.data(), 4, 16 * 1024, 4};
};

TEST(NncStrategy, BootsWithTheGivenPkbWhenNoImageWasLoaded) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(s.boot_report().given_pkb);
  CHECK_EQUAL(16u, s.knowledge_base().size());
  CHECK_EQUAL(32u, s.boot_report().pretrained_pairs);
  const StrategyStatus st = s.status();
  CHECK_EQUAL(16, st.knowledge_entries);
  CHECK_EQUAL(s.network().categories_a(), st.learned_categories);
  CHECK_EQUAL(static_cast<int>(Activity::kIdle), static_cast<int>(st.activity));
}

TEST(NncStrategy, StartAsksForAZMinusInTheInsertionPhase) {
  config.controller.insertion_step_um = 250;
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStart, 0, 0}, 0)));
  std::uint64_t t = 0;
  const std::vector<Request> r = run_until(s, RequestKind::kMotion, t, 100000);
  CHECK_EQUAL(1u, r.size());
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kZMinus), static_cast<int>(r[0].primitive));
  CHECK_EQUAL(250, r[0].amount);
  CHECK_EQUAL(static_cast<int>(MotionPhase::kInsertion), static_cast<int>(r[0].phase));
  CHECK_EQUAL(static_cast<int>(Activity::kInserting), static_cast<int>(s.status().activity));
  CHECK_TRUE(s.status().motion_in_flight);
}

TEST(NncStrategy, TheInsertArgumentIsTheDepthInInsertionSteps) {
  config.controller.insertion_step_um = 300;
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStart, 0, 1000}, 0)));  // 1 mm: 4 steps of 0.3 mm
  CHECK_EQUAL(4u, s.controller().status().end_z_minus_motions);
}

TEST(NncStrategy, ACompletedInsertionIsFinishedAndThenASave) {
  config.controller.end_z_minus_motions = 3;
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStart, 0, 0}, 0)));
  std::uint64_t t = 0;
  const std::vector<Request> r = run_until(s, RequestKind::kFinished, t, 5000000);
  // The last two requests: finished, then the save it implies; nothing after them.
  CHECK_TRUE(r.size() >= 2);
  CHECK_EQUAL(static_cast<int>(RequestKind::kFinished), static_cast<int>(r[r.size() - 2].kind));
  CHECK_EQUAL(static_cast<int>(RequestKind::kSave), static_cast<int>(r.back().kind));
  CHECK_FALSE(r.back().learned);
  CHECK_TRUE(drain(s).empty());
  CHECK_EQUAL(static_cast<int>(Activity::kIdle), static_cast<int>(s.status().activity));
  CHECK_EQUAL(3, s.status().z_minus_motions);
  CHECK_EQUAL(200, s.status().progress_half_percent);
}

TEST(NncStrategy, CommandsThatNeedIdleAreRefusedWhileInsertingAndStopStops) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStart, 0, 0}, 0)));
  std::uint64_t t = 0;
  (void)run_until(s, RequestKind::kMotion, t, 100000);
  CHECK_TRUE(s.on_command(Command{CommandKind::kStart, 0, 0}, t) == Status::kRefused);
  CHECK_TRUE(s.on_command(Command{CommandKind::kAcquire, 0, 0}, t) == Status::kRefused);
  CHECK_TRUE(s.on_command(Command{CommandKind::kForget, 0, 0}, t) == Status::kRefused);
  CHECK_EQUAL(16u, s.knowledge_base().size());
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStop, 0, 0}, t)));
  const std::vector<Request> r = drain(s);
  CHECK_EQUAL(1u, r.size());
  CHECK_EQUAL(static_cast<int>(RequestKind::kStop), static_cast<int>(r[0].kind));
  CHECK_EQUAL(static_cast<int>(Fault::kNone), static_cast<int>(r[0].fault));
  CHECK_EQUAL(static_cast<int>(Activity::kIdle), static_cast<int>(s.status().activity));
}

TEST(NncStrategy, ForgetEmptiesTheKnowledgeAndAsksForASave) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kForget, 0, 0}, 0)));
  CHECK_EQUAL(0, s.status().knowledge_entries);
  CHECK_EQUAL(0, s.status().learned_categories);
  const std::vector<Request> r = drain(s);
  CHECK_EQUAL(1u, r.size());
  CHECK_EQUAL(static_cast<int>(RequestKind::kSave), static_cast<int>(r[0].kind));
}

TEST(NncStrategy, ALimitStopsThenReportsAndResumeGoesOnAnotherFaultLatchesUntilResumed) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kStart, 0, 0}, 0)));
  s.on_fault(Fault::kForceLimit, 1000);
  std::vector<Request> r = drain(s);
  CHECK_EQUAL(2u, r.size());
  CHECK_EQUAL(static_cast<int>(RequestKind::kStop), static_cast<int>(r[0].kind));  // the stop first
  CHECK_EQUAL(static_cast<int>(Fault::kForceLimit), static_cast<int>(r[0].fault));
  CHECK_EQUAL(static_cast<int>(RequestKind::kFault), static_cast<int>(r[1].kind));
  CHECK_EQUAL(static_cast<int>(Activity::kStopped), static_cast<int>(s.status().activity));
  CHECK_EQUAL(static_cast<int>(Zone::kErrorRecovery), static_cast<int>(s.status().zone));
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kResume, 0, 0}, 2000)));
  CHECK_EQUAL(static_cast<int>(Activity::kInserting), static_cast<int>(s.status().activity));

  s.on_fault(Fault::kHeartbeatLost, 3000);
  r = drain(s);
  CHECK_EQUAL(2u, r.size());
  CHECK_EQUAL(static_cast<int>(Activity::kFault), static_cast<int>(s.status().activity));
  CHECK_EQUAL(static_cast<int>(Fault::kHeartbeatLost), static_cast<int>(s.status().fault));
  CHECK_TRUE(s.on_command(Command{CommandKind::kStart, 0, 0}, 4000) == Status::kRefused);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kResume, 0, 0}, 5000)));
  CHECK_EQUAL(static_cast<int>(Activity::kIdle), static_cast<int>(s.status().activity));
  CHECK_EQUAL(static_cast<int>(Fault::kNone), static_cast<int>(s.status().fault));
  // Resume with nothing to leave changes nothing and is not refused.
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kResume, 0, 0}, 6000)));
  CHECK_EQUAL(static_cast<int>(Activity::kIdle), static_cast<int>(s.status().activity));
}

TEST(NncStrategy, AcquireClearsTheBaseAndExploresInTheExplorationPhase) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_TRUE(ok(s.on_command(Command{CommandKind::kAcquire, 0, 0}, 0)));
  CHECK_EQUAL(0u, s.knowledge_base().size());
  CHECK_EQUAL(static_cast<int>(kb::Kind::kAcquired), static_cast<int>(s.knowledge_base().kind()));
  CHECK_EQUAL(static_cast<int>(Activity::kAcquiring), static_cast<int>(s.status().activity));
  const std::vector<Request> r = drain(s);
  CHECK_EQUAL(1u, r.size());  // the first offset
  CHECK_EQUAL(static_cast<int>(RequestKind::kMotion), static_cast<int>(r[0].kind));
  CHECK_EQUAL(static_cast<int>(MotionPhase::kExploration), static_cast<int>(r[0].phase));
}

TEST(NncStrategy, ItsReportLinesAreTheControllerAndTheKnowledgeBase) {
  nnc::NncStrategy s(config);
  s.boot(false);
  CHECK_EQUAL(0u, line_of(s, 0).find("skill mode=idle zone=none fault=none z_minus=0 "));
  CHECK_EQUAL(0u, line_of(s, 1).find("kb entries=16 kind=given artmap categories_a="));
  CHECK_TRUE(line_of(s, 1).find(" given=1\n") != std::string::npos);
  CHECK_EQUAL('\n', line_of(s, 0).back());
  CHECK_TRUE(line_of(s, 2).empty());
}

TEST(NncStrategy, ItsKnowledgeRecordLoadsIntoAnotherBoardAsItWasSaved) {
  nnc::NncStrategy a(config);
  a.boot(false);
  persist::RecordStore store(flash);
  CHECK_TRUE(store.mount() == Status::kEmpty);
  CHECK_TRUE(ok(store.save(a.kind(), a.layout(), [&](persist::RecordWriter& w) { return a.write_record(w); })));
  CHECK_EQUAL(persist::kKindKnowledge, a.kind());
  CHECK_EQUAL(nnc::kPersistLayout, a.layout());

  nnc::NncStrategy b(config);
  persist::RecordStore again(flash);
  CHECK_TRUE(ok(again.mount()));
  CHECK_TRUE(ok(again.load(b.kind(), [&](persist::RecordReader& r, const persist::RecordInfo& i) { return b.read_record(r, i); })));
  b.boot(true);
  CHECK_FALSE(b.boot_report().given_pkb);
  CHECK_FALSE(b.boot_report().provisioned);
  CHECK_EQUAL(a.knowledge_base().size(), b.knowledge_base().size());
  CHECK_EQUAL(a.network().categories_a(), b.network().categories_a());
  for (std::size_t i = 0; i < a.knowledge_base().size(); ++i) {
    const kb::Entry& e = a.knowledge_base().entry(i);
    CHECK_TRUE(e.pattern == b.knowledge_base().entry(i).pattern);
    const artmap::Prediction pa = a.network().predict(e.pattern.v);
    const artmap::Prediction pb = b.network().predict(e.pattern.v);
    CHECK_EQUAL(pa.category_b, pb.category_b);
  }
}

TEST(NncStrategy, TheFirstFirmwaresTwoSlotImageStillLoads) {
  nnc::NncStrategy a(config);
  a.boot(false);
  // What the first firmware wrote: the same payload as one FlashImageStore image.
  std::vector<std::uint8_t> payload;
  {
    std::vector<std::uint8_t> scratch_bytes(64 * 1024, 0xFF);
    RamFlash scratch{scratch_bytes.data(), 4, 16 * 1024, 4};
    persist::RecordStore records(scratch);
    (void)records.mount();
    CHECK_TRUE(ok(records.save(a.kind(), a.layout(), [&](persist::RecordWriter& w) { return a.write_record(w); })));
    CHECK_TRUE(ok(records.load(a.kind(), [&](persist::RecordReader& r, const persist::RecordInfo& i) {
      payload.resize(i.length);
      return r.read(payload.data(), payload.size());
    })));
  }
  persist::FlashImageStore legacy(flash);
  (void)legacy.mount();
  CHECK_TRUE(ok(legacy.save(nnc::kPersistLayout, [&](persist::ImageWriter& w) { return w.write(payload.data(), payload.size()); })));
  nnc::NncStrategy b(config);
  persist::FlashImageStore again(flash);
  CHECK_TRUE(ok(again.mount()));
  CHECK_TRUE(ok(again.load([&](persist::ImageReader& r, const persist::ImageInfo& i) { return b.read_legacy_image(r, i); })));
  b.boot(true);
  CHECK_EQUAL(a.knowledge_base().size(), b.knowledge_base().size());
  CHECK_EQUAL(a.network().categories_a(), b.network().categories_a());
}

TEST(NncStrategy, ARecordOfAnotherLayoutIsCorruptAndLeavesTheBootDefault) {
  persist::RecordStore store(flash);
  (void)store.mount();
  const std::uint8_t junk[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  CHECK_TRUE(ok(store.save(persist::kKindKnowledge, 0x0101, [&](persist::RecordWriter& w) { return w.write(junk, sizeof junk); })));
  nnc::NncStrategy s(config);
  CHECK_TRUE(store.load(persist::kKindKnowledge, [&](persist::RecordReader& r, const persist::RecordInfo& i) {
    return s.read_record(r, i);
  }) == Status::kCorrupt);
  s.boot(false);
  CHECK_TRUE(s.boot_report().given_pkb);
  CHECK_EQUAL(16u, s.knowledge_base().size());
}

TEST(NncStrategy, AProvisioningRecordIsPretrainedOnAtBoot) {
  nnc::NncStrategy given(config);
  given.boot(false);
  CHECK_TRUE(ok(nnc::write_kb_provisioning_image(flash, given.knowledge_base())));
  nnc::NncStrategy s(config);
  persist::RecordStore store(flash);
  CHECK_TRUE(ok(store.mount()));
  CHECK_TRUE(store.has(s.provisioning_kind()));
  CHECK_TRUE(ok(store.load(s.provisioning_kind(), [&](persist::RecordReader& r, const persist::RecordInfo& i) {
    return s.read_record(r, i);
  })));
  s.boot(true);
  CHECK_TRUE(s.boot_report().provisioned);
  CHECK_FALSE(s.boot_report().given_pkb);
  CHECK_EQUAL(32u, s.boot_report().pretrained_pairs);
  CHECK_EQUAL(given.network().categories_a(), s.network().categories_a());
}
