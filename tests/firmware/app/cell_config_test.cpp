// tests/firmware/app/cell_config_test.cpp — the cell record: what it sets in the board's
// configuration, its text form round trip (bit-exact floats), and refusal of malformed records.
#include <cstring>

#include "app/cell_config.hpp"

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

using namespace ftskill;

TEST_GROUP(CellConfig){};

TEST(CellConfig, SetsToolLoadTcpStepsFullScaleAndLearning) {
  CellParameters cell;
  cell.peg_mass_kg = 0.084f;
  cell.peg_length_m = 0.05f;
  cell.insertion_step_um = 250;
  cell.descent_step_um = 200;
  cell.max_descent_steps = 333;
  cell.full_scale_n = 2.0f;
  cell.full_scale_nm = 0.04f;
  cell.online_learning = false;
  const ApplicationConfig c = cell_application_config(cell);
  CHECK_FALSE(c.report_to_console);
  CHECK_EQUAL(0.084f, c.ft.tool_load.mass_kg);
  CHECK_EQUAL(-0.025f, c.ft.tool_load.com_m[2]);
  CHECK_TRUE(c.ft.tool_load.gravity_from_robot);
  CHECK_EQUAL(-0.05f, c.ft.tool_frame.origin_m[2]);
  CHECK_EQUAL(250, c.nnc.controller.insertion_step_um);
  CHECK_EQUAL(200, c.nnc.knowledge_acquisition.descent_step_um);
  CHECK_EQUAL(333, c.nnc.knowledge_acquisition.max_descent_steps);
  for (int i = 0; i < 3; ++i) {
    CHECK_EQUAL(2.0f, c.ft.normalisation.full_scale[i]);
    CHECK_EQUAL(0.04f, c.ft.normalisation.full_scale[3 + i]);
  }
  CHECK_FALSE(c.nnc.controller.online_learning);
  CHECK_EQUAL(c.nnc.knowledge_acquisition.record_merit_milli, c.nnc.controller.learn_min_merit_milli);
}

TEST(CellConfig, ZeroFullScaleKeepsTheFirmwareDefault) {
  const ApplicationConfig defaults;
  const ApplicationConfig c = cell_application_config(CellParameters{});
  for (int i = 0; i < 6; ++i) CHECK_EQUAL(defaults.ft.normalisation.full_scale[i], c.ft.normalisation.full_scale[i]);
}

TEST(CellConfig, MzFullScaleOverridesOnlyMz) {
  CellParameters cell;
  cell.full_scale_n = 2.0f;
  cell.full_scale_nm = 0.4f;
  cell.full_scale_mz_nm = 0.04f;
  const ApplicationConfig c = cell_application_config(cell);
  CHECK_EQUAL(2.0f, c.ft.normalisation.full_scale[2]);
  CHECK_EQUAL(0.4f, c.ft.normalisation.full_scale[3]);
  CHECK_EQUAL(0.4f, c.ft.normalisation.full_scale[4]);
  CHECK_EQUAL(0.04f, c.ft.normalisation.full_scale[5]);
}

TEST(CellConfig, MzFullScaleZeroFollowsTheMomentFullScale) {
  CellParameters cell;
  cell.full_scale_nm = 0.2f;
  CHECK_EQUAL(0.0f, cell.full_scale_mz_nm);
  CHECK_EQUAL(0.2f, cell_application_config(cell).ft.normalisation.full_scale[5]);
}

TEST(CellConfig, AnEightWordRecordKeepsTheMzFullScaleDefault) {
  CellParameters b;
  b.full_scale_mz_nm = 0.07f;
  // A sender that predates the Mz field: mass 0, length 0.05, steps 300/300/400, 2 N, 0.04 N m, learning.
  const char* ok8 = "08000000003D4CCCCD0000012C0000012C00000190400000003D23D70A00000001";
  CHECK_TRUE(decode_cell_parameters(ok8, std::strlen(ok8), b) == Status::kOk);
  CHECK_EQUAL(2.0f, b.full_scale_n);
  CHECK_EQUAL(0.04f, b.full_scale_nm);
  CHECK_EQUAL(0.07f, b.full_scale_mz_nm);
}

TEST(CellConfig, TextFormRoundTripsBitForBit) {
  CellParameters a;
  a.peg_mass_kg = 0.0843749940395f;
  a.peg_length_m = 0.05f;
  a.max_descent_steps = 245;
  a.full_scale_n = 2.0f;
  a.full_scale_nm = 0.4f;
  a.full_scale_mz_nm = 0.04f;
  a.online_learning = false;
  char text[kCellTextMax];
  const std::size_t n = encode_cell_parameters(a, text, sizeof text);
  CHECK_EQUAL(kCellTextMax, n);
  STRNCMP_EQUAL("09", text, 2);
  CellParameters b;
  CHECK_TRUE(decode_cell_parameters(text, n, b) == Status::kOk);
  MEMCMP_EQUAL(&a.peg_mass_kg, &b.peg_mass_kg, sizeof(float));
  MEMCMP_EQUAL(&a.full_scale_nm, &b.full_scale_nm, sizeof(float));
  MEMCMP_EQUAL(&a.full_scale_mz_nm, &b.full_scale_mz_nm, sizeof(float));
  CHECK_EQUAL(a.max_descent_steps, b.max_descent_steps);
  CHECK_EQUAL(a.online_learning, b.online_learning);
  CHECK_EQUAL(0u, encode_cell_parameters(a, text, sizeof text - 1));
}

TEST(CellConfig, AShorterRecordKeepsTheDefaultsOfTheRest) {
  CellParameters b;
  // Two words: mass 1.0f (3F800000) and length 0.1f (3DCCCCCD).
  CHECK_TRUE(decode_cell_parameters("023F8000003DCCCCCD", 18, b) == Status::kOk);
  CHECK_EQUAL(1.0f, b.peg_mass_kg);
  CHECK_EQUAL(0.1f, b.peg_length_m);
  CHECK_EQUAL(CellParameters{}.insertion_step_um, b.insertion_step_um);
  CHECK_TRUE(b.online_learning);
}

TEST(CellConfig, RefusesMalformedRecordsAndKeepsTheCell) {
  CellParameters b;
  b.peg_mass_kg = 0.5f;
  const char* bad[] = {
      "",                     // no count
      "0",                    // short count
      "01",                   // count 1, no word
      "013F80000",            // short word
      "013F80000G",           // not hex
      "0A" "00000000" "00000000" "00000000" "00000000" "00000000" "00000000" "00000000" "00000000" "00000000"
      "00000000",             // ten words: one more than this build knows
      "01BF800000",           // mass -1
      "017F800000",           // mass +inf
      "0200000000" "00000000",// length 0
      "03000000003D4CCCCD00000000",  // insertion step 0
      "08000000003D4CCCCD0000012C0000012C00000190000000000000000000000002",  // learning 2
      "09000000003D4CCCCD0000012C0000012C000001900000000000000000000000017FC00000",  // Mz full scale NaN
      "09000000003D4CCCCD0000012C0000012C00000190000000000000000000000001BF800000",  // Mz full scale -1
  };
  for (const char* t : bad) {
    CHECK_TRUE(decode_cell_parameters(t, std::strlen(t), b) == Status::kInvalidArgument);
    CHECK_EQUAL(0.5f, b.peg_mass_kg);
  }
}
