// ports/linux/sim/sim_ft_front_end.hpp — the simulated F/T transducer: the cell's contact wrench
// delivered as raw strain-gauge counts through an inverse calibration, with noise and
// quantisation, as a platform FtFrontEnd. The acquisition pipeline (firmware/ft) then runs on it
// exactly as on the board: calibration, tool load, tare, tool frame, filter, normalisation.
//
// What the transducer measures: the wrench of every force on the peg other than the sensor's
// own, in the sensor frame (origin at the peg's top-face centre, the Cell's tool frame):
//   contact wrench (Cell::contact_wrench) + the peg's weight when include_tool_load.
// In static equilibrium this is minus what the sensor exerts on the peg. The peg's weight then
// matches firmware/ft ToolLoadConfig{mass = peg_mass_kg(), com = (0, 0, -L/2),
// gravity_dir = (0, 0, -1)}. Counts = ft::gauge_counts_for_wrench(calibration, w) (the F/T
// module's inverse calibration), plus Gaussian noise of noise_counts (sigma) per channel,
// rounded to a multiple of quantisation_counts.
//
// Timing: one sample every period_us of the given clock (data_ready() when due); a read takes
// the cell's current state (the physics may be mid-move: transients are in the samples).
// Deterministic: the noise comes from a seeded splitmix64 + Box-Muller, no library RNG.
// Thread model: one caller. Cost: read() one contact sum + a 6 x 6 product.
#pragma once

#include <cstdint>

#include "ft/calibration.hpp"
#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "sim/cell.hpp"

namespace ftskill::sim {

// A coupled, well-conditioned 6-gauge calibration like a Maltese-cross transducer's sheet:
// about 0.01 N and 0.0005 N·m a count, offsets of a few hundred counts.
ft::CalibrationConfig default_sim_calibration();

struct SensorModelConfig {
  ft::CalibrationConfig calibration = default_sim_calibration();
  double noise_counts = 0.0;          // Gaussian sigma per channel, counts (>= 0)
  int quantisation_counts = 1;        // counts come in multiples of this (>= 1)
  bool include_tool_load = true;      // add the peg's weight (see above)
  std::uint64_t seed = 1;
  std::uint32_t period_us = 1000;     // 1 kHz (> 0)
};

class SimFtFrontEnd final : public FtFrontEnd {
 public:
  // Throws std::invalid_argument naming the field when the config is invalid (calibration
  // refused by ft::check_calibration, negative noise, quantisation < 1, period 0).
  SimFtFrontEnd(const Cell& cell, const Clock& clock, const SensorModelConfig& config);

  bool data_ready() const override { return clock_.now_us() >= next_us_; }
  // kEmpty when no sample is due; otherwise the sample, timestamped at the clock's now.
  Status read(RawGaugeSample& out) override;

  // The wrench the transducer is measuring now (before counts, noise and quantisation).
  Wrench measured_wrench() const;
  std::uint32_t samples() const { return sequence_; }
  void restart();  // next sample due now, sequence kept (a new episode)

 private:
  double gaussian();

  const Cell& cell_;
  const Clock& clock_;
  SensorModelConfig config_;
  double peg_weight_n_ = 0;
  double peg_com_z_m_ = 0;
  std::uint64_t next_us_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t rng_;
  bool has_spare_ = false;
  double spare_ = 0;
  // The last wrench converted to counts and its counts: while the robot is still (the board's
  // measurement windows) the wrench repeats bit for bit and the 6 x 6 solve is skipped.
  bool has_last_ = false;
  Wrench last_wrench_{};
  RawGaugeSample last_counts_{};
};

}  // namespace ftskill::sim
