// tests/firmware/config/field_text_test.cpp — the text form of a field (what `ftskill board
// config get|set` and the console use): format then parse gives the same word for every row; the
// float reader and writer against the C library's strtof as an independent oracle; malformed
// text, unknown names and values out of range are refused naming the field, changing nothing.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "config/board_config.hpp"
#include "config_test_support.hpp"

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

using namespace ftskill;
using namespace ftskill::config;
using ftskill::config::fixture::bits;
using ftskill::config::fixture::from_bits;

namespace {

std::string format(const BoardConfig& c, std::size_t i) {
  char text[kFieldTextCapacity];
  const std::size_t n = format_field(c, i, text, sizeof text);
  CHECK(n > 0 && n < kFieldTextCapacity);
  UNSIGNED_LONGS_EQUAL(n, std::strlen(text));
  return text;
}

FieldError set_text(BoardConfig& c, const char* name, const std::string& text) {
  return parse_field(c, name, std::strlen(name), text.data(), text.size());
}

// format -> parse into a fresh record -> the same word; and the C library reads the text to the
// same float (so the text is a correct decimal of the value, not merely one our reader inverts).
void check_round_trip(const BoardConfig& c, std::size_t i) {
  const FieldRow& r = field(i);
  const std::string text = format(c, i);
  BoardConfig back;
  const FieldError e = set_text(back, r.name, text);
  CHECK_TEXT(e.ok(), (std::string(r.name) + " = " + text).c_str());
  UNSIGNED_LONGS_EQUAL_TEXT(field_word(c, i), field_word(back, i), (std::string(r.name) + " = " + text).c_str());
  if (r.kind == FieldKind::kF32) {
    UNSIGNED_LONGS_EQUAL_TEXT(field_word(c, i), bits(std::strtof(text.c_str(), nullptr)), text.c_str());
  }
}

std::string describe_text(const FieldError& e, const char* name = nullptr) {
  char line[128];
  (void)describe(e, line, sizeof line, name);
  return line;
}

}  // namespace

TEST_GROUP(FieldText){};

TEST(FieldText, FormatThenParseGivesTheSameWordForEveryRowAtItsDefaultEndsAndACellsValue) {
  const BoardConfig defaults;
  const BoardConfig cell = fixture::a_cell_record();
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    check_round_trip(defaults, i);
    check_round_trip(cell, i);
    const FieldRow& r = field(i);
    for (float v : {r.min, r.max}) {
      BoardConfig c;
      const std::uint32_t w = r.kind == FieldKind::kF32 ? bits(v) : static_cast<std::uint32_t>(static_cast<std::int32_t>(v));
      CHECK_TEXT(set_field_word(c, i, w).ok(), r.name);
      check_round_trip(c, i);
    }
  }
}

// Random floats of every float row's range, and random bit patterns there (tiny magnitudes,
// subnormals near 0 in the ranges that hold 0): the writer is exact where it matters.
TEST(FieldText, RandomFloatsOfEveryRangeRoundTrip) {
  std::mt19937 rng(2024);
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    if (r.kind != FieldKind::kF32) continue;
    for (int k = 0; k < 300; ++k) {
      float v = std::uniform_real_distribution<float>(r.min, r.max)(rng);
      if (k % 3 == 0) {
        const float candidate = from_bits(static_cast<std::uint32_t>(rng()));
        if (std::isfinite(candidate) && candidate >= r.min && candidate <= r.max) v = candidate;
      }
      BoardConfig c;
      CHECK(set_field_word(c, i, bits(v)).ok());
      check_round_trip(c, i);
    }
  }
}

TEST(FieldText, FloatsAreWrittenInTheFewestDigitsThatReadBack) {
  BoardConfig c;
  const std::size_t entry = find_field("calibration.matrix.fx.0", 23);
  const std::pair<float, const char*> cases[] = {
      {40.0f, "40"},       {0.001f, "0.001"},   {0.0001f, "0.0001"},      {2.0f, "2"},
      {-0.5f, "-0.5"},     {0.0f, "0"},         {-0.0f, "-0"},            {1.5e-7f, "1.5e-7"},
      {123.456f, "123.456"}, {1e-5f, "0.00001"}, {-999.99f, "-999.99"},  {0.1f, "0.1"},
      {1.17549435e-38f, "1.1754944e-38"}, {1.4e-45f, "1e-45"},
  };
  for (const auto& [v, want] : cases) {
    CHECK(set_field_word(c, entry, bits(v)).ok());
    STRCMP_EQUAL(want, format(c, entry).c_str());
  }
  const std::size_t offset = find_field("calibration.offset.0", 20);
  CHECK(set_field_word(c, offset, bits(-16777216.0f)).ok());
  STRCMP_EQUAL("-16777216", format(c, offset).c_str());
}

