// tests/ports/linux_capture/dbc_test.cpp — the DBC reader and signal decoder, on the project's
// docs/ftskill.dbc and on hand-made files with known bit layouts.
#include <string>

#include "capture/dbc.hpp"

#include <CppUTest/TestHarness.h>

using namespace ftskill::capture;

TEST_GROUP(Dbc){};

TEST(Dbc, ReadsTheProtocolDbc) {
  const Dbc db = parse_dbc_file(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  CHECK_EQUAL(19u, db.messages.size());
  CHECK_EQUAL(0x1B1u, db.find("FT_PROGRESS")->id);
  const DbcMessage* m = db.find("FT_MOTION");
  CHECK(m != nullptr);
  CHECK_EQUAL(0x101u, m->id);
  CHECK_EQUAL(8u, m->length);
  STRCMP_EQUAL("FTSKILL", m->transmitter.c_str());
  const int p = m->signal_index("Primitive");
  CHECK(p >= 0);
  STRCMP_EQUAL("X-Y-", m->signals[static_cast<std::size_t>(p)].value_name(11));
  CHECK(db.find(0x281, false) == db.find("FT_WRENCH_FORCE"));
  CHECK(db.find(0x281, true) == nullptr);
  STRCMP_EQUAL("50", db.find("ROBOT_HEARTBEAT")->attributes.at("GenMsgCycleTime").c_str());
  CHECK(!db.find("FT_STOP")->comment.empty());
}

TEST(Dbc, DecodesIntelSignedSignalsWithFactor) {
  const Dbc db = parse_dbc_file(FTSKILL_SOURCE_DIR "/docs/ftskill.dbc");
  const DbcMessage* m = db.find("FT_WRENCH_FORCE");
  // Fx = -12.34 N (raw -1234 = 0xFB2E), Fy = 3.00 N, Fz = -327.68 N (raw 0x8000), sample 0xBEEF
  const std::uint8_t data[8] = {0x2E, 0xFB, 0x2C, 0x01, 0x00, 0x80, 0xEF, 0xBE};
  DOUBLES_EQUAL(-12.34, m->signals[0].decode(data, 8), 1e-9);
  DOUBLES_EQUAL(3.0, m->signals[1].decode(data, 8), 1e-9);
  DOUBLES_EQUAL(-327.68, m->signals[2].decode(data, 8), 1e-9);
  DOUBLES_EQUAL(48879.0, m->signals[3].decode(data, 8), 0.0);
}

TEST(Dbc, DecodesMotorolaSignalsAcrossBytes) {
  // Motorola start bit = MSB in DBC numbering: 7|16@0+ is bytes 0..1 big-endian; 3|8@0+ takes
  // the low nibble of byte 0 and the high nibble of byte 1; 15|4@0- is the signed high nibble of byte 1.
  const Dbc db = parse_dbc(
      "BO_ 100 M: 8 N\n"
      " SG_ Be16 : 7|16@0+ (1,0) [0|0] \"\" X\n"
      " SG_ Mid : 3|8@0+ (1,0) [0|0] \"\" X\n"
      " SG_ Nib : 15|4@0- (1,0) [0|0] \"\" X\n"
      " SG_ Tail : 55|16@0+ (0.5,-10) [0|0] \"\" X\n",
      "t.dbc");
  const DbcMessage& m = db.messages[0];
  const std::uint8_t data[8] = {0x12, 0xF4, 0, 0, 0, 0, 0x01, 0x02};
  DOUBLES_EQUAL(0x12F4, m.signals[0].decode(data, 8), 0.0);
  DOUBLES_EQUAL(0x2F, m.signals[1].decode(data, 8), 0.0);
  DOUBLES_EQUAL(-1, m.signals[2].decode(data, 8), 0.0);  // 0xF signed
  DOUBLES_EQUAL(0x0102 * 0.5 - 10, m.signals[3].decode(data, 8), 1e-12);
  CHECK_EQUAL(6u, m.signals[3].lowest_byte);
  CHECK_EQUAL(7u, m.signals[3].highest_byte);
}

TEST(Dbc, DecodesAShortFrameAndFloatSignals) {
  const Dbc db = parse_dbc(
      "BO_ 5 S: 2 N\n SG_ A : 4|8@1+ (1,0) [0|0] \"\" X\n"
      "BO_ 6 F: 4 N\n SG_ V : 0|32@1- (1,0) [0|0] \"\" X\n"
      "SIG_VALTYPE_ 6 V : 1;\n",
      "t.dbc");
  const std::uint8_t a[2] = {0xB0, 0x0A};
  DOUBLES_EQUAL(0xAB, db.messages[0].signals[0].decode(a, 2), 0.0);
  const std::uint8_t f[4] = {0x00, 0x00, 0xC0, 0x3F};  // 1.5f
  DOUBLES_EQUAL(1.5, db.messages[1].signals[0].decode(f, 4), 0.0);
  CHECK(db.messages[0].signals[0].fits(2));
  CHECK_FALSE(db.messages[0].signals[0].fits(1));
}

TEST(Dbc, ReadsExtendedIdsWithBit31) {
  const Dbc db = parse_dbc("BO_ 2566844926 EXT: 8 N\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" X\n", "t.dbc");
  CHECK(db.messages[0].extended);
  CHECK_EQUAL(0x18FEF1FEu, db.messages[0].id);
  CHECK(db.find(0x18FEF1FEu, true) != nullptr);
}

namespace {
std::string error_of(const std::string& text) {
  try {
    (void)parse_dbc(text, "bad.dbc");
  } catch (const DbcError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Dbc, NamesFileLineAndColumnOfErrors) {
  STRCMP_EQUAL("bad.dbc:2:12: expected '|' between start bit and length",
               error_of("BO_ 1 A: 8 N\n SG_ X : 0 8@1+ (1,0) [0|0] \"\" N\n").c_str());
  STRCMP_EQUAL("bad.dbc:1:9: expected ':' after the message name", error_of("BO_ 1 A 8 N\n").c_str());
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X : 0|8@2+ (1,0) [0|0] \"\" N\n").find("bad.dbc:2:") == 0);
  CHECK(error_of(" SG_ X : 0|8@1+ (1,0) [0|0] \"\" N\n").find("SG_ outside a message") != std::string::npos);
}

TEST(Dbc, RefusesWhatItCannotDecodeCorrectly) {
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X m1M : 0|8@1+ (1,0) [0|0] \"\" N\n").find("extended multiplexing") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X m1 : 0|8@1+ (1,0) [0|0] \"\" N\n").find("no multiplexor") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X M : 0|8@1+ (1,0) [0|0] \"\" N\n SG_ Y M : 8|8@1+ (1,0) [0|0] \"\" N\n")
            .find("second multiplexor") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X M : 0|8@1+ (1,0) [0|0] \"\" N\nSG_MUL_VAL_ 1 X X 1-1;\n").find("SG_MUL_VAL_") !=
        std::string::npos);
  CHECK(error_of("BO_ 1 A: 2 N\n SG_ X : 8|16@1+ (1,0) [0|0] \"\" N\n").find("beyond") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\nBO_ 1 B: 8 N\n").find("used twice") != std::string::npos);
  CHECK(error_of("BO_ 4096 A: 8 N\n").find("above 0x7FF") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X : 0|0@1+ (1,0) [0|0] \"\" N\n").find("length") != std::string::npos);
  CHECK(error_of("CM_ BO_ 1 \"never closed;\n").find("not closed") != std::string::npos);
}

