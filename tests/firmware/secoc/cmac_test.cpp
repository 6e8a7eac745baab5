// tests/firmware/secoc/cmac_test.cpp — Cmac against RFC 4493's vectors, truncation, the no-key
// state and the tag comparison.
#include <cstdint>
#include <cstring>

#include "CppUTest/TestHarness.h"
#include "secoc/cmac.hpp"
#include "secoc/crypto_memory.hpp"
#include "secoc/rfc4493_vectors.hpp"

using namespace ftskill;
using namespace ftskill::secoc;

TEST_GROUP(Cmac) {
  Cmac cmac;
  void setup() override {
    start_crypto_memory();
    CHECK(cmac.start() == Status::kOk);
  }
  void teardown() override { cmac.stop(); }
};

TEST(Cmac, MatchesTheFourRfc4493Examples) {
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  for (const auto& example : rfc4493::kExamples) {
    std::uint8_t mac[kMacBytes] = {};
    CHECK(cmac.mac(rfc4493::kMessage, example.length, mac) == Status::kOk);
    MEMCMP_EQUAL(example.mac, mac, kMacBytes);
  }
}

TEST(Cmac, ThreePartsGiveTheMacOfTheirConcatenation) {
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  std::uint8_t mac[kMacBytes] = {};
  // Example 3 (40 bytes) split across a block boundary and inside one.
  CHECK(cmac.mac(rfc4493::kMessage, 3, rfc4493::kMessage + 3, 17, rfc4493::kMessage + 20, 20, mac) == Status::kOk);
  MEMCMP_EQUAL(rfc4493::kExamples[2].mac, mac, kMacBytes);
}

TEST(Cmac, TheSameContextGivesTheSameMacFrameAfterFrame) {
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  for (int i = 0; i < 100; ++i) {
    std::uint8_t mac[kMacBytes] = {};
    CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kOk);
    MEMCMP_EQUAL(rfc4493::kExamples[1].mac, mac, kMacBytes);
  }
}

TEST(Cmac, TruncationKeepsTheMostSignificantBitsAndZeroesTheRest) {
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  std::uint8_t tag[kMacBytes];
  std::memset(tag, 0xA5, sizeof tag);
  CHECK(cmac.truncated_mac(rfc4493::kMessage, 16, 32, tag) == Status::kOk);
  MEMCMP_EQUAL(rfc4493::kExamples[1].mac, tag, 4);
  BYTES_EQUAL(0xA5, tag[4]);  // nothing written past the tag
  std::memset(tag, 0xFF, sizeof tag);
  CHECK(cmac.truncated_mac(rfc4493::kMessage, 16, 12, tag) == Status::kOk);  // 0x07 0x0a -> 0x07 0x00
  BYTES_EQUAL(0x07, tag[0]);
  BYTES_EQUAL(0x00, tag[1]);
  BYTES_EQUAL(0xFF, tag[2]);
}

TEST(Cmac, WithoutAKeyEveryMacIsRefused) {
  std::uint8_t mac[kMacBytes] = {};
  CHECK_FALSE(cmac.has_key());
  CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kRefused);
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kOk);
  cmac.clear_key();
  CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kRefused);
}

TEST(Cmac, AKeyBeforeStartIsRefused) {
  Cmac fresh;
  CHECK(fresh.set_key(rfc4493::kKey) == Status::kRefused);
  CHECK_FALSE(fresh.has_key());
}

TEST(Cmac, ANewKeyChangesTheMacOnTheSameContext) {
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  std::uint8_t other_key[kKeyBytes] = {};
  other_key[0] = 1;
  std::uint8_t mac[kMacBytes] = {};
  CHECK(cmac.set_key(other_key) == Status::kOk);
  CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kOk);
  CHECK(std::memcmp(mac, rfc4493::kExamples[1].mac, kMacBytes) != 0);
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  CHECK(cmac.mac(rfc4493::kMessage, 16, mac) == Status::kOk);
  MEMCMP_EQUAL(rfc4493::kExamples[1].mac, mac, kMacBytes);
}

TEST(Cmac, TagsCompareOnTheirBitsOnly) {
  const std::uint8_t a[2] = {0xAB, 0xC0};
  const std::uint8_t b[2] = {0xAB, 0xCF};
  CHECK(tags_equal(a, b, 12));
  CHECK_FALSE(tags_equal(a, b, 16));
  for (unsigned bit = 0; bit < 12; ++bit) {
    std::uint8_t c[2] = {a[0], a[1]};
    c[bit / 8] = static_cast<std::uint8_t>(c[bit / 8] ^ (0x80u >> (bit % 8)));
    CHECK_FALSE(tags_equal(a, c, 12));
  }
}
