// tests/firmware/config/config_test_support.cpp — see config_test_support.hpp.
#include "config_test_support.hpp"

#include <cstdio>

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

namespace ftskill::config::fixture {

void set(BoardConfig& c, const char* name, const char* text) {
  const FieldError e = parse_field(c, name, std::strlen(name), text, std::strlen(text));
  char why[96];
  (void)describe(e, why, sizeof why, name);
  CHECK_TEXT(e.ok(), why);
}

BoardConfig a_cell_record() {
  BoardConfig c;
  set(c, "can.node_id", "7");
  set(c, "can.bitrate", "1000000");
  set(c, "can.heartbeat_timeout_ms", "250");
  set(c, "telemetry.rate_hz", "50");
  set(c, "calibration.channels", "8");
  const char* axes[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  for (int r = 0; r < 6; ++r) {
    for (int ch = 0; ch < 8; ++ch) {
      const double diagonal = r < 3 ? 0.0125 : 0.00075;
      const double v = ch == r ? diagonal : (r + 1) * (ch + 1) * -1.5e-5;
      char name[40];
      char text[32];
      std::snprintf(name, sizeof name, "calibration.matrix.%s.%d", axes[r], ch);
      std::snprintf(text, sizeof text, "%.9g", v);
      set(c, name, text);
    }
  }
  for (int ch = 0; ch < 8; ++ch) {
    char name[40];
    char text[32];
    std::snprintf(name, sizeof name, "calibration.offset.%d", ch);
    std::snprintf(text, sizeof text, "%.1f", 1000.0 * (ch + 1) - 4321.5);
    set(c, name, text);
  }
  set(c, "full_scale.force_n", "2");
  set(c, "full_scale.moment_nm", "0.4");
  set(c, "full_scale.mz_nm", "0.04");
  set(c, "tool.mass_kg", "0.084");
  set(c, "tool.com_m.x", "0.001");
  set(c, "tool.com_m.y", "-0.002");
  set(c, "tool.com_m.z", "-0.025");
  set(c, "tool.tcp_m.x", "0.0005");
  set(c, "tool.tcp_m.y", "-0.0005");
  set(c, "tool.tcp_m.z", "-0.05");
  set(c, "tool.gravity_from_robot", "1");
  set(c, "limits.force_n", "35.5");
  set(c, "limits.torque_nm", "1.75");
  set(c, "limits.merit", "30");
  set(c, "limits.motion_timeout_ms", "1500");
  set(c, "steps.insertion_um", "300");
  set(c, "steps.alignment_um", "150");
  set(c, "steps.alignment_mdeg", "200");
  set(c, "steps.descent_um", "250");
  set(c, "steps.max_descent", "333");
  // strategy.default_id stays 0: the only strategy there is.
  set(c, "strategy.online_learning", "0");
  set(c, "strategy.insertion_depth_um", "42000");
  set(c, "strategy.learn_min_merit", "8");
  return c;
}

std::vector<std::uint8_t> image_of(const std::vector<std::uint32_t>& words, std::uint16_t format, std::uint32_t magic) {
  std::vector<std::uint8_t> b(8 + 4 * words.size() + 4);
  put_le32(b.data(), magic);
  put_le16(b.data() + 4, format);
  put_le16(b.data() + 6, static_cast<std::uint16_t>(words.size()));
  for (std::size_t i = 0; i < words.size(); ++i) put_le32(b.data() + 8 + 4 * i, words[i]);
  put_le32(b.data() + b.size() - 4, crc32(b.data(), b.size() - 4));
  return b;
}

std::vector<std::uint32_t> words_of(const BoardConfig& c) {
  std::vector<std::uint32_t> w;
  for (std::size_t i = 0; i < kFieldCount; ++i) w.push_back(field_word(c, i));
  return w;
}

}  // namespace ftskill::config::fixture
