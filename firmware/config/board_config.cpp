// firmware/config/board_config.cpp — the field table, the checks, the image form and the
// conversions of board_config.hpp. The text form is field_text.cpp.
#include "config/board_config.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "core/bytes.hpp"
#include "core/contract.hpp"
#include "core/crc.hpp"
#include "ft/calibration.hpp"
#include "ft/pipeline.hpp"
#include "proto/board_link.hpp"
#include "skill/settings.hpp"

namespace ftskill::config {

static_assert(kCalibrationAxes == ft::kAxes && kCalibrationChannels == ft::kMaxChannels,
              "the record's calibration must be FtConfig's shape");
static_assert(std::is_standard_layout<BoardConfig>::value && std::is_trivially_copyable<BoardConfig>::value,
              "the table reaches members by offset");

namespace {

template <typename T>
constexpr FieldKind kind_of() {
  if constexpr (std::is_same<T, bool>::value) return FieldKind::kBool;
  else if constexpr (std::is_same<T, std::uint8_t>::value) return FieldKind::kU8;
  else if constexpr (std::is_same<T, std::uint16_t>::value) return FieldKind::kU16;
  else if constexpr (std::is_same<T, std::uint32_t>::value) return FieldKind::kU32;
  else if constexpr (std::is_same<T, std::int32_t>::value) return FieldKind::kI32;
  else {
    static_assert(std::is_same<T, float>::value, "a field is bool, u8, u16, u32, i32 or float");
    return FieldKind::kF32;
  }
}

// The kind and offset of a member of BoardConfig, from its path: the kind follows the member's
// type, so a row cannot disagree with its member.
#define FTSKILL_CONFIG_MEMBER(path)                                                                        \
  kind_of<std::remove_cv_t<std::remove_reference_t<decltype(std::declval<BoardConfig&>().path)>>>(), \
      offsetof(BoardConfig, path)

struct FieldTable {
  FieldRow rows[kFieldCount];
  std::size_t count = 0;
};

constexpr void add(FieldTable& t, const char* name, const char* suffix, const char* unit, FieldKind kind,
                   std::size_t member, float min, float max, float default_value,
                   const std::uint32_t* choices = nullptr, std::uint8_t choice_count = 0) {
  FieldRow& r = t.rows[t.count];  // past kFieldCount: not a constant expression, the build stops
  std::size_t n = 0;
  for (const char* p = name; *p != '\0'; ++p) r.name[n++] = *p;
  for (const char* p = suffix; *p != '\0'; ++p) r.name[n++] = *p;
  r.name[n] = '\0';
  r.unit = unit;
  r.kind = kind;
  r.member = static_cast<std::uint16_t>(member);
  r.image_offset = static_cast<std::uint16_t>(kImageHeaderSize + 4 * t.count);
  r.min = min;
  r.max = max;
  r.default_value = default_value;
  r.choices = choices;
  r.choice_count = choice_count;
  ++t.count;
}

// Fields of one array member, element k named prefix + suffixes[k]; each defaults to
// default_value except element `special` (if any), which defaults to special_value.
constexpr void add_array(FieldTable& t, const char* prefix, const char* const* suffixes, int count, const char* unit,
                         std::size_t first_member, float min, float max, float default_value, int special = -1,
                         float special_value = 0.0f) {
  for (int k = 0; k < count; ++k) {
    add(t, prefix, suffixes[k], unit, FieldKind::kF32, first_member + sizeof(float) * static_cast<std::size_t>(k), min,
        max, k == special ? special_value : default_value);
  }
}

constexpr std::uint32_t kBitrates[] = {500000, 1000000};
// Divisors of the telemetry task's 100 Hz, so that the task can send every (100 / rate)th release.
constexpr std::uint32_t kTelemetryRates[] = {1, 2, 4, 5, 10, 20, 25, 50, 100};
constexpr const char* kMatrixRow[kCalibrationAxes] = {"calibration.matrix.fx.", "calibration.matrix.fy.",
                                                      "calibration.matrix.fz.", "calibration.matrix.mx.",
                                                      "calibration.matrix.my.", "calibration.matrix.mz."};
constexpr const char* kChannel[kCalibrationChannels] = {"0", "1", "2", "3", "4", "5", "6", "7"};
constexpr const char* kXyz[3] = {"x", "y", "z"};

// The record, in image order. APPEND ONLY (the version rule, board_config.hpp). Defaults are
// today's development defaults: ApplicationConfig's, ControllerSettings', BoardLinkConfig's ...
// (docs/config.md says where each comes from; the tests check each against its struct).
constexpr FieldTable make_table() {
  FieldTable t{};
  add(t, "can.node_id", "", "id", FTSKILL_CONFIG_MEMBER(can.node_id), 1, 15, 1);
  add(t, "can.bitrate", "", "bit/s", FTSKILL_CONFIG_MEMBER(can.bitrate), 500000, 1000000, 500000, kBitrates, 2);
  add(t, "can.heartbeat_timeout_ms", "", "ms", FTSKILL_CONFIG_MEMBER(can.heartbeat_timeout_ms), 20, 10000, 100);
  add(t, "telemetry.rate_hz", "", "Hz", FTSKILL_CONFIG_MEMBER(telemetry.rate_hz), 1, 100, 100, kTelemetryRates, 9);
  add(t, "calibration.channels", "", "channels", FTSKILL_CONFIG_MEMBER(calibration.channels), 6, 8, 6);
  // The development calibration (development_ft_config()): channel i is axis i, 1 count = 1 mN
  // (forces) or 0.1 mN·m (moments).
  for (int r = 0; r < kCalibrationAxes; ++r) {
    add_array(t, kMatrixRow[r], kChannel, kCalibrationChannels, r < 3 ? "N/count" : "N·m/count",
              offsetof(BoardConfig, calibration.matrix[r]), -1000, 1000, 0.0f, r, r < 3 ? 0.001f : 0.0001f);
  }
  add_array(t, "calibration.offset.", kChannel, kCalibrationChannels, "count", offsetof(BoardConfig, calibration.offset),
            -16777216, 16777216, 0);
  add(t, "full_scale.force_n", "", "N", FTSKILL_CONFIG_MEMBER(full_scale.force_n), 0.01f, 5000, 40);
  add(t, "full_scale.moment_nm", "", "N·m", FTSKILL_CONFIG_MEMBER(full_scale.moment_nm), 0.001f, 500, 2);
  add(t, "full_scale.mz_nm", "", "N·m", FTSKILL_CONFIG_MEMBER(full_scale.mz_nm), 0.001f, 500, 2);
  add(t, "tool.mass_kg", "", "kg", FTSKILL_CONFIG_MEMBER(tool.mass_kg), 0, 100, 0);
  add_array(t, "tool.com_m.", kXyz, 3, "m", offsetof(BoardConfig, tool.com_m), -2, 2, 0);
  add_array(t, "tool.tcp_m.", kXyz, 3, "m", offsetof(BoardConfig, tool.tcp_m), -2, 2, 0);
  add(t, "tool.gravity_from_robot", "", "flag", FTSKILL_CONFIG_MEMBER(tool.gravity_from_robot), 0, 1, 0);
  add(t, "limits.force_n", "", "N", FTSKILL_CONFIG_MEMBER(limits.force_n), 0.1f, 5000, 40);
  add(t, "limits.torque_nm", "", "N·m", FTSKILL_CONFIG_MEMBER(limits.torque_nm), 0.01f, 500, 2);
  add(t, "limits.merit", "", "N", FTSKILL_CONFIG_MEMBER(limits.merit), 0.1f, 5000, 40);
  add(t, "limits.motion_timeout_ms", "", "ms", FTSKILL_CONFIG_MEMBER(limits.motion_timeout_ms), 100, 600000, 2000);
  add(t, "steps.insertion_um", "", "µm", FTSKILL_CONFIG_MEMBER(steps.insertion_um), 1, 65535, 100);
  add(t, "steps.alignment_um", "", "µm", FTSKILL_CONFIG_MEMBER(steps.alignment_um), 1, 65535, 100);
  add(t, "steps.alignment_mdeg", "", "mdeg", FTSKILL_CONFIG_MEMBER(steps.alignment_mdeg), 1, 10000, 100);
  add(t, "steps.descent_um", "", "µm", FTSKILL_CONFIG_MEMBER(steps.descent_um), 1, 65535, 100);
  add(t, "steps.max_descent", "", "steps", FTSKILL_CONFIG_MEMBER(steps.max_descent), 1, 65535, 200);
  add(t, "strategy.default_id", "", "id", FTSKILL_CONFIG_MEMBER(strategy.default_id), 0, 0, 0);
  add(t, "strategy.online_learning", "", "flag", FTSKILL_CONFIG_MEMBER(strategy.online_learning), 0, 1, 1);
  add(t, "strategy.insertion_depth_um", "", "µm", FTSKILL_CONFIG_MEMBER(strategy.insertion_depth_um), 1, 1000000,
      14000);
  add(t, "strategy.learn_min_merit", "", "N", FTSKILL_CONFIG_MEMBER(strategy.learn_min_merit), 0, 5000, 1);
  return t;
}

#undef FTSKILL_CONFIG_MEMBER

constexpr FieldTable kTable = make_table();

constexpr std::size_t size_of(FieldKind k) {
  switch (k) {
    case FieldKind::kBool:
    case FieldKind::kU8: return 1;
    case FieldKind::kU16: return 2;
    case FieldKind::kU32:
    case FieldKind::kI32:
    case FieldKind::kF32: return 4;
  }
  return 0;
}

constexpr float kind_min(FieldKind k) {
  switch (k) {
    case FieldKind::kBool:
    case FieldKind::kU8:
    case FieldKind::kU16:
    case FieldKind::kU32: return 0.0f;
    case FieldKind::kI32: return -16777216.0f;
    case FieldKind::kF32: return -3.0e38f;
  }
  return 0.0f;
}

constexpr float kind_max(FieldKind k) {
  switch (k) {
    case FieldKind::kBool: return 1.0f;
    case FieldKind::kU8: return 255.0f;
    case FieldKind::kU16: return 65535.0f;
    case FieldKind::kU32:
    case FieldKind::kI32: return 16777216.0f;  // integers are held exactly in the row's floats
    case FieldKind::kF32: return 3.0e38f;
  }
  return 0.0f;
}

constexpr bool same_name(const char* a, const char* b) {
  for (; *a != '\0' || *b != '\0'; ++a, ++b) {
    if (*a != *b) return false;
  }
  return true;
}

// What the build proves about the table: every field counted, names unique, members inside the
// record without overlap, ranges ordered and representable, defaults valid.
constexpr bool table_is_sound() {
  if (kTable.count != kFieldCount) return false;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = kTable.rows[i];
    const std::size_t size = size_of(r.kind);
    if (r.name[0] == '\0' || r.member % size != 0 || r.member + size > sizeof(BoardConfig)) return false;
    if (!(r.min <= r.default_value && r.default_value <= r.max)) return false;
    if (r.min < kind_min(r.kind) || r.max > kind_max(r.kind)) return false;
    if (r.kind != FieldKind::kF32) {
      const float whole[3] = {r.min, r.max, r.default_value};
      for (float v : whole) {
        if (static_cast<float>(static_cast<std::int64_t>(v)) != v) return false;
      }
    }
    if (r.choices != nullptr) {
      bool default_listed = false;
      for (std::size_t k = 0; k < r.choice_count; ++k) {
        const auto v = static_cast<float>(r.choices[k]);
        if (v < r.min || v > r.max) return false;
        default_listed = default_listed || v == r.default_value;
      }
      if (!default_listed || static_cast<float>(r.choices[0]) != r.min ||
          static_cast<float>(r.choices[r.choice_count - 1]) != r.max) {
        return false;
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const FieldRow& q = kTable.rows[j];
      if (same_name(q.name, r.name)) return false;
      if (q.member < r.member + size && r.member < q.member + size_of(q.kind)) return false;
    }
  }
  return true;
}
static_assert(table_is_sound(), "config field table: a count, name, member, range or default is wrong");

// The default of a row as its word.
std::uint32_t default_word(const FieldRow& r) {
  if (r.kind == FieldKind::kF32) return float_bits(r.default_value);
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(r.default_value));
}

FieldProblem check_word(const FieldRow& r, std::uint32_t word) {
  if (r.kind == FieldKind::kF32) {
    const float v = bits_float(word);
    return std::isfinite(v) && v >= r.min && v <= r.max ? FieldProblem::kNone : FieldProblem::kOutOfRange;
  }
  // Integers: the word's value as the kind reads it; the row's limits are exact integers below
  // 2^24 (float -> i32 is one instruction on the board; -> i64 would pull in soft double).
  const std::int64_t v = r.kind == FieldKind::kI32 ? static_cast<std::int64_t>(static_cast<std::int32_t>(word))
                                                    : static_cast<std::int64_t>(word);
  if (v < static_cast<std::int32_t>(r.min) || v > static_cast<std::int32_t>(r.max)) return FieldProblem::kOutOfRange;
  if (r.choices == nullptr) return FieldProblem::kNone;
  for (std::size_t k = 0; k < r.choice_count; ++k) {
    if (static_cast<std::int64_t>(r.choices[k]) == v) return FieldProblem::kNone;
  }
  return FieldProblem::kNotAChoice;
}

// Stores a word the row accepts (check_word() passed).
void store(BoardConfig& c, const FieldRow& r, std::uint32_t word) {
  unsigned char* p = reinterpret_cast<unsigned char*>(&c) + r.member;
  switch (r.kind) {
    case FieldKind::kBool: {
      const bool b = word != 0;
      std::memcpy(p, &b, sizeof b);
      break;
    }
    case FieldKind::kU8: {
      const auto v = static_cast<std::uint8_t>(word);
      std::memcpy(p, &v, sizeof v);
      break;
    }
    case FieldKind::kU16: {
      const auto v = static_cast<std::uint16_t>(word);
      std::memcpy(p, &v, sizeof v);
      break;
    }
    case FieldKind::kU32:
    case FieldKind::kI32:
    case FieldKind::kF32: std::memcpy(p, &word, sizeof word); break;
  }
}

std::uint32_t load(const BoardConfig& c, const FieldRow& r) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(&c) + r.member;
  switch (r.kind) {
    case FieldKind::kBool: {
      bool b;
      std::memcpy(&b, p, sizeof b);
      return b ? 1u : 0u;
    }
    case FieldKind::kU8: return *p;
    case FieldKind::kU16: {
      std::uint16_t v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    case FieldKind::kU32:
    case FieldKind::kI32:
    case FieldKind::kF32: break;
  }
  std::uint32_t w;
  std::memcpy(&w, p, sizeof w);
  return w;
}

constexpr std::size_t kFirstMatrixField = 5;  // calibration.matrix.fx.0
static_assert(same_name(kTable.rows[kFirstMatrixField].name, "calibration.matrix.fx.0") &&
                  same_name(kTable.rows[kFirstMatrixField - 1].name, "calibration.channels"),
              "the rules across fields find the matrix here");

ft::CalibrationConfig calibration_of(const BoardConfig& c) {
  ft::CalibrationConfig k{};
  k.channels = c.calibration.channels;
  std::memcpy(k.matrix, c.calibration.matrix, sizeof k.matrix);
  std::memcpy(k.offsets, c.calibration.offset, sizeof k.offsets);
  return k;
}

// The rules across fields (board_config.hpp, "Ranges and rules"); the fields are in range.
FieldError check_across_fields(const BoardConfig& c) {
  for (int r = 0; r < kCalibrationAxes; ++r) {
    for (int ch = c.calibration.channels; ch < kCalibrationChannels; ++ch) {
      if (c.calibration.matrix[r][ch] != 0.0f) {
        return field_error(kFirstMatrixField + static_cast<std::size_t>(r * kCalibrationChannels + ch),
                        FieldProblem::kMustBeZero);
      }
    }
  }
  if (ft::check_calibration(calibration_of(c)) != ft::CalibrationCheck::kOk) {
    return field_error(kFirstMatrixField, FieldProblem::kCalibrationRank);
  }
  return FieldError{};
}

std::uint32_t to_milli(float v) { return static_cast<std::uint32_t>(v * 1000.0f + 0.5f); }  // v in [0, 5000]

}  // namespace