TEST(Dbc, MissingFileIsAnError) {
  try {
    (void)parse_dbc_file("/nonexistent.dbc");
    FAIL("no exception");
  } catch (const DbcError& e) {
    CHECK(std::string(e.what()).find("/nonexistent.dbc") != std::string::npos);
  }
}

TEST(Dbc, ReadsSimpleMultiplexingAndTellsWhichSignalsAFrameCarries) {
  const Dbc db = parse_dbc(
      "BO_ 1 A: 8 N\n"
      " SG_ Cmd M : 0|8@1+ (1,0) [0|255] \"\" N\n"
      " SG_ Len m1 : 8|32@1+ (1,0) [0|0] \"\" N\n"
      " SG_ Crc m2 : 8|32@1+ (1,0) [0|0] \"\" N\n"
      " SG_ Tail : 56|8@1+ (1,0) [0|0] \"\" N\n",
      "mux.dbc");
  const DbcMessage& m = db.messages.at(0);
  CHECK_EQUAL(0, m.multiplexor);
  CHECK(m.signals[0].multiplexor);
  CHECK_EQUAL(1, m.signals[1].multiplexed_by);
  CHECK_EQUAL(2, m.signals[2].multiplexed_by);
  CHECK_EQUAL(-1, m.signals[3].multiplexed_by);
  const std::uint8_t one[8] = {1, 0x10, 0, 0, 0, 0, 0, 9};
  CHECK(m.present(0, one, 8));
  CHECK(m.present(1, one, 8));
  CHECK_FALSE(m.present(2, one, 8));
  CHECK(m.present(3, one, 8));
  DOUBLES_EQUAL(16.0, m.signals[1].decode(one, 8), 0.0);
  const std::uint8_t two[8] = {2, 0, 0, 0, 0, 0, 0, 0};
  CHECK_FALSE(m.present(1, two, 8));
  CHECK(m.present(2, two, 8));
}
