// tests/firmware/config/board_config_test.cpp — the field table, validate() and apply(): the
// default record is today's development configuration, member by member; every field at its
// ends is accepted and one past them refused naming it, through every path that sets a field;
// the rules across fields; a cell's record gives what the simulation's cell record gives.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/application.hpp"
#include "app/cell_config.hpp"
#include "bxcan/bxcan.hpp"
#include "config/board_config.hpp"
#include "config_test_support.hpp"
#include "ft/pipeline.hpp"
#include "proto/board_link.hpp"
#include "skill/settings.hpp"
#include "support/contract_expect.hpp"

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

using namespace ftskill;
using namespace ftskill::config;
using ftskill::config::fixture::bits;

namespace {

unsigned long word(float f) { return bits(f); }
template <typename T>
unsigned long word(T v) {
  return static_cast<unsigned long>(v);
}

#define SAME(member) UNSIGNED_LONGS_EQUAL_TEXT(word(a.member), word(b.member), #member)
#define SAME_ARRAY(member, n) \
  for (int i_ = 0; i_ < (n); ++i_) UNSIGNED_LONGS_EQUAL_TEXT(word(a.member[i_]), word(b.member[i_]), #member)

// Every member, so that "equal" means the configured board cannot tell the two apart. A struct
// that grows a member fails the size guard below until it is compared here too.
void check_same(const ft::FtConfig& a, const ft::FtConfig& b) {
  SAME(calibration.channels);
  for (int r = 0; r < ft::kAxes; ++r) SAME_ARRAY(calibration.matrix[r], ft::kMaxChannels);
  SAME_ARRAY(calibration.offsets, ft::kMaxChannels);
  SAME(tool_load.mass_kg);
  SAME_ARRAY(tool_load.com_m, 3);
  SAME_ARRAY(tool_load.gravity_dir, 3);
  SAME(tool_load.gravity_from_robot);
  SAME(tare.window_samples);
  SAME(tare.at_startup);
  SAME(tare.stillness_force_n);
  SAME(tare.stillness_torque_nm);
  SAME(tare.contact_force_n);
  SAME(tare.contact_torque_nm);
  SAME(tare.drift_action);
  SAME(tare.drift_window_samples);
  SAME(tare.drift_force_n);
  SAME(tare.drift_torque_nm);
  for (int r = 0; r < 3; ++r) SAME_ARRAY(tool_frame.rotation[r], 3);
  SAME_ARRAY(tool_frame.origin_m, 3);
  SAME(overload.rail_low);
  SAME(overload.rail_high);
  SAME_ARRAY(overload.limit, ft::kAxes);
  SAME(filter.sample_rate_hz);
  SAME_ARRAY(filter.cutoff_hz, ft::kAxes);
  SAME_ARRAY(normalisation.full_scale, ft::kAxes);
  SAME(normalisation.merit_scale);
  SAME(health.count_min);
  SAME(health.count_max);
  SAME(health.max_abs_force_n);
  SAME(health.max_abs_torque_nm);
  SAME(health.stuck_window);
  SAME(health.stuck_noise);
  SAME(health.device_status_fault_mask);
}

void check_same(const skill::ControllerSettings& a, const skill::ControllerSettings& b) {
  SAME(force_limit_mN);
  SAME(torque_limit_mNm);
  SAME(merit_limit_milli);
  SAME(learn_ratio_permille);
  SAME(end_z_minus_motions);
  SAME(contact_merit_milli);
  SAME(learn_min_merit_milli);
  SAME(insertion_step_um);
  SAME(alignment_step_um);
  SAME(alignment_step_mdeg);
  SAME(settle_samples);
  SAME(average_samples);
  SAME(motion_timeout_us);
  SAME(max_insertion_motions);
  SAME(z_progress_merit_milli);
  SAME(rotate_on_recurrence);
  SAME(rotation_deadband);
  SAME(max_recovery_rotation_mdeg);
  SAME(rotation_runs);
  SAME(rotation_block_mNm);
  SAME(rim_search);
  SAME(rim_search_span_mdeg);
  SAME(rim_release_milli);
  SAME(rim_overhang);
  SAME(rim_take_back);
  SAME(fuzzy_fallback);
  SAME(online_learning);
}

void check_same(const skill::KnowledgeAcquisitionSettings& a, const skill::KnowledgeAcquisitionSettings& b) {
  SAME(offset_um);
  SAME(offset_mdeg);
  SAME(descent_step_um);
  SAME(max_descent_steps);
  SAME(record_merit_milli);
  SAME(guard_merit_milli);
  SAME(timeout_us);
}

void check_same(const proto::BoardLinkConfig& a, const proto::BoardLinkConfig& b) {
  SAME(node_id);
  SAME(heartbeat_timeout_us);
  SAME(ack_timeout_us);
  SAME(max_motion_retries);
  SAME(board_heartbeat_period_us);
  SAME(max_counter_delta);
  SAME(counter_sync_frames);
  SAME(max_rx_per_poll);
  SAME(pose_window_us);
}

#undef SAME
#undef SAME_ARRAY

// The pieces of an ApplicationConfig the record configures.
void check_same(const ApplicationConfig& a, const ApplicationConfig& b) {
  check_same(a.ft, b.ft);
  check_same(a.nnc.controller, b.nnc.controller);
  check_same(a.nnc.knowledge_acquisition, b.nnc.knowledge_acquisition);
  check_same(a.link, b.link);
}

void apply_all(const BoardConfig& record, ApplicationConfig& a) {
  apply(record, a.ft);
  apply(record, a.nnc.controller);
  apply(record, a.nnc.knowledge_acquisition);
  apply(record, a.link);
}

// The size guard of the comparisons above (x86-64 host).
static_assert(sizeof(ft::FtConfig) == 464, "FtConfig changed: compare the new member in check_same()");
static_assert(sizeof(skill::ControllerSettings) == 88, "ControllerSettings changed: compare it in check_same()");
static_assert(sizeof(skill::KnowledgeAcquisitionSettings) == 32, "KnowledgeAcquisitionSettings changed");
static_assert(sizeof(proto::BoardLinkConfig) == 28, "BoardLinkConfig changed: compare it in check_same()");

// Everything apply() writes, set to values no default has.
void poison(ft::FtConfig& f) {
  f.calibration.channels = 8;
  for (auto& row : f.calibration.matrix) {
    for (float& v : row) v = 7.0f;
  }
  for (float& v : f.calibration.offsets) v = 7.0f;
  f.tool_load.mass_kg = 9.0f;
  f.tool_load.gravity_from_robot = true;
  for (int i = 0; i < 3; ++i) {
    f.tool_load.com_m[i] = 9.0f;
    f.tool_frame.origin_m[i] = 9.0f;
  }
  for (int i = 0; i < ft::kAxes; ++i) {
    f.normalisation.full_scale[i] = 9.0f;
    f.overload.limit[i] = 9.0f;
  }
}

void poison(skill::ControllerSettings& s) {
  s.force_limit_mN = s.torque_limit_mNm = s.merit_limit_milli = s.motion_timeout_us = 7;
  s.learn_min_merit_milli = 7;
  s.insertion_step_um = s.alignment_step_um = s.alignment_step_mdeg = 7;
  s.end_z_minus_motions = 7;
  s.online_learning = !s.online_learning;
}

// One past a field's end, as its word; false when the kind has no such word (below 0 unsigned).
bool word_past(const FieldRow& r, bool above, std::uint32_t& w) {
  if (r.kind == FieldKind::kF32) {
    w = bits(std::nextafter(above ? r.max : r.min, above ? INFINITY : -INFINITY));
    return true;
  }
  const auto v = static_cast<long long>(above ? r.max : r.min) + (above ? 1 : -1);
  if (v < 0 && r.kind != FieldKind::kI32) return false;
  w = static_cast<std::uint32_t>(v);
  return true;
}

// The word of a value at a field's min or max.
std::uint32_t word_at(const FieldRow& r, float v) {
  return r.kind == FieldKind::kF32 ? bits(v) : static_cast<std::uint32_t>(static_cast<std::int32_t>(v));
}

// Puts a word straight into the member (as a careless writer of BoardConfig would), where the
// member's type can hold it. Returns false where it cannot (a u8 above 255, a bool).
bool poke(BoardConfig& c, const FieldRow& r, std::uint32_t w) {
  unsigned char* p = reinterpret_cast<unsigned char*>(&c) + r.member;
  switch (r.kind) {
    case FieldKind::kBool: return false;
    case FieldKind::kU8:
      if (w > 0xFF) return false;
      *p = static_cast<std::uint8_t>(w);
      return true;
    case FieldKind::kU16: {
      if (w > 0xFFFF) return false;
      const auto v = static_cast<std::uint16_t>(w);
      std::memcpy(p, &v, sizeof v);
      return true;
    }
    default: std::memcpy(p, &w, sizeof w); return true;
  }
}

// A valid base for the range tests: all eight channels in use and a diagonal of 500, so that any
// single matrix entry may take any value of its range and the matrix keeps rank 6 (the default
// diagonal of 0.001 beside an entry of 1000 would be rank-deficient in float, and rightly refused).
BoardConfig eight_channels() {
  BoardConfig c;
  fixture::set(c, "calibration.channels", "8");
  for (int r = 0; r < kCalibrationAxes; ++r) c.calibration.matrix[r][r] = 500.0f;
  CHECK_TRUE(validate(c).ok());
  return c;
}

std::string text_of_word(const FieldRow& r, std::uint32_t w) {
  char text[48];
  if (r.kind == FieldKind::kF32) {
    std::snprintf(text, sizeof text, "%.9g", static_cast<double>(fixture::from_bits(w)));
  } else if (r.kind == FieldKind::kI32) {
    std::snprintf(text, sizeof text, "%d", static_cast<int>(static_cast<std::int32_t>(w)));
  } else {
    std::snprintf(text, sizeof text, "%u", static_cast<unsigned>(w));
  }
  return text;
}

void check_names(const FieldError& e, std::size_t index) {
  UNSIGNED_LONGS_EQUAL(index, e.field);
  STRCMP_EQUAL(field(index).name, e.name);
  CHECK_FALSE(e.ok());
}

}  // namespace

TEST_GROUP(BoardConfigTable){};

TEST(BoardConfigTable, EveryRowIsFoundByItsNameAndItsWordFollowsTheHeader) {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    UNSIGNED_LONGS_EQUAL(i, find_field(r.name, std::strlen(r.name)));
    UNSIGNED_LONGS_EQUAL(8 + 4 * i, r.image_offset);
    CHECK(std::strlen(r.unit) > 0);
  }
  UNSIGNED_LONGS_EQUAL(352, kImageSize);
}

