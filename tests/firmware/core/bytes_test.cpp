#include <cstdint>

#include "core/bytes.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(Bytes){};

TEST(Bytes, SixteenBitsGoLowByteFirst) {
  std::uint8_t b[2] = {};
  put_le16(b, 0x1234);
  BYTES_EQUAL(0x34, b[0]);
  BYTES_EQUAL(0x12, b[1]);
  LONGS_EQUAL(0x1234, get_le16(b));
}

TEST(Bytes, ThirtyTwoBitsGoLowByteFirst) {
  std::uint8_t b[4] = {};
  put_le32(b, 0xA1B2C3D4u);
  BYTES_EQUAL(0xD4, b[0]);
  BYTES_EQUAL(0xC3, b[1]);
  BYTES_EQUAL(0xB2, b[2]);
  BYTES_EQUAL(0xA1, b[3]);
  UNSIGNED_LONGS_EQUAL(0xA1B2C3D4u, get_le32(b));
}

TEST(Bytes, HighBitsSurviveTheRoundTrip) {
  const std::uint8_t b16[2] = {0xFF, 0xFF};
  LONGS_EQUAL(0xFFFF, get_le16(b16));
  const std::uint8_t b32[4] = {0x00, 0x00, 0x00, 0x80};
  UNSIGNED_LONGS_EQUAL(0x80000000u, get_le32(b32));
}

TEST(Bytes, WritesTouchOnlyTheirBytes) {
  std::uint8_t b[6] = {0xEE, 0xEE, 0xEE, 0xEE, 0xEE, 0xEE};
  put_le32(b + 1, 0);
  BYTES_EQUAL(0xEE, b[0]);
  BYTES_EQUAL(0xEE, b[5]);
  put_le16(b + 2, 0x0102);
  BYTES_EQUAL(0x00, b[1]);
  BYTES_EQUAL(0x02, b[2]);
  BYTES_EQUAL(0x01, b[3]);
  BYTES_EQUAL(0x00, b[4]);
}
