// firmware/app/cell_config.cpp — see cell_config.hpp.
#include "app/cell_config.hpp"

#include <cmath>
#include <cstring>

#include "core/bytes.hpp"
#include "core/hex.hpp"

namespace ftskill {
namespace {

// The words of a record, in record order (kCellFieldCount of them; new fields are appended).
void to_words(const CellParameters& c, std::uint32_t (&w)[kCellFieldCount]) {
  w[0] = float_bits(c.peg_mass_kg);
  w[1] = float_bits(c.peg_length_m);
  w[2] = c.insertion_step_um;
  w[3] = c.descent_step_um;
  w[4] = c.max_descent_steps;
  w[5] = float_bits(c.full_scale_n);
  w[6] = float_bits(c.full_scale_nm);
  w[7] = c.online_learning ? 1u : 0u;
  w[8] = float_bits(c.full_scale_mz_nm);
}

void from_word(std::size_t i, std::uint32_t v, CellParameters& c) {
  switch (i) {
    case 0: c.peg_mass_kg = bits_float(v); break;
    case 1: c.peg_length_m = bits_float(v); break;
    case 2: c.insertion_step_um = static_cast<std::uint16_t>(v); break;
    case 3: c.descent_step_um = static_cast<std::uint16_t>(v); break;
    case 4: c.max_descent_steps = static_cast<std::uint16_t>(v); break;
    case 5: c.full_scale_n = bits_float(v); break;
    case 6: c.full_scale_nm = bits_float(v); break;
    case 7: c.online_learning = v != 0; break;
    case 8: c.full_scale_mz_nm = bits_float(v); break;
    default: break;
  }
}

bool field_in_range(std::size_t i, std::uint32_t v) {
  switch (i) {
    case 0: return std::isfinite(bits_float(v)) && bits_float(v) >= 0.0f;
    case 1: return std::isfinite(bits_float(v)) && bits_float(v) > 0.0f;
    case 2: case 3: case 4: return v >= 1u && v <= 0xFFFFu;
    case 5: case 6: case 8: return std::isfinite(bits_float(v)) && bits_float(v) >= 0.0f;
    case 7: return v <= 1u;
    default: return false;
  }
}

}  // namespace

ApplicationConfig cell_application_config(const CellParameters& cell) {
  ApplicationConfig c;
  c.report_to_console = false;
  c.configuration = proto::ConfigurationState::kConfigured;  // the cell's record, not the defaults
  const float l = cell.peg_length_m;
  c.ft.tool_load.mass_kg = cell.peg_mass_kg;
  c.ft.tool_load.com_m[2] = -0.5f * l;
  c.ft.tool_load.gravity_from_robot = true;  // gravity direction from ROBOT_TOOL_ORIENTATION
  c.ft.tool_frame.origin_m[2] = -l;          // moments about the peg tip (the fuzzy rules' TCP)
  c.nnc.controller.insertion_step_um = cell.insertion_step_um;
  c.nnc.knowledge_acquisition.descent_step_um = cell.descent_step_um;
  c.nnc.knowledge_acquisition.max_descent_steps = cell.max_descent_steps;
  for (int i = 0; i < 3; ++i) {
    if (cell.full_scale_n > 0.0f) c.ft.normalisation.full_scale[i] = cell.full_scale_n;
    if (cell.full_scale_nm > 0.0f) c.ft.normalisation.full_scale[3 + i] = cell.full_scale_nm;
  }
  if (cell.full_scale_mz_nm > 0.0f) c.ft.normalisation.full_scale[5] = cell.full_scale_mz_nm;
  c.nnc.controller.online_learning = cell.online_learning;
  // Seed §3.2.1 "minimum force value" of on-line learning: the firmness the PKB is recorded at.
  c.nnc.controller.learn_min_merit_milli = c.nnc.knowledge_acquisition.record_merit_milli;
  return c;
}

std::size_t encode_cell_parameters(const CellParameters& cell, char* out, std::size_t cap) {
  if (out == nullptr || cap < kCellTextMax) return 0;
  std::uint32_t w[kCellFieldCount];
  to_words(cell, w);
  std::size_t n = 0;
  write_hex(static_cast<std::uint32_t>(kCellFieldCount), 2, out + n);
  n += 2;
  for (std::uint32_t v : w) {
    write_hex(v, 8, out + n);
    n += 8;
  }
  return n;
}

Status decode_cell_parameters(const char* text, std::size_t len, CellParameters& cell) {
  std::uint32_t count = 0;
  if (text == nullptr || len < 2 || !read_hex(text, 2, count)) return Status::kInvalidArgument;
  if (count > kCellFieldCount || len != 2 + static_cast<std::size_t>(count) * 8) return Status::kInvalidArgument;
  CellParameters next = cell;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t v = 0;
    if (!read_hex(text + 2 + i * 8, 8, v) || !field_in_range(i, v)) return Status::kInvalidArgument;
    from_word(i, v, next);
  }
  cell = next;
  return Status::kOk;
}

}  // namespace ftskill
