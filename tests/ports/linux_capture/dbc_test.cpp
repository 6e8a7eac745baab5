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
// The first warning the reader gave, "" when none.
std::string error_of(const std::string& text) {
  const Dbc db = parse_dbc(text, "bad.dbc");
  return db.warnings.empty() ? "" : db.warnings.front();
}
}  // namespace

TEST(Dbc, NamesFileLineAndColumnOfErrors) {
  STRCMP_EQUAL("bad.dbc:2:12: expected '|' between start bit and length",
               error_of("BO_ 1 A: 8 N\n SG_ X : 0 8@1+ (1,0) [0|0] \"\" N\n").c_str());
  STRCMP_EQUAL("bad.dbc:1:9: expected ':' after the message name", error_of("BO_ 1 A 8 N\n").c_str());
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X : 0|8@2+ (1,0) [0|0] \"\" N\n").find("bad.dbc:2:") == 0);
  CHECK(error_of(" SG_ X : 0|8@1+ (1,0) [0|0] \"\" N\n").find("SG_ outside a message") != std::string::npos);
}

TEST(Dbc, WarnsAboutDefectsAndDropsWhatItCannotDecode) {
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X m1 : 0|8@1+ (1,0) [0|0] \"\" N\n").find("no multiplexor") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X M : 0|8@1+ (1,0) [0|0] \"\" N\n SG_ Y M : 8|8@1+ (1,0) [0|0] \"\" N\n")
            .find("second multiplexor") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 2 N\n SG_ X : 8|16@1+ (1,0) [0|0] \"\" N\n").find("beyond") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\nBO_ 1 B: 8 N\n").find("used twice") != std::string::npos);
  CHECK(error_of("BO_ 1 A: 8 N\n SG_ X : 0|0@1+ (1,0) [0|0] \"\" N\n").find("length") != std::string::npos);
  CHECK(error_of("CM_ BO_ 1 \"never closed;\n").find("not closed") != std::string::npos);
  CHECK(error_of("BO_ 6 F: 4 N\n SG_ V : 0|16@1- (1,0) [0|0] \"\" X\nSIG_VALTYPE_ 6 V : 1;\n").find("wrong length") !=
        std::string::npos);
  const Dbc db = parse_dbc("BO_ 1 A: 8 N\nBO_ 1 B: 8 N\n SG_ Y : 0|8@1+ (1,0) [0|0] \"\" N\nBO_ 2 C: 2 N\n"
                           " SG_ X : 8|16@1+ (1,0) [0|0] \"\" N\n SG_ Z : 0|8@1+ (1,0) [0|0] \"\" N\n",
                           "bad.dbc");
  CHECK_EQUAL(2u, db.messages.size());  // B (and its signal) dropped
  CHECK(db.messages[0].signals.empty());
  CHECK_EQUAL(1u, db.messages[1].signals.size());  // X dropped, Z kept
  STRCMP_EQUAL("Z", db.messages[1].signals[0].name.c_str());
}

TEST(Dbc, GoesOnAfterAStatementItCannotRead) {
  const Dbc db = parse_dbc(
      "BO_ 1 A: 8 N\n SG_ X : 0|8@1+ (1,0 [0|0] \"\" N\n SG_ Y : 8|8@1+ (1,0) [0|0] \"\" N\n"
      "this is not a statement\n"
      "BO_ 2 B: 8 N\n SG_ Z : 0|8@1+ (2,0) [0|0] \"\" N\n",
      "bad.dbc");
  CHECK_EQUAL(2u, db.warnings.size());
  CHECK(db.warnings[0].find("bad.dbc:2:") == 0);
  CHECK(db.warnings[1].find("bad.dbc:4:") == 0);
  CHECK_EQUAL(1u, db.messages[0].signals.size());
  STRCMP_EQUAL("Y", db.messages[0].signals[0].name.c_str());
  CHECK(db.find(2, false) != nullptr);
}

TEST(Dbc, AMissingSemicolonIsWarnedAndTheStatementKept) {
  const Dbc db = parse_dbc(
      "BO_ 1 A: 8 N\n SG_ X : 0|8@1+ (1,0) [0|0] \"\" N\n"
      "CM_ SG_ 1 X \"the comment\"\n"
      "BA_ \"GenMsgCycleTime\" BO_ 1 50\n"
      "VAL_ 1 X 0 \"off\" 1 \"on\"\n"
      "BO_ 2 B: 8 N\n",
      "semi.dbc");
  CHECK_EQUAL(3u, db.warnings.size());
  CHECK(db.warnings[0].find("missing ';' ending CM_") != std::string::npos);
  STRCMP_EQUAL("the comment", db.messages[0].signals[0].comment.c_str());
  STRCMP_EQUAL("50", db.messages[0].attributes.at("GenMsgCycleTime").c_str());
  STRCMP_EQUAL("on", db.messages[0].signals[0].value_name(1));
  CHECK_EQUAL(2u, db.messages.size());
}

