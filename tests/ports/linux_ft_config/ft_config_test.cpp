// drivers/ft_replay configuration: TOML to FtConfig, errors at the offending key or value.
#include <string>

#include "ft_config/ft_config.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::host;

namespace {
std::string error_of(const std::string& text, std::size_t* line = nullptr, std::size_t* col = nullptr) {
  try {
    (void)parse_ft_config(text, "c.toml");
  } catch (const ConfigError& e) {
    if (line) *line = e.line();
    if (col) *col = e.column();
    return e.what();
  }
  return "";
}
}  // namespace

TEST_GROUP(FtConfigFile) {};

TEST(FtConfigFile, EmptyFileGivesTheDefaults) {
  const ft::FtConfig c = parse_ft_config("", "c.toml");
  DOUBLES_EQUAL(40.0, c.overload.limit[0], 0.0);
  DOUBLES_EQUAL(2.0, c.overload.limit[5], 0.0);
  DOUBLES_EQUAL(100.0, c.normalisation.merit_scale, 0.0);
}

TEST(FtConfigFile, ReadsEveryStage) {
  const ft::FtConfig c = parse_ft_config(R"(
sample_rate_hz = 8000
[calibration]
channels = 6
matrix = [[1e-4,0,0,0,0,0],[0,1e-4,0,0,0,0],[0,0,1e-4,0,0,0],[0,0,0,1e-6,0,0],[0,0,0,0,1e-6,0],[0,0,0,0,0,1e-6]]
offsets = [1, 2, 3, 4, 5, 6]
[filter]
cutoff_hz = [100, 100, 50, 0, 0, 200]
[tare]
window_samples = 512
at_startup = false
drift_action = "retare"
[tool_frame]
rotation = [[0,-1,0],[1,0,0],[0,0,1]]
origin_m = [0, 0, 0.1]
[tool_load]
mass_kg = 0.75
com_m = [0, 0, 0.04]
gravity_from_robot = true
[limits]
force_n = 30
torque_nm = [1, 1, 0.5]
[normalisation]
full_scale_force_n = 20
merit_scale = 1
[health]
stuck_window = 100
device_status_fault_mask = 0x1000
)", "c.toml");
  DOUBLES_EQUAL(8000.0, c.filter.sample_rate_hz, 0.0);
  DOUBLES_EQUAL(1e-6, c.calibration.matrix[5][5], 1e-12);
  DOUBLES_EQUAL(6.0, c.calibration.offsets[5], 0.0);
  DOUBLES_EQUAL(50.0, c.filter.cutoff_hz[2], 0.0);
  CHECK_EQUAL(512u, c.tare.window_samples);
  CHECK_FALSE(c.tare.at_startup);
  CHECK_TRUE(c.tare.drift_action == ft::DriftAction::kRetare);
  DOUBLES_EQUAL(-1.0, c.tool_frame.rotation[0][1], 0.0);
  DOUBLES_EQUAL(0.1, c.tool_frame.origin_m[2], 1e-7);
  DOUBLES_EQUAL(0.75, c.tool_load.mass_kg, 0.0);
  CHECK_TRUE(c.tool_load.gravity_from_robot);
  DOUBLES_EQUAL(30.0, c.overload.limit[1], 0.0);
  DOUBLES_EQUAL(0.5, c.overload.limit[5], 0.0);
  DOUBLES_EQUAL(20.0, c.normalisation.full_scale[2], 0.0);
  DOUBLES_EQUAL(2.0, c.normalisation.full_scale[3], 0.0);
  CHECK_EQUAL(100u, c.health.stuck_window);
  CHECK_EQUAL(0x1000, c.health.device_status_fault_mask);
  ft::FtPipeline p;
  CHECK_TRUE(ok(p.configure(c)));
}

TEST(FtConfigFile, DiagonalCalibrationFromCountsPerUnit) {
  const ft::FtConfig c = parse_ft_config("[calibration]\ncounts_per_force = 1000000\ncounts_per_torque = 1000\n", "c.toml");
  DOUBLES_EQUAL(1e-6, c.calibration.matrix[0][0], 1e-12);
  DOUBLES_EQUAL(1e-3, c.calibration.matrix[3][3], 1e-9);
}

TEST(FtConfigFile, UnknownKeyIsNamedWithItsPosition) {
  std::size_t line = 0, col = 0;
  const std::string msg = error_of("[tare]\nwindow_samples = 10\n  windw = 3\n", &line, &col);
  CHECK_EQUAL(3u, line);
  CHECK_EQUAL(3u, col);
  STRCMP_CONTAINS("unknown key 'tare.windw'", msg.c_str());
}

TEST(FtConfigFile, WrongTypeAndShapeAreNamedAtTheValue) {
  std::size_t line = 0, col = 0;
  std::string msg = error_of("[limits]\nforce_n = \"forty\"\n", &line, &col);
  CHECK_EQUAL(2u, line);
  CHECK_EQUAL(11u, col);
  STRCMP_CONTAINS("limits.force_n: expected a number", msg.c_str());
  msg = error_of("[tool_frame]\norigin_m = [0, 0]\n");
  STRCMP_CONTAINS("c.toml:2:12: tool_frame.origin_m: expected 3 values, found 2", msg.c_str());
  msg = error_of("[calibration]\nmatrix = [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,true,1]]\n");
  STRCMP_CONTAINS("calibration.matrix[5][4]: expected a number", msg.c_str());
  msg = error_of("[tare]\ndrift_action = \"sometimes\"\n");
  STRCMP_CONTAINS("c.toml:2:16: tare.drift_action", msg.c_str());
  msg = error_of("[tare]\nwindow_samples = 0\n");
  STRCMP_CONTAINS("tare.window_samples: 0 outside [1, 1000000]", msg.c_str());
}

TEST(FtConfigFile, SyntaxErrorHasLineAndColumn) {
  std::size_t line = 0;
  const std::string msg = error_of("[filter]\ncutoff_hz = = 3\n", &line);
  CHECK_EQUAL(2u, line);
  STRCMP_CONTAINS("c.toml:2:", msg.c_str());
}

TEST(FtConfigFile, MatrixAndCountsPerUnitTogetherAreRefused) {
  STRCMP_CONTAINS("not both", error_of("[calibration]\ncounts_per_force = 1\ncounts_per_torque = 1\nmatrix = [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]\n").c_str());
}