TEST(BoardConfigTable, TheNamesAreTheMembersPaths) {
  BoardConfig c;
  c.limits.force_n = 12.5f;
  c.calibration.matrix[4][6] = -3.0f;
  c.tool.tcp_m[2] = -0.05f;
  c.steps.max_descent = 321;
  UNSIGNED_LONGS_EQUAL(bits(12.5f), field_word(c, find_field("limits.force_n", 14)));
  UNSIGNED_LONGS_EQUAL(bits(-3.0f), field_word(c, find_field("calibration.matrix.my.6", 23)));
  UNSIGNED_LONGS_EQUAL(bits(-0.05f), field_word(c, find_field("tool.tcp_m.z", 12)));
  UNSIGNED_LONGS_EQUAL(321, field_word(c, find_field("steps.max_descent", 17)));
}

TEST(BoardConfigTable, TheDefaultRecordIsValidAndEachFieldHoldsItsRowsDefault) {
  const BoardConfig c;
  CHECK_TRUE(validate(c).ok());
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    UNSIGNED_LONGS_EQUAL_TEXT(word_at(r, r.default_value), field_word(c, i), r.name);
  }
}

TEST(BoardConfigTable, EveryFieldAtItsMinimumAndMaximumIsAccepted) {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    for (float v : {r.min, r.max}) {
      BoardConfig c = eight_channels();
      CHECK_TEXT(set_field_word(c, i, word_at(r, v)).ok(), r.name);
      CHECK_TEXT(validate(c).ok(), r.name);
      UNSIGNED_LONGS_EQUAL_TEXT(word_at(r, v), field_word(c, i), r.name);
    }
  }
}

