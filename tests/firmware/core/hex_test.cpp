#include <cstdint>

#include "core/hex.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(Hex){};

TEST(Hex, EveryNibbleHasItsDigitInBothCases) {
  const char* upper = "0123456789ABCDEF";
  const char* lower = "0123456789abcdef";
  for (unsigned n = 0; n < 16; ++n) {
    BYTES_EQUAL(upper[n], hex_digit(n));
    BYTES_EQUAL(lower[n], hex_digit(n, true));
  }
}

TEST(Hex, DigitIgnoresBitsAboveTheNibble) { BYTES_EQUAL('A', hex_digit(0xFAu)); }

TEST(Hex, ValueReadsBothCasesAndRefusesTheRest) {
  for (unsigned n = 0; n < 16; ++n) {
    LONGS_EQUAL(static_cast<long>(n), hex_value(hex_digit(n)));
    LONGS_EQUAL(static_cast<long>(n), hex_value(hex_digit(n, true)));
  }
  LONGS_EQUAL(-1, hex_value('g'));
  LONGS_EQUAL(-1, hex_value('G'));
  LONGS_EQUAL(-1, hex_value(' '));
  LONGS_EQUAL(-1, hex_value('/'));  // the character before '0'
  LONGS_EQUAL(-1, hex_value(':'));  // the character after '9'
  LONGS_EQUAL(-1, hex_value('@'));  // before 'A'
  LONGS_EQUAL(-1, hex_value('`'));  // before 'a'
  LONGS_EQUAL(-1, hex_value('\0'));
}

TEST(Hex, WriteSpellsTheLowDigitsMostSignificantFirst) {
  char out[9] = "........";
  write_hex(std::uint32_t{0x12AB}, 4, out);
  STRCMP_EQUAL("12AB....", out);
  write_hex(std::uint32_t{0xDEADBEEF}, 8, out);
  STRCMP_EQUAL("DEADBEEF", out);
  write_hex(std::uint32_t{0x7}, 2, out);
  STRCMP_EQUAL("07ADBEEF", out);
  char wide[17] = {};
  write_hex(std::uint64_t{0x0123456789ABCDEFull}, 16, wide);
  STRCMP_EQUAL("0123456789ABCDEF", wide);
}

TEST(Hex, ReadTakesExactlyItsDigitsInEitherCase) {
  std::uint32_t v = 0;
  CHECK(read_hex("deadBEEFxyz", 8, v));
  UNSIGNED_LONGS_EQUAL(0xDEADBEEFu, v);
  CHECK(read_hex("12", 1, v));
  UNSIGNED_LONGS_EQUAL(1u, v);
  std::uint64_t w = 0;
  CHECK(read_hex("FFFFFFFFFFFFFFFF", 16, w));
  CHECK(w == ~std::uint64_t{0});
}

TEST(Hex, ReadRefusesANonDigitAndLeavesTheValue) {
  std::uint32_t v = 7;
  CHECK_FALSE(read_hex("12G4", 4, v));
  UNSIGNED_LONGS_EQUAL(7u, v);
  CHECK_FALSE(read_hex("1 ", 2, v));
  UNSIGNED_LONGS_EQUAL(7u, v);
}

TEST(Hex, DigitsBeyondTheWidthAreLeadingZerosAndPushTheFirstOnesOut) {
  char out[11] = {};
  write_hex(std::uint32_t{0xABCDEF12u}, 10, out);
  STRCMP_EQUAL("00ABCDEF12", out);
  std::uint16_t v = 0;
  CHECK(read_hex("12345", 5, v));
  LONGS_EQUAL(0x2345, v);
}
