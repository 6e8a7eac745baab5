// tests/firmware/config/config_image_test.cpp — the image form: its layout byte by byte, round
// trips bit for bit, refusal of every corrupted byte and of every short image, the version rule
// (an older record keeps the defaults of what it does not carry, a newer one is refused), and
// that a refused image never changes the record it was to fill.
#include <cstring>
#include <random>
#include <vector>

#include "config/board_config.hpp"
#include "config_test_support.hpp"
#include "core/bytes.hpp"
#include "core/crc.hpp"

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

using namespace ftskill;
using namespace ftskill::config;
using ftskill::config::fixture::bits;

namespace {

std::vector<std::uint8_t> serialised(const BoardConfig& c) {
  std::vector<std::uint8_t> b(kImageSize);
  UNSIGNED_LONGS_EQUAL(kImageSize, serialise(c, b.data(), b.size()));
  return b;
}

// Every field a random value of its range (or choice); the matrix at random is full rank.
BoardConfig random_record(std::mt19937& rng) {
  BoardConfig c;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const FieldRow& r = field(i);
    std::uint32_t w = 0;
    if (r.choices != nullptr) {
      w = r.choices[std::uniform_int_distribution<int>(0, r.choice_count - 1)(rng)];
    } else if (r.kind == FieldKind::kF32) {
      w = bits(std::uniform_real_distribution<float>(r.min, r.max)(rng));
    } else {
      w = static_cast<std::uint32_t>(std::uniform_int_distribution<long long>(static_cast<long long>(r.min),
                                                                             static_cast<long long>(r.max))(rng));
    }
    if (std::strcmp(r.name, "calibration.channels") == 0) w = 8;  // every column may be non-zero
    CHECK_TEXT(set_field_word(c, i, w).ok(), r.name);
  }
  return c;
}

}  // namespace

TEST_GROUP(ConfigImage){};

TEST(ConfigImage, LaysOutMagicVersionCountWordsAndCrc) {
  const BoardConfig c = fixture::a_cell_record();
  const std::vector<std::uint8_t> b = serialised(c);
  CHECK(std::memcmp(b.data(), "FTCF", 4) == 0);
  UNSIGNED_LONGS_EQUAL(1, get_le16(b.data() + 4));
  UNSIGNED_LONGS_EQUAL(kFieldCount, get_le16(b.data() + 6));
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    UNSIGNED_LONGS_EQUAL_TEXT(field_word(c, i), get_le32(b.data() + 8 + 4 * i), field(i).name);
  }
  UNSIGNED_LONGS_EQUAL(crc32(b.data(), kImageSize - 4), get_le32(b.data() + kImageSize - 4));
  CHECK(b == fixture::image_of(fixture::words_of(c)));
  // Floats travel as their IEEE-754 bits, little-endian: 35.5 = 0x420E0000.
  const std::size_t force = find_field("limits.force_n", 14);
  UNSIGNED_LONGS_EQUAL(0x420E0000u, get_le32(b.data() + field(force).image_offset));
}

TEST(ConfigImage, RoundTripsEveryFieldBitForBit) {
  std::mt19937 rng(15);
  std::vector<BoardConfig> records = {BoardConfig{}, fixture::a_cell_record()};
  for (int k = 0; k < 50; ++k) records.push_back(random_record(rng));
  for (const BoardConfig& c : records) {
    CHECK_TRUE(validate(c).ok());
    const std::vector<std::uint8_t> b = serialised(c);
    BoardConfig back;
    CHECK_TRUE(parse(b.data(), b.size(), back).ok());
    CHECK_TRUE(back == c);
    CHECK_EQUAL(0, std::memcmp(back.calibration.matrix, c.calibration.matrix, sizeof c.calibration.matrix));
  }
}

TEST(ConfigImage, SerialiseRefusesAShortBufferAndAnInvalidRecord) {
  std::vector<std::uint8_t> b(kImageSize, 0xAA);
  const BoardConfig good;
  UNSIGNED_LONGS_EQUAL(0, serialise(good, b.data(), kImageSize - 1));
  UNSIGNED_LONGS_EQUAL(0, serialise(good, nullptr, kImageSize));
  BoardConfig bad;
  bad.limits.force_n = -1.0f;
  UNSIGNED_LONGS_EQUAL(0, serialise(bad, b.data(), b.size()));
  for (std::uint8_t v : b) UNSIGNED_LONGS_EQUAL(0xAA, v);
}