// One past each end, through every way in: the word (a CAN set by index), the members then
// validate(), the text form (the host tool) and the image (flash, a transfer).
TEST(BoardConfigTable, OnePastEitherEndIsRefusedNamingTheFieldAndChangesNothing) {
  const BoardConfig base = eight_channels();
  int refusals = 0;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    for (bool above : {false, true}) {
      std::uint32_t w = 0;
      if (!word_past(r, above, w)) continue;
      BoardConfig c = base;
      const FieldError by_word = set_field_word(c, i, w);
      check_names(by_word, i);
      CHECK(by_word.problem == FieldProblem::kOutOfRange);
      CHECK_TEXT(c == base, r.name);

      if (poke(c, r, w)) check_names(validate(c), i);

      BoardConfig t = base;
      const std::string text = text_of_word(r, w);
      check_names(parse_field(t, r.name, std::strlen(r.name), text.c_str(), text.size()), i);
      CHECK_TEXT(t == base, r.name);

      std::vector<std::uint32_t> words = fixture::words_of(base);
      words[i] = w;
      const std::vector<std::uint8_t> image = fixture::image_of(words);
      BoardConfig out = fixture::a_cell_record();
      const BoardConfig before = out;
      const ImageResult p = parse(image.data(), image.size(), out);
      CHECK_TEXT(p.check == ImageCheck::kBadField, r.name);
      check_names(p.field, i);
      CHECK_TEXT(out == before, r.name);
      ++refusals;
    }
  }
  CHECK(refusals >= static_cast<int>(kFieldCount));
}