// Decimal text as a person types it: the nearest float, as strtof rounds it.
TEST(FieldText, TheReaderRoundsDecimalTextAsStrtofDoes) {
  std::mt19937 rng(7);
  const char* name = "calibration.matrix.fx.0";  // -1000 .. 1000
  for (int k = 0; k < 20000; ++k) {
    const int digits = std::uniform_int_distribution<int>(1, 17)(rng);
    std::string m;
    for (int d = 0; d < digits; ++d) m += static_cast<char>('0' + rng() % 10);
    const int point = std::uniform_int_distribution<int>(0, digits)(rng);
    std::string text = (rng() % 2 ? "-" : "") + m.substr(0, point) + "." + m.substr(point);
    if (k % 4 == 0) text += "e" + std::to_string(std::uniform_int_distribution<int>(-30, 2)(rng));
    if (text == "." || text == "-.") continue;
    const float want = std::strtof(text.c_str(), nullptr);
    BoardConfig c;
    const FieldError e = set_text(c, name, text);
    if (!(std::fabs(want) <= 1000.0f)) {
      CHECK(e.problem == FieldProblem::kOutOfRange);
      continue;
    }
    CHECK_TEXT(e.ok(), text.c_str());
    UNSIGNED_LONGS_EQUAL_TEXT(bits(want), field_word(c, 0 + find_field(name, std::strlen(name))), text.c_str());
  }
}

TEST(FieldText, IntegersAndFlagsReadTheirForms) {
  BoardConfig c;
  CHECK(set_text(c, "can.node_id", "+12").ok());
  UNSIGNED_LONGS_EQUAL(12, c.can.node_id);
  CHECK(set_text(c, "steps.alignment_um", "007").ok());
  LONGS_EQUAL(7, c.steps.alignment_um);
  CHECK(set_text(c, "strategy.online_learning", "false").ok());
  CHECK_FALSE(c.strategy.online_learning);
  CHECK(set_text(c, "strategy.online_learning", "1").ok());
  CHECK_TRUE(c.strategy.online_learning);
  CHECK(set_text(c, "tool.gravity_from_robot", "true").ok());
  CHECK_TRUE(c.tool.gravity_from_robot);
  CHECK(set_text(c, "limits.force_n", "2.5E+1").ok());
  UNSIGNED_LONGS_EQUAL(bits(25.0f), bits(c.limits.force_n));
  CHECK(set_text(c, "limits.force_n", ".5").ok());
  UNSIGNED_LONGS_EQUAL(bits(0.5f), bits(c.limits.force_n));
  CHECK(set_text(c, "limits.force_n", "12.").ok());
  UNSIGNED_LONGS_EQUAL(bits(12.0f), bits(c.limits.force_n));
}

TEST(FieldText, MalformedTextIsRefusedNamingTheFieldAndChangesNothing) {
  const char* for_floats[] = {"", "abc", "1.2.3", "1e", "1e+", "--1", "+-1", " 1", "1 ", "0x10", "40N",
                              ".", "-", "e5", "1,5", "nan", "inf", "1e5e5", "1..2"};
  const char* for_integers[] = {"", "1.5", "1e3", "12a", "1.", "0x1F", " 7", "7 ", "-", "+"};
  const char* for_flags[] = {"yes", "on", "TRUE", "", "1.0"};
  const BoardConfig before;
  for (const char* t : for_floats) {
    BoardConfig c;
    const FieldError e = set_text(c, "limits.force_n", t);
    CHECK_TEXT(e.problem == FieldProblem::kBadText, t);
    STRCMP_EQUAL("limits.force_n", e.name);
    CHECK_TRUE(c == before);
  }
  for (const char* t : for_integers) {
    BoardConfig c;
    CHECK_TEXT(set_text(c, "steps.max_descent", t).problem == FieldProblem::kBadText, t);
    CHECK_TRUE(c == before);
  }
  for (const char* t : for_flags) {
    BoardConfig c;
    CHECK_TEXT(set_text(c, "strategy.online_learning", t).problem == FieldProblem::kBadText, t);
    CHECK_TRUE(c == before);
  }
  BoardConfig c;
  CHECK(parse_field(c, "limits.force_n", 14, nullptr, 0).problem == FieldProblem::kBadText);
}