BoardConfig::BoardConfig() {
  for (const FieldRow& r : kTable.rows) store(*this, r, default_word(r));
}

bool operator==(const BoardConfig& a, const BoardConfig& b) {
  for (const FieldRow& r : kTable.rows) {
    if (load(a, r) != load(b, r)) return false;
  }
  return true;
}

const FieldRow& field(std::size_t index) {
  FTSKILL_EXPECT(index < kFieldCount);
  return kTable.rows[index];
}

FieldError field_error(std::size_t index, FieldProblem p) {
  FieldError e;
  e.field = static_cast<std::uint16_t>(index);
  e.name = field(index).name;
  e.problem = p;
  return e;
}

std::size_t find_field(const char* name, std::size_t len) {
  if (name == nullptr || len >= kNameCapacity) return kNoField;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const char* n = kTable.rows[i].name;
    if (std::strncmp(n, name, len) == 0 && n[len] == '\0') return i;
  }
  return kNoField;
}

const char* to_string(FieldProblem p) {
  switch (p) {
    case FieldProblem::kNone: return "ok";
    case FieldProblem::kOutOfRange: return "out of range";
    case FieldProblem::kNotAChoice: return "not an allowed value";
    case FieldProblem::kMustBeZero: return "must be 0 past calibration.channels";
    case FieldProblem::kCalibrationRank: return "calibration matrix rank below 6";
    case FieldProblem::kUnknownName: return "no such field";
    case FieldProblem::kBadText: return "not a number of the field's kind";
  }
  return "unknown";
}

