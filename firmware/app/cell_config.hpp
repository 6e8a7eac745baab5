// firmware/app/cell_config.hpp — the board settings that depend on the work cell (the peg the
// sensor carries, the hole, the normalisation full scale, learning), as one small record that a
// composition root can receive from outside: the simulation builds it from its scene, and the QEMU
// lockstep image gets it from the host over its serial link (record "K", drivers/lockstep), so the
// host build and the board image run the controller with the same settings, bit for bit.
//
// cell_application_config() is the one place that turns a cell into an ApplicationConfig; the
// simulation's simulation_board_config() and the lockstep image both call it.
//
// Text form (the payload of a "K" line): two hex digits N, then N words of eight hex digits, in
// the order to_words() in cell_config.cpp writes them (kCellFieldCount words); a float travels as its IEEE-754 bits, so nothing is rounded. A record
// with fewer words than this build knows keeps the defaults of the rest (so new fields are
// appended, never reordered); one with more words is refused.
// Cost: encode / decode O(fields), no allocation; board-capable.
#pragma once

#include <cstddef>
#include <cstdint>

#include "app/application.hpp"
#include "platform/status.hpp"

namespace ftskill {

struct CellParameters {
  float peg_mass_kg = 0.0f;       // tool load (peg), 0: none
  float peg_length_m = 0.05f;     // CoM at -L/2 on the sensor axis; the TCP (tool frame origin) at -L
  std::uint16_t insertion_step_um = 300;   // the insertion's Z- step
  std::uint16_t descent_step_um = 300;     // the ACQ-PKB exploration's descent step
  std::uint16_t max_descent_steps = 400;   // deep enough to reach the hole's floor
  float full_scale_n = 0.0f;      // normalisation full scale, forces (N); 0: firmware default
  float full_scale_nm = 0.0f;     // moments (N·m); Mx, My, and Mz unless full_scale_mz_nm; 0: firmware default
  bool online_learning = true;    // seed 000 Table III: L_on / L_off
  // Mz's own full scale (N·m); 0: full_scale_nm. Per axis because a peg's tilting moments (Mx, My:
  // the lateral force's lever, up to w/2 * Fz) and its twist (Mz, a rotation offset's corner
  // forces) differ by an order of magnitude: seed §4.2.2 normalises to the maximum contact each
  // component experiences (docs/ft-pipeline.md, "Normalisation").
  float full_scale_mz_nm = 0.0f;
};

// The ApplicationConfig of a board in this cell (console reports off: the host reads frames).
ApplicationConfig cell_application_config(const CellParameters& cell);

constexpr std::size_t kCellFieldCount = 9;
// Longest text form: "NN" + kCellFieldCount * 8 hex digits.
constexpr std::size_t kCellTextMax = 2 + kCellFieldCount * 8;

// Writes the text form into out (no terminator). Returns its length, 0 when cap is too small.
std::size_t encode_cell_parameters(const CellParameters& cell, char* out, std::size_t cap);
// Parses the text form. kInvalidArgument (cell unchanged) for a malformed record, too many words,
// or a value out of range (negative or non-finite mass, length <= 0, steps of 0).
[[nodiscard]] Status decode_cell_parameters(const char* text, std::size_t len, CellParameters& cell);

}  // namespace ftskill