TEST(FieldText, ValuesOutOfRangeAreRefusedAsSuch) {
  const std::pair<const char*, const char*> cases[] = {
      {"limits.force_n", "5000.001"}, {"limits.force_n", "1e39"},       {"limits.force_n", "-40"},
      {"can.node_id", "16"},          {"can.node_id", "0"},             {"can.node_id", "-1"},
      {"can.node_id", "99999999999"}, {"steps.insertion_um", "65536"}, {"strategy.online_learning", "2"},
      {"strategy.default_id", "1"},   {"calibration.channels", "5"},
  };
  for (const auto& [name, text] : cases) {
    BoardConfig c;
    const FieldError e = set_text(c, name, text);
    CHECK_TEXT(e.problem == FieldProblem::kOutOfRange, (std::string(name) + " = " + text).c_str());
    STRCMP_EQUAL(name, e.name);
    CHECK_TRUE(c == BoardConfig{});
  }
  BoardConfig c;
  CHECK(set_text(c, "can.bitrate", "750000").problem == FieldProblem::kNotAChoice);
}

TEST(FieldText, AnUnknownNameIsRefused) {
  const char* names[] = {"limits.forse_n", "", "limits.force", "limits.force_n_", "LIMITS.FORCE_N",
                         "calibration.matrix.fx.8", "a.name.longer.than.any.field.in.the.table"};
  for (const char* n : names) {
    BoardConfig c;
    const FieldError e = set_text(c, n, "1");
    CHECK_TEXT(e.problem == FieldProblem::kUnknownName, n);
    UNSIGNED_LONGS_EQUAL(kNoField, e.field);
    CHECK(e.name == nullptr);
    CHECK_TRUE(c == BoardConfig{});
  }
  BoardConfig c;
  CHECK(parse_field(c, nullptr, 0, "1", 1).problem == FieldProblem::kUnknownName);
}

TEST(FieldText, ARefusalIsDescribedWithTheFieldAndItsRange) {
  BoardConfig c;
  STRCMP_EQUAL("limits.force_n must be 0.1 .. 5000 N", describe_text(set_text(c, "limits.force_n", "0")).c_str());
  STRCMP_EQUAL("can.bitrate must be one of 500000, 1000000 bit/s",
               describe_text(set_text(c, "can.bitrate", "250000")).c_str());
  STRCMP_EQUAL("can.node_id must be 1 .. 15 id", describe_text(set_text(c, "can.node_id", "x")).c_str());
  STRCMP_EQUAL("tool.gravity_from_robot must be 0 or 1",
               describe_text(set_text(c, "tool.gravity_from_robot", "3")).c_str());
  STRCMP_EQUAL("full_scale.moment_nm must be 0.001 .. 500 N·m",
               describe_text(set_text(c, "full_scale.moment_nm", "0.0001")).c_str());
  STRCMP_EQUAL("no field named limits.forse_n",
               describe_text(set_text(c, "limits.forse_n", "1"), "limits.forse_n").c_str());
  c.calibration.matrix[5][6] = 1.0f;
  STRCMP_EQUAL("calibration.matrix.mz.6 must be 0 past calibration.channels", describe_text(validate(c)).c_str());
  BoardConfig flat;
  flat.calibration.matrix[5][5] = 0.0f;
  STRCMP_EQUAL("calibration.matrix: rank below 6 (a wrench direction cannot be measured)",
               describe_text(validate(flat)).c_str());
  STRCMP_EQUAL("ok", describe_text(FieldError{}).c_str());
  char tiny[8];
  UNSIGNED_LONGS_EQUAL(7, describe(set_text(c, "limits.force_n", "0"), tiny, sizeof tiny));
  STRCMP_EQUAL("limits.", tiny);
}

TEST(FieldText, FormatFieldRefusesABufferThatMayNotHoldTheText) {
  char small[kFieldTextCapacity - 1];
  UNSIGNED_LONGS_EQUAL(0, format_field(BoardConfig{}, 0, small, sizeof small));
  UNSIGNED_LONGS_EQUAL(0, format_field(BoardConfig{}, 0, nullptr, kFieldTextCapacity));
}
