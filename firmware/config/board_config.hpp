// firmware/config/board_config.hpp — the board's configuration record: what a real cell sets
// (calibration, normalisation full scales, tool load and tool point, limits, steps, CAN node id,
// bit rate and heartbeat timeout, telemetry rate, strategy defaults), one unit, range and default
// a field; its image form (versioned, CRC-32 checked); its text form, field by field, for tools;
// and its conversion into the structs it configures. Its transport (CAN, console) and its
// persistence (flash) are elsewhere; docs/config.md is the user's page.
//
// ONE TABLE
//   Every field is one row of one constant table (board_config.cpp, make_table()): its name as
//   the tools spell it (the member's path, "limits.force_n"; the calibration matrix
//   "calibration.matrix.AXIS.CH", AXIS fx fy fz mx my mz, CH 0..7), unit, kind, minimum, maximum,
//   default (or the list of allowed values), where the member is in BoardConfig and where its word
//   is in the image. validate(), parse(), serialise(), the text form and BoardConfig() read that
//   table and no other list: a field is added by adding a row (and a member). docs/config.md
//   carries the same table, and a test compares the two row by row.
//
// DEFAULTS
//   BoardConfig() is the table's defaults, which are today's development defaults: a board with
//   no stored record that applies BoardConfig() behaves exactly as one built from a default
//   ApplicationConfig (tests/firmware/config, "DefaultRecord..." checks every member of every
//   struct apply() writes). The development calibration (1 count = 1 mN or 0.1 mN·m) is wrong for
//   a real transducer: that is what the record is for.
//
// IMAGE (all little-endian; n = the field count it carries)
//   offset 0        u32 magic 0x46435446 (bytes "FTCF")
//          4        u16 format version, kImageFormat (1)
//          6        u16 n, the number of fields that follow: the image is 12 + 4 n bytes
//          8 + 4 i  field i as one 32-bit word: floats as their IEEE-754 bits, integers and
//                   flags zero-extended (i32 two's complement); FieldRow::image_offset
//          8 + 4 n  u32 CRC-32 (core/crc.hpp, ISO-HDLC) of bytes 0 .. 8 + 4 n - 1
//
// VERSION RULE
//   Fields are only appended, never removed, reordered or given another unit or meaning; the
//   field count is the record's revision. A record with fewer fields than this build knows (an
//   older build wrote it) keeps the defaults of the rest. A record with more (a newer build)
//   is refused, kNewerRecord: this build can neither check nor apply what it does not know, and a
//   board must not run half a configuration. A change that is not an append (a field's unit or
//   meaning) is a new format version; a record of another format version is refused, kBadVersion
//   (this build converts none).
//
// RANGES AND RULES
//   A field's value is valid when it is within [min, max] (and finite), or one of its listed
//   values; flags are 0 or 1. Across fields: a calibration column past calibration.channels must
//   be zero, and the matrix must have rank 6 (ft::check_calibration, what the F/T pipeline's
//   configure() would refuse otherwise). Nothing else is checked across fields; apply() saturates
//   the one conversion that can overflow (insertion depth / step, as ROBOT_COMMAND's argument).
//   A refusal names the field (FieldError) and describe() words it with the range.
//
// USE
//   BoardConfig c;                                   // defaults
//   ImageResult r = parse(bytes, n, c);             // c untouched unless r.ok()
//   FieldError e = parse_field(c, "limits.force_n", 14, "35", 2);  // c untouched unless e.ok()
//   e = validate(c); n = serialise(c, buf, sizeof buf);
//   apply(c, app_config.ft); apply(c, app_config.nnc.controller); ...
//   can.bitrate, telemetry.rate_hz and strategy.default_id configure no firmware struct yet: the
//   composition root reads them from the record (the bxCAN driver's bit rate, the telemetry
//   task's divider, Application::select).
//
// COST AND MEMORY
//   sizeof(BoardConfig) 336 B, the image kImageSize (352 B); the table is constant (flash, 5.1 KB;
//   docs/config.md, "Sizes and costs", has the linked code sizes).
//   parse(): O(fields) plus one CRC over the image and the rank check (a 6 x 6 elimination, about
//   2,000 flops); it builds the result in a local BoardConfig (stack) before copying it out.
//   validate() the same without the CRC. Text: O(fields) name look-up, O(1) per number (a float
//   is formatted by trying 1..9 significant digits, each parsed back). No heap, no exceptions, no
//   state: re-entrant, the caller owns every buffer. Floats through the text form: format
//   then parse gives the same bits; other decimal text is rounded to the nearest float except
//   within about 1e-15 (relative) of a midpoint between two floats.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill::ft {
struct FtConfig;
}
namespace ftskill::skill {
struct ControllerSettings;
struct KnowledgeAcquisitionSettings;
}  // namespace ftskill::skill
namespace ftskill::proto {
struct BoardLinkConfig;
}