const char* to_string(ImageCheck c) {
  switch (c) {
    case ImageCheck::kOk: return "ok";
    case ImageCheck::kTooShort: return "too short";
    case ImageCheck::kBadMagic: return "bad magic";
    case ImageCheck::kBadCrc: return "bad crc";
    case ImageCheck::kBadVersion: return "unknown format version";
    case ImageCheck::kNewerRecord: return "record of a newer build";
    case ImageCheck::kBadField: return "bad field";
  }
  return "unknown";
}

std::uint32_t field_word(const BoardConfig& c, std::size_t index) { return load(c, field(index)); }

FieldError set_field_word(BoardConfig& c, std::size_t index, std::uint32_t word) {
  const FieldRow& r = field(index);
  const FieldProblem p = check_word(r, word);
  if (p != FieldProblem::kNone) return field_error(index, p);
  store(c, r, word);
  return FieldError{};
}

FieldError validate(const BoardConfig& c) {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldProblem p = check_word(kTable.rows[i], load(c, kTable.rows[i]));
    if (p != FieldProblem::kNone) return field_error(i, p);
  }
  return check_across_fields(c);
}

std::size_t serialise(const BoardConfig& c, std::uint8_t* out, std::size_t cap) {
  if (out == nullptr || cap < kImageSize || !validate(c).ok()) return 0;
  put_le32(out, kImageMagic);
  put_le16(out + 4, kImageFormat);
  put_le16(out + 6, static_cast<std::uint16_t>(kFieldCount));
  for (std::size_t i = 0; i < kFieldCount; ++i) put_le32(out + kTable.rows[i].image_offset, load(c, kTable.rows[i]));
  put_le32(out + kImageSize - 4, crc32(out, kImageSize - 4));
  return kImageSize;
}