TEST(BoardConfigTable, NonFiniteFloatsAreRefused) {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    if (field(i).kind != FieldKind::kF32) continue;
    for (float v : {NAN, INFINITY, -INFINITY}) {
      BoardConfig c;
      check_names(set_field_word(c, i, bits(v)), i);
      CHECK(c == BoardConfig{});
    }
  }
}

TEST(BoardConfigTable, AValueBetweenTheChoicesIsRefused) {
  BoardConfig c;
  const std::size_t bitrate = find_field("can.bitrate", 11);
  const std::size_t rate = find_field("telemetry.rate_hz", 17);
  CHECK(set_field_word(c, bitrate, 750000).problem == FieldProblem::kNotAChoice);
  CHECK(set_field_word(c, rate, 3).problem == FieldProblem::kNotAChoice);
  CHECK(set_field_word(c, bitrate, 1000000).ok());
  CHECK(set_field_word(c, rate, 25).ok());
  c.can.bitrate = 250000;
  check_names(validate(c), bitrate);
}

TEST(BoardConfigTable, FlagsAndSmallIntegersRefuseWordsTheirMemberCannotHold) {
  BoardConfig c;
  const std::size_t flag = find_field("strategy.online_learning", 24);
  const std::size_t node = find_field("can.node_id", 11);
  CHECK(set_field_word(c, flag, 2).problem == FieldProblem::kOutOfRange);
  CHECK(set_field_word(c, node, 0x101).problem == FieldProblem::kOutOfRange);  // would truncate to 1
  CHECK(c == BoardConfig{});
}

TEST(BoardConfigTable, ACalibrationColumnPastTheChannelsMustBeZero) {
  BoardConfig c;
  c.calibration.matrix[2][6] = 0.5f;
  const FieldError e = validate(c);
  STRCMP_EQUAL("calibration.matrix.fz.6", e.name);
  CHECK(e.problem == FieldProblem::kMustBeZero);
  c.calibration.channels = 7;
  CHECK_TRUE(validate(c).ok());
  c.calibration.matrix[0][7] = -1.0f;
  STRCMP_EQUAL("calibration.matrix.fx.7", validate(c).name);
}

TEST(BoardConfigTable, ARankDeficientMatrixIsRefused) {
  BoardConfig c;
  for (int ch = 0; ch < kCalibrationChannels; ++ch) c.calibration.matrix[1][ch] = c.calibration.matrix[0][ch];
  const FieldError e = validate(c);
  CHECK(e.problem == FieldProblem::kCalibrationRank);
  STRCMP_EQUAL("calibration.matrix.fx.0", e.name);
}

TEST(BoardConfigTable, AFieldPastTheTableIsAContractViolation) {
  ftskill::test::expect_contract_violation();
  (void)field(kFieldCount);
  FAIL("not reached");
}

TEST_GROUP(DefaultRecord){};

// A board without a stored record applies BoardConfig(): it must run exactly as today, i.e. as
// a default ApplicationConfig. First: applying it onto today's pieces changes no member.
TEST(DefaultRecord, ApplyingItOntoTodaysConfigurationChangesNothing) {
  const ApplicationConfig today;
  ApplicationConfig a;
  apply_all(BoardConfig{}, a);
  check_same(today, a);
}

// Second: every member apply() writes gets today's value from the record itself (not from what
// was there), so the equality above is not the empty claim of a conversion that writes nothing.
TEST(DefaultRecord, EveryMemberItWritesGetsTodaysValue) {
  const ApplicationConfig today;
  ApplicationConfig a;
  poison(a.ft);
  poison(a.nnc.controller);
  a.nnc.knowledge_acquisition.descent_step_um = 7;
  a.nnc.knowledge_acquisition.max_descent_steps = 7;
  a.link.node_id = 9;
  a.link.heartbeat_timeout_us = 7;
  apply_all(BoardConfig{}, a);
  check_same(today, a);
}

TEST(DefaultRecord, TheFieldsNoFirmwareStructHoldsAreTodaysToo) {
  const BoardConfig record;
  UNSIGNED_LONGS_EQUAL(bxcan::BxCanConfig{}.bitrate, record.can.bitrate);
  bool found = false;
  for (const TaskSpec& t : Application::kTaskSpecs) {
    if (std::strcmp(t.name, "telemetry") != 0) continue;
    UNSIGNED_LONGS_EQUAL(1000000u / t.period_us, record.telemetry.rate_hz);
    found = true;
  }
  CHECK_TRUE(found);
  UNSIGNED_LONGS_EQUAL(0, record.strategy.default_id);  // the NNC, the Application's only strategy
  // The insertion depth is today's end condition at today's step.
  UNSIGNED_LONGS_EQUAL(skill::ControllerSettings{}.end_z_minus_motions * skill::ControllerSettings{}.insertion_step_um,
                       record.strategy.insertion_depth_um);
}