TEST(Dbc, ReadsExtendedMultiplexingWithValueRanges) {
  // Service S (M) selects the sub-function F (m1M: present for S = 1, itself a switch); D is
  // present when F holds 3..5 or 9; E when S is 2 or 4..6 (SG_MUL_VAL_ over the top switch).
  const Dbc db = parse_dbc(
      "BO_ 1 UDS: 8 N\n"
      " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" N\n"
      " SG_ F m1M : 8|8@1+ (1,0) [0|0] \"\" N\n"
      " SG_ D m3 : 16|16@1+ (1,0) [0|0] \"\" N\n"
      " SG_ E m2 : 16|8@1+ (1,0) [0|0] \"\" N\n"
      "SG_MUL_VAL_ 1 F S 1-1;\n"
      "SG_MUL_VAL_ 1 D F 3-5, 9-9;\n"
      "SG_MUL_VAL_ 1 E S 2-2, 4-6;\n",
      "mux.dbc");
  CHECK(db.warnings.empty());
  const DbcMessage& m = db.messages.at(0);
  const std::uint8_t a[8] = {1, 4, 0x34, 0x12, 0, 0, 0, 0};
  CHECK(m.present(1, a, 8));
  CHECK(m.present(2, a, 8));
  CHECK_FALSE(m.present(3, a, 8));
  DOUBLES_EQUAL(0x1234, m.signals[2].decode(a, 8), 0.0);
  const std::uint8_t b[8] = {1, 6, 0, 0, 0, 0, 0, 0};  // F = 6: not in D's ranges
  CHECK_FALSE(m.present(2, b, 8));
  const std::uint8_t c[8] = {5, 4, 0, 0, 0, 0, 0, 0};  // S = 5: no F, so no D either; E is present
  CHECK_FALSE(m.present(1, c, 8));
  CHECK_FALSE(m.present(2, c, 8));
  CHECK(m.present(3, c, 8));
}

TEST(Dbc, ExtendedMultiplexingWithoutRangesUsesTheTopSwitch) {
  const Dbc db = parse_dbc(
      "BO_ 1 A: 8 N\n SG_ S M : 0|8@1+ (1,0) [0|0] \"\" N\n SG_ F m2M : 8|8@1+ (1,0) [0|0] \"\" N\n", "mux.dbc");
  CHECK(db.warnings.empty());
  const std::uint8_t two[8] = {2, 0, 0, 0, 0, 0, 0, 0};
  CHECK(db.messages[0].signals[1].multiplexor);
  CHECK(db.messages[0].present(1, two, 8));
}

TEST(Dbc, ReadsValueTablesByName) {
  const Dbc db = parse_dbc(
      "VAL_TABLE_ OnOff 1 \"on\" 0 \"off\" ;\n"
      "BO_ 1 A: 8 N\n SG_ X : 0|8@1+ (1,0) [0|0] \"\" N\n"
      "VAL_ 1 X OnOff ;\n",
      "vt.dbc");
  CHECK(db.warnings.empty());
  STRCMP_EQUAL("off", db.value_tables.at("OnOff").at(0).c_str());
  STRCMP_EQUAL("on", db.messages[0].signals[0].value_name(1));
}

TEST(Dbc, ReadsWindows1252AndUtf8Text) {
  const Dbc latin = parse_dbc("BO_ 1 A: 8 N\n SG_ T : 0|8@1+ (1,-40) [0|0] \"\xB0" "C\" N\n", "cp.dbc");
  STRCMP_EQUAL("Windows-1252", latin.encoding.c_str());
  STRCMP_EQUAL("\xC2\xB0" "C", latin.messages[0].signals[0].unit.c_str());
  const Dbc utf = parse_dbc("\xEF\xBB\xBF" "BO_ 1 A: 8 N\n SG_ T : 0|8@1+ (1,0) [0|0] \"\xC2\xB5m\" N\n", "u.dbc");
  STRCMP_EQUAL("UTF-8", utf.encoding.c_str());
  CHECK(utf.warnings.empty());
  STRCMP_EQUAL("\xC2\xB5m", utf.messages[0].signals[0].unit.c_str());
}

TEST(Dbc, TakesALargeIdWithoutBit31AsExtendedAndSkipsTheIndependentSignals) {
  const Dbc db = parse_dbc(
      "BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n SG_ Lost : 0|8@1+ (1,0) [0|0] \"\" N\n"
      "BO_ 419360256 J: 8 N\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" N\n",
      "x.dbc");
  CHECK_EQUAL(1u, db.messages.size());
  CHECK(db.messages[0].extended);
  CHECK_EQUAL(419360256u, db.messages[0].id);
  CHECK_EQUAL(1u, db.warnings.size());
  CHECK(db.warnings[0].find("taken as extended") != std::string::npos);
}

TEST(Dbc, ReadsCanFdMessagesUpTo64Bytes) {
  const Dbc db = parse_dbc("BO_ 2147484000 FD: 64 N\n SG_ Last : 504|8@1+ (1,0) [0|0] \"\" N\n"
                           " SG_ Be : 487|16@0- (0.5,0) [0|0] \"\" N\n",
                           "fd.dbc");
  CHECK(db.warnings.empty());
  std::uint8_t d[64] = {};
  d[63] = 0xAB;
  d[60] = 0xFF;
  d[61] = 0xFE;
  DOUBLES_EQUAL(0xAB, db.messages[0].signals[0].decode(d, 64), 0.0);
  DOUBLES_EQUAL(-1.0, db.messages[0].signals[1].decode(d, 64), 0.0);
  CHECK_FALSE(db.messages[0].signals[0].fits(8));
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