ImageResult parse(const std::uint8_t* bytes, std::size_t n, BoardConfig& out) {
  ImageResult result;
  if (bytes == nullptr || n < image_size(0)) {
    result.check = ImageCheck::kTooShort;
    return result;
  }
  if (get_le32(bytes) != kImageMagic) {
    result.check = ImageCheck::kBadMagic;
    return result;
  }
  const std::size_t count = get_le16(bytes + 6);
  const std::size_t length = image_size(count);
  if (n < length) {
    result.check = ImageCheck::kTooShort;
    return result;
  }
  if (get_le32(bytes + length - 4) != crc32(bytes, length - 4)) {
    result.check = ImageCheck::kBadCrc;
    return result;
  }
  if (get_le16(bytes + 4) != kImageFormat) {
    result.check = ImageCheck::kBadVersion;
    return result;
  }
  if (count > kFieldCount) {
    result.check = ImageCheck::kNewerRecord;
    return result;
  }
  BoardConfig next;  // the defaults, for the fields an older record does not carry
  for (std::size_t i = 0; i < count; ++i) {
    result.field = set_field_word(next, i, get_le32(bytes + kTable.rows[i].image_offset));
    if (!result.field.ok()) break;
  }
  if (result.field.ok()) result.field = check_across_fields(next);
  if (!result.field.ok()) {
    result.check = ImageCheck::kBadField;
    return result;
  }
  out = next;
  return result;
}

