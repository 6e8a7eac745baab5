#include <cstdint>
#include <cstring>

#include "core/text_writer.hpp"

#include "CppUTest/TestHarness.h"

using ftskill::TextWriter;

TEST_GROUP(TextWriter){};

TEST(TextWriter, FormatsIntegersAndHex) {
  char buf[64];
  TextWriter w(buf, sizeof buf);
  w.str("a=").u64(0).str(" b=").u64(18446744073709551615ull).str(" c=").i64(-42).str(" d=").hex32(0xDEADBEEFu);
  STRCMP_EQUAL("a=0 b=18446744073709551615 c=-42 d=deadbeef", w.c_str());
  w.clear();
  w.i64(INT64_MIN);
  STRCMP_EQUAL("-9223372036854775808", w.c_str());
}

TEST(TextWriter, FormatsFixedPointDecimals) {
  char buf[32];
  TextWriter w(buf, sizeof buf);
  w.fixed(12345, 3).ch(' ').fixed(-5, 2).ch(' ').fixed(7, 0).ch(' ').fixed(1000, 3);
  STRCMP_EQUAL("12.345 -0.05 7 1.000", w.c_str());
}

TEST(TextWriter, CutsAtCapacityAndReportsOverflow) {
  char buf[6];
  TextWriter w(buf, sizeof buf);
  w.str("abcdefgh");
  STRCMP_EQUAL("abcde", w.c_str());
  CHECK_EQUAL(5u, w.length());
  CHECK_TRUE(w.overflowed());
}
