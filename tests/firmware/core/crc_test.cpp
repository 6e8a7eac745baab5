// Check values from the CRC catalogue and from AUTOSAR E2E profile 1 (docs/datasheet-facts.md, "CRC check values").
#include <cstdint>
#include <cstring>

#include "core/crc.hpp"

#include "CppUTest/TestHarness.h"

namespace {
const auto* kCheck = reinterpret_cast<const std::uint8_t*>("123456789");
}

TEST_GROUP(Crc){};

TEST(Crc, Crc8SaeJ1850MatchesCatalogueAndE2eVectors) {
  CHECK_EQUAL(0x4B, ftskill::crc8_j1850(kCheck, 9));
  const std::uint8_t zeros[4] = {0, 0, 0, 0};
  const std::uint8_t v2[3] = {0xF2, 0x01, 0x83};
  const std::uint8_t ones[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  CHECK_EQUAL(0x59, ftskill::crc8_j1850(zeros, 4));
  CHECK_EQUAL(0x37, ftskill::crc8_j1850(v2, 3));
  CHECK_EQUAL(0x74, ftskill::crc8_j1850(ones, 4));
}

TEST(Crc, Crc8E2eProfile1VectorWithInitZero) {
  // DataID 0x123 (BOTH: low, high), then 7 data bytes after the CRC byte: counter 0 -> 0xCC.
  std::uint8_t msg[9] = {0x23, 0x01, 0, 0, 0, 0, 0, 0, 0};
  CHECK_EQUAL(0xCC, ftskill::crc8_j1850_update(0x00, msg, sizeof msg));
  msg[2] = 0x01;  // counter 1 in the low nibble of byte 1
  CHECK_EQUAL(0x91, ftskill::crc8_j1850_update(0x00, msg, sizeof msg));
}

TEST(Crc, Crc16CcittFalseCheckValue) { CHECK_EQUAL(0x29B1, ftskill::crc16_ccitt(kCheck, 9)); }

TEST(Crc, Crc32CheckValueAndPiecewiseUpdate) {
  CHECK_EQUAL(0xCBF43926u, ftskill::crc32(kCheck, 9));
  std::uint32_t c = ftskill::crc32_update(0xFFFFFFFFu, kCheck, 4);
  c = ftskill::crc32_update(c, kCheck + 4, 5) ^ 0xFFFFFFFFu;
  CHECK_EQUAL(0xCBF43926u, c);
}