void apply(const BoardConfig& c, ft::FtConfig& ft) {
  ft.calibration = calibration_of(c);
  ft.tool_load.mass_kg = c.tool.mass_kg;
  ft.tool_load.gravity_from_robot = c.tool.gravity_from_robot;
  for (int a = 0; a < 3; ++a) {
    ft.tool_load.com_m[a] = c.tool.com_m[a];
    ft.tool_frame.origin_m[a] = c.tool.tcp_m[a];
    ft.normalisation.full_scale[a] = c.full_scale.force_n;
    ft.overload.limit[a] = c.limits.force_n;
    ft.overload.limit[3 + a] = c.limits.torque_nm;
  }
  ft.normalisation.full_scale[3] = c.full_scale.moment_nm;
  ft.normalisation.full_scale[4] = c.full_scale.moment_nm;
  ft.normalisation.full_scale[5] = c.full_scale.mz_nm;
}

void apply(const BoardConfig& c, skill::ControllerSettings& s) {
  s.force_limit_mN = to_milli(c.limits.force_n);
  s.torque_limit_mNm = to_milli(c.limits.torque_nm);
  s.merit_limit_milli = to_milli(c.limits.merit);
  s.motion_timeout_us = c.limits.motion_timeout_ms * 1000u;
  s.insertion_step_um = c.steps.insertion_um;
  s.alignment_step_um = c.steps.alignment_um;
  s.alignment_step_mdeg = c.steps.alignment_mdeg;
  s.online_learning = c.strategy.online_learning;
  s.learn_min_merit_milli = to_milli(c.strategy.learn_min_merit);
  const auto step = static_cast<std::uint32_t>(c.steps.insertion_um);
  const std::uint32_t motions = (c.strategy.insertion_depth_um + step - 1) / step;
  s.end_z_minus_motions = static_cast<std::uint16_t>(motions > 65535u ? 65535u : motions);
}

void apply(const BoardConfig& c, skill::KnowledgeAcquisitionSettings& s) {
  s.descent_step_um = c.steps.descent_um;
  s.max_descent_steps = c.steps.max_descent;
}

void apply(const BoardConfig& c, proto::BoardLinkConfig& l) {
  l.node_id = c.can.node_id;
  l.heartbeat_timeout_us = c.can.heartbeat_timeout_ms * 1000u;
}

}  // namespace ftskill::config