// Any one byte changed anywhere is refused: the magic by its check, the field count by the
// length it implies or the CRC it moves, every other byte (the version and the CRC included)
// by the CRC. The record to be filled keeps its values.
TEST(ConfigImage, ACorruptedByteAtEveryOffsetIsRefused) {
  const std::vector<std::uint8_t> good = serialised(fixture::a_cell_record());
  for (std::size_t at = 0; at < good.size(); ++at) {
    for (std::uint8_t flip : {0x01, 0x80, 0xFF}) {
      std::vector<std::uint8_t> b = good;
      b[at] ^= flip;
      BoardConfig out;
      const ImageResult r = parse(b.data(), b.size(), out);
      CHECK_FALSE(r.ok());
      CHECK_TRUE(out == BoardConfig{});
      if (at < 4) {
        CHECK(r.check == ImageCheck::kBadMagic);
      } else if (at == 6 || at == 7) {
        CHECK(r.check == ImageCheck::kTooShort || r.check == ImageCheck::kBadCrc);
      } else {
        CHECK(r.check == ImageCheck::kBadCrc);
      }
    }
  }
}

TEST(ConfigImage, EveryShortImageIsRefused) {
  const std::vector<std::uint8_t> good = serialised(fixture::a_cell_record());
  for (std::size_t n = 0; n < good.size(); ++n) {
    BoardConfig out;
    const ImageResult r = parse(good.data(), n, out);
    CHECK(r.check == ImageCheck::kTooShort);
    CHECK_TRUE(out == BoardConfig{});
  }
  BoardConfig out;
  CHECK(parse(nullptr, kImageSize, out).check == ImageCheck::kTooShort);
}

TEST(ConfigImage, BytesPastTheImageAreNotRead) {
  const BoardConfig c = fixture::a_cell_record();
  std::vector<std::uint8_t> b = serialised(c);
  b.resize(b.size() + 64, 0xFF);  // the rest of an erased flash slot
  BoardConfig out;
  CHECK_TRUE(parse(b.data(), b.size(), out).ok());
  CHECK_TRUE(out == c);
}

// The version rule: a record of an older build (the first k fields, for every k) keeps the
// defaults of the fields it does not carry, not the values the output held before.
TEST(ConfigImage, AnOlderRecordKeepsTheDefaultsOfTheFieldsItDoesNotCarry) {
  const BoardConfig cell = fixture::a_cell_record();
  const std::vector<std::uint32_t> all = fixture::words_of(cell);
  const BoardConfig defaults;
  for (std::size_t k = 0; k <= kFieldCount; ++k) {
    const std::vector<std::uint8_t> b = fixture::image_of(std::vector<std::uint32_t>(all.begin(), all.begin() + k));
    UNSIGNED_LONGS_EQUAL(image_size(k), b.size());
    BoardConfig out = cell;
    out.limits.force_n = 99.0f;  // what was there before does not survive
    const ImageResult r = parse(b.data(), b.size(), out);
    CHECK_TEXT(r.ok(), to_string(r.check));
    for (std::size_t i = 0; i < kFieldCount; ++i) {
      UNSIGNED_LONGS_EQUAL_TEXT(i < k ? field_word(cell, i) : field_word(defaults, i), field_word(out, i), field(i).name);
    }
  }
}

TEST(ConfigImage, ARecordOfANewerBuildIsRefused) {
  std::vector<std::uint32_t> words = fixture::words_of(fixture::a_cell_record());
  for (std::uint32_t extra : {0u, 1u, 0xFFFFFFFFu}) {
    std::vector<std::uint32_t> w = words;
    w.push_back(extra);
    const std::vector<std::uint8_t> b = fixture::image_of(w);
    BoardConfig out;
    const ImageResult r = parse(b.data(), b.size(), out);
    CHECK(r.check == ImageCheck::kNewerRecord);
    CHECK_TRUE(out == BoardConfig{});
  }
}

TEST(ConfigImage, AnotherFormatVersionIsRefused) {
  const std::vector<std::uint32_t> words = fixture::words_of(fixture::a_cell_record());
  for (std::uint16_t format : {0, 2, 0xFFFF}) {
    const std::vector<std::uint8_t> b = fixture::image_of(words, format);
    BoardConfig out;
    CHECK(parse(b.data(), b.size(), out).check == ImageCheck::kBadVersion);
    CHECK_TRUE(out == BoardConfig{});
  }
}

TEST(ConfigImage, ABreachOfARuleAcrossFieldsIsRefusedNamingTheField) {
  std::vector<std::uint32_t> words = fixture::words_of(BoardConfig{});  // six channels
  const std::size_t entry = find_field("calibration.matrix.mz.7", 23);
  words[entry] = bits(1.0f);
  const std::vector<std::uint8_t> b = fixture::image_of(words);
  BoardConfig out;
  const ImageResult r = parse(b.data(), b.size(), out);
  CHECK(r.check == ImageCheck::kBadField);
  CHECK(r.field.problem == FieldProblem::kMustBeZero);
  STRCMP_EQUAL("calibration.matrix.mz.7", r.field.name);
  CHECK_TRUE(out == BoardConfig{});
}