namespace ftskill::config {

constexpr int kCalibrationAxes = 6;      // rows: fx fy fz mx my mz (ft::kAxes)
constexpr int kCalibrationChannels = 8;  // columns: gauge channels (ft::kMaxChannels)

// The record. Units in the names where they have one; ranges and defaults are the table's
// (docs/config.md lists them). Members are plain so the composition root can read them; write
// them through the text form or set_field_word() to have them checked, or call validate().
struct BoardConfig {
  BoardConfig();  // the table's defaults (today's development defaults)

  struct Can {
    std::uint8_t node_id;                // 1..15 (docs/conventions.md, "CAN bus and captures")
    std::uint32_t bitrate;               // bit/s: 500000 or 1000000
    std::uint32_t heartbeat_timeout_ms;  // the robot's heartbeat supervision
  } can{};
  struct Telemetry {
    std::uint16_t rate_hz;  // FT_WRENCH_FORCE / _TORQUE: a divisor of 100 (the 10 ms task)
  } telemetry{};
  struct Calibration {
    std::uint8_t channels;  // gauge channels in use, 6..8
    // wrench = matrix (counts - offset): N per count (rows fx fy fz), N·m per count (mx my mz)
    float matrix[kCalibrationAxes][kCalibrationChannels];
    float offset[kCalibrationChannels];  // counts at zero load
  } calibration{};
  struct FullScale {  // normalisation (docs/conventions.md, "Normalised wrench")
    float force_n;    // Fx, Fy, Fz
    float moment_nm;  // Mx, My
    float mz_nm;      // Mz
  } full_scale{};
  struct Tool {
    float mass_kg;            // tool load (the peg); 0: no compensation
    float com_m[3];           // its centre of mass, sensor frame
    float tcp_m[3];           // the tool point (tool frame origin), sensor frame
    bool gravity_from_robot;  // gravity direction from ROBOT_TOOL_ORIENTATION (else fixed -z)
  } tool{};
  struct Limits {
    float force_n;     // |f|: the controller's magnitude limit and the pipeline's per-axis overload
    float torque_nm;   // |m|: the same for moments
    float merit;       // F_limit on the merit figure (N, S = 100: docs/conventions.md)
    std::uint32_t motion_timeout_ms;  // the robot acknowledges a motion within this
  } limits{};
  struct Steps {
    std::int32_t insertion_um;    // Z- step of the insertion
    std::int32_t alignment_um;    // X, Y corrections
    std::int32_t alignment_mdeg;  // Rz corrections
    std::int32_t descent_um;      // the ACQ-PKB exploration's descent step
    std::uint16_t max_descent;    // its steps before kNoContact
  } steps{};
  struct Strategy {
    std::uint8_t default_id;  // 0: seed 000's neural network controller (firmware/nnc)
    bool online_learning;     // seed 000 Table III: L_on / L_off
    std::uint32_t insertion_depth_um;  // the end condition: depth / steps.insertion_um Z- motions
    float learn_min_merit;    // learn a pair only from F_before >= this (N)
  } strategy{};
};

// Equal when every field's word is (floats bit for bit). O(fields).
bool operator==(const BoardConfig& a, const BoardConfig& b);
inline bool operator!=(const BoardConfig& a, const BoardConfig& b) { return !(a == b); }

// ---- The table ----

enum class FieldKind : std::uint8_t { kBool, kU8, kU16, kU32, kI32, kF32 };

constexpr std::size_t kNameCapacity = 32;  // longest name + NUL
constexpr std::size_t kFieldCount = 85;
constexpr std::uint16_t kNoField = 0xFFFF;

// 60 bytes on the board (members ordered for no padding); the table is 85 of them in flash.
struct FieldRow {
  char name[kNameCapacity] = {};  // NUL-terminated
  const char* unit = "";
  // Non-null: the value must be one of choices[0 .. choice_count) (min and max are the ends).
  const std::uint32_t* choices = nullptr;
  // Integer fields hold integers here, exactly (all are below 2^24).
  float min = 0.0f;
  float max = 0.0f;
  float default_value = 0.0f;
  std::uint16_t member = 0;        // offset of the member in BoardConfig
  std::uint16_t image_offset = 0;  // offset of its word in the image: 8 + 4 x index
  FieldKind kind = FieldKind::kF32;
  std::uint8_t choice_count = 0;
};

// Row `index` (< kFieldCount: a larger one is a contract violation). O(1).
const FieldRow& field(std::size_t index);
// The index of the field named name[0 .. len), or kNoField. O(fields x len).
std::size_t find_field(const char* name, std::size_t len);

// ---- Checks ----

enum class FieldProblem : std::uint8_t {
  kNone = 0,
  kOutOfRange,         // outside [min, max], or not finite
  kNotAChoice,         // not one of the field's allowed values
  kMustBeZero,         // a calibration column past calibration.channels is not zero
  kCalibrationRank,    // the matrix's rank is below 6: a wrench direction is invisible
  kUnknownName,        // parse_field: no such field
  kBadText,            // parse_field: not a number of the field's kind
};
const char* to_string(FieldProblem p);

struct [[nodiscard]] FieldError {
  std::uint16_t field = kNoField;  // the row, kNoField when none (or an unknown name)
  const char* name = nullptr;      // the row's name; nullptr when none
  FieldProblem problem = FieldProblem::kNone;
  bool ok() const { return problem == FieldProblem::kNone; }
};

// The error naming field `index` (< kFieldCount, contract) with problem p: what validate(), the
// text form and a transport that sets fields by index report.
FieldError field_error(std::size_t index, FieldProblem p);

// The first rule the record breaks, in table order, then the rules across fields (see the file
// comment); ok() when none. O(fields) plus the rank check.
[[nodiscard]] FieldError validate(const BoardConfig& c);

// One line for a console or a tool, NUL-terminated, e.g. "limits.force_n must be 0.1 .. 5000 N",
// "can.bitrate must be one of 500000, 1000000 bit/s", "no field named limits.forse_n" (for
// kUnknownName pass the name, else nullptr). Returns the length (cut to fit cap, cap >= 1).
std::size_t describe(const FieldError& e, char* out, std::size_t cap, const char* unknown_name = nullptr);
// "min .. max" or "one of a, b, c", in the text form; NUL-terminated; returns the length.
std::size_t format_range(const FieldRow& row, char* out, std::size_t cap);

// A field error as the detail of an image transfer's refusal (configuration mismatch,
// docs/can-protocol.md): the field's index in bits 0-15, the problem in bits 16-23; and back (a
// name only for an index the table has). O(1).
constexpr std::uint32_t refusal_detail(const FieldError& e) {
  return static_cast<std::uint32_t>(e.field) | (static_cast<std::uint32_t>(e.problem) << 16);
}
inline FieldError field_error_of_detail(std::uint32_t detail) {
  const std::size_t index = detail & 0xFFFFu;
  const auto problem = static_cast<FieldProblem>((detail >> 16) & 0xFFu);
  if (index < kFieldCount) return field_error(index, problem);
  FieldError e;
  e.field = static_cast<std::uint16_t>(index);
  e.problem = problem;
  return e;
}

// ---- One field as a word (the image's form; also what a CAN get/set by index carries) ----

std::uint32_t field_word(const BoardConfig& c, std::size_t index);
// Sets field `index` from its word if the word is valid for it (range, choices, kind: a flag
// 0 or 1, a u8 below 256 ...); otherwise changes nothing and says why. Rules across fields are
// validate()'s. index < kFieldCount (contract).
[[nodiscard]] FieldError set_field_word(BoardConfig& c, std::size_t index, std::uint32_t word);

// ---- Text form, field by field (the host tool's get/set, the console) ----

constexpr std::size_t kFieldTextCapacity = 24;  // longest value text + NUL

// Sets the field named name[0 .. name_len) from text[0 .. text_len): a flag "0", "1", "true" or
// "false"; an integer in decimal ("-12", "+3"); a float in decimal with an optional exponent
// ("40", "-0.5", ".25", "1e-4", "2.5E+3"). No spaces, nothing after the number. kUnknownName,
// kBadText, or the range's problem; the config is changed only when ok().
[[nodiscard]] FieldError parse_field(BoardConfig& c, const char* name, std::size_t name_len, const char* text,
                                     std::size_t text_len);
// Field `index`'s value as parse_field() reads it back to the same word (a float in the fewest
// significant digits that do). NUL-terminated; returns the length, 0 if cap < kFieldTextCapacity.
std::size_t format_field(const BoardConfig& c, std::size_t index, char* out, std::size_t cap);

// ---- Image form ----

constexpr std::uint32_t kImageMagic = 0x46435446u;  // bytes "FTCF"
constexpr std::uint16_t kImageFormat = 1;
constexpr std::size_t kImageHeaderSize = 8;
constexpr std::size_t image_size(std::size_t fields) { return kImageHeaderSize + 4 * fields + 4; }
constexpr std::size_t kImageSize = image_size(kFieldCount);

enum class ImageCheck : std::uint8_t {
  kOk = 0,
  kTooShort,     // fewer bytes than a header and a CRC, or than the field count says
  kBadMagic,
  kBadCrc,
  kBadVersion,   // another format version (see the version rule)
  kNewerRecord,  // more fields than this build knows (a newer build wrote it)
  kBadField,     // a field out of its range, or a rule across fields: `field` says which
};
const char* to_string(ImageCheck c);

struct [[nodiscard]] ImageResult {
  ImageCheck check = ImageCheck::kOk;
  FieldError field{};  // for kBadField
  bool ok() const { return check == ImageCheck::kOk; }
};

// Writes c's image (kImageSize bytes, every field of this build). Returns kImageSize, or 0 (out
// untouched) when cap < kImageSize or c fails validate(). O(fields) + CRC.
[[nodiscard]] std::size_t serialise(const BoardConfig& c, std::uint8_t* out, std::size_t cap);
// Reads an image from bytes[0 .. n); bytes past the image's own length are not read. Checks, in
// this order: length of a header, magic, the length its field count implies, CRC, format
// version, field count, every field's range, the rules across fields. ok(): out holds the record
// (fields it does not carry at their defaults). Otherwise out is untouched.
[[nodiscard]] ImageResult parse(const std::uint8_t* bytes, std::size_t n, BoardConfig& out);

// ---- Conversion into what the record configures ----
// Each writes the members listed and leaves every other member of the struct as it was. c must
// be valid (BoardConfig() and every record parse() accepts are; after editing members directly,
// validate() first). O(1) each (the matrix copy is 48 floats).

// calibration (channels, matrix, offsets), tool_load (mass, CoM, gravity_from_robot),
// tool_frame.origin_m (the tool point), normalisation.full_scale, overload.limit (forces
// limits.force_n, moments limits.torque_nm). Not: tare, filter, health, tool_frame.rotation.
void apply(const BoardConfig& c, ft::FtConfig& ft);
// force_limit_mN, torque_limit_mNm, merit_limit_milli (N -> milli-units, rounded to nearest),
// insertion/alignment steps, motion_timeout_us, online_learning, learn_min_merit_milli and
// end_z_minus_motions = ceil(insertion_depth_um / insertion_step_um), at most 65535 (the rule of
// ROBOT_COMMAND's argument, nnc_strategy.cpp).
void apply(const BoardConfig& c, skill::ControllerSettings& s);
// descent_step_um, max_descent_steps.
void apply(const BoardConfig& c, skill::KnowledgeAcquisitionSettings& s);
// node_id, heartbeat_timeout_us.
void apply(const BoardConfig& c, proto::BoardLinkConfig& l);

}  // namespace ftskill::config