TEST_GROUP(Apply){};

// The simulation's cell record (app/cell_config) and a board record holding the same cell
// configure the same board.
TEST(Apply, ACellsRecordConfiguresWhatTheSimulationsCellRecordDoes) {
  CellParameters cell;
  cell.peg_mass_kg = 0.084f;
  cell.peg_length_m = 0.05f;
  cell.insertion_step_um = 300;
  cell.descent_step_um = 300;
  cell.max_descent_steps = 400;
  cell.full_scale_n = 2.0f;
  cell.full_scale_nm = 0.4f;
  cell.full_scale_mz_nm = 0.04f;
  cell.online_learning = false;
  const ApplicationConfig want = cell_application_config(cell);

  BoardConfig r;
  fixture::set(r, "tool.mass_kg", "0.084");
  fixture::set(r, "tool.com_m.z", "-0.025");
  fixture::set(r, "tool.tcp_m.z", "-0.05");
  fixture::set(r, "tool.gravity_from_robot", "true");
  fixture::set(r, "steps.insertion_um", "300");
  fixture::set(r, "steps.descent_um", "300");
  fixture::set(r, "steps.max_descent", "400");
  fixture::set(r, "full_scale.force_n", "2");
  fixture::set(r, "full_scale.moment_nm", "0.4");
  fixture::set(r, "full_scale.mz_nm", "0.04");
  fixture::set(r, "strategy.online_learning", "false");
  fixture::set(r, "strategy.learn_min_merit", "8");        // the acquisition's record_merit_milli
  fixture::set(r, "strategy.insertion_depth_um", "42000");  // 140 Z- motions of 300 um
  CHECK_TRUE(validate(r).ok());

  ApplicationConfig got;
  apply_all(r, got);
  check_same(want, got);
}

TEST(Apply, LimitsBecomeMilliUnitsRoundedAndTheOverloadLimitPerAxis) {
  BoardConfig r;
  fixture::set(r, "limits.force_n", "35.5");
  fixture::set(r, "limits.torque_nm", "0.0125");
  fixture::set(r, "limits.merit", "12.3456");
  fixture::set(r, "strategy.learn_min_merit", "0.0004");
  skill::ControllerSettings s;
  apply(r, s);
  UNSIGNED_LONGS_EQUAL(35500, s.force_limit_mN);
  UNSIGNED_LONGS_EQUAL(13, s.torque_limit_mNm);  // 12.5 rounds up
  UNSIGNED_LONGS_EQUAL(12346, s.merit_limit_milli);
  UNSIGNED_LONGS_EQUAL(0, s.learn_min_merit_milli);
  ft::FtConfig f;
  apply(r, f);
  for (int i = 0; i < 3; ++i) {
    UNSIGNED_LONGS_EQUAL(bits(35.5f), bits(f.overload.limit[i]));
    UNSIGNED_LONGS_EQUAL(bits(0.0125f), bits(f.overload.limit[3 + i]));
  }
}

TEST(Apply, TheDepthIsCeiledToWholeStepsAndSaturated) {
  BoardConfig r;
  skill::ControllerSettings s;
  fixture::set(r, "strategy.insertion_depth_um", "1001");
  apply(r, s);
  UNSIGNED_LONGS_EQUAL(11, s.end_z_minus_motions);
  fixture::set(r, "steps.insertion_um", "1");
  fixture::set(r, "strategy.insertion_depth_um", "1000000");
  apply(r, s);
  UNSIGNED_LONGS_EQUAL(65535, s.end_z_minus_motions);
}

TEST(Apply, TimeoutsBecomeMicroseconds) {
  BoardConfig r;
  fixture::set(r, "limits.motion_timeout_ms", "600000");
  fixture::set(r, "can.heartbeat_timeout_ms", "10000");
  fixture::set(r, "can.node_id", "15");
  skill::ControllerSettings s;
  proto::BoardLinkConfig l;
  apply(r, s);
  apply(r, l);
  UNSIGNED_LONGS_EQUAL(600000000u, s.motion_timeout_us);
  UNSIGNED_LONGS_EQUAL(10000000u, l.heartbeat_timeout_us);
  UNSIGNED_LONGS_EQUAL(15, l.node_id);
}
