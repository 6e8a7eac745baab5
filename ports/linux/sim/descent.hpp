// ports/linux/sim/descent.hpp — seed 003's data: a straight guarded descent onto the part, without
// correction (§5-§6), the F/T samples of its first contact. Used by `ftskill sim --descent-data`.
//
// From the peg's start height above the part (SceneParams::start_height_mm) at the given offset,
// the servo set-point moves down at speed_mm_s (one increment a physics step). The contact wrench
// (tool frame, the board's convention), averaged over the physics steps of each sample period (a
// box anti-aliasing filter: the cell's contacts can switch faster than a slow sample rate), plus
// the sensor's Gaussian noise, is sampled at rate_hz;
// from the first sample whose |F| reaches contact_n, window_samples samples are kept. The descent
// stops there, or when |F| passes max_force_n (the guard), or after max_travel_mm: then the run
// keeps what it has (none when it met nothing, e.g. straight into the hole). With contact_only,
// the samples of the window whose |F| is below contact_n (the peg free in the hole) are left out:
// what the board's contact-state monitor sees.
// Cost: one physics step and one contact evaluation a timestep. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "platform/wrench.hpp"
#include "sim/cell.hpp"

namespace ftskill::sim {

struct DescentSettings {
  double speed_mm_s = 5.0;
  double rate_hz = 1000.0;
  int window_samples = 100;   // the seed's runs of 100 samples (§5.1)
  double contact_n = 1.0;
  double max_force_n = 40.0;
  double max_travel_mm = 12.0;
  double noise_n = 0.02, noise_nm = 0.002;
  bool contact_only = false;
};

// The samples of one descent; `contacted` false when no sample reached contact_n.
struct Descent {
  bool contacted = false;
  std::vector<Wrench> samples;  // timestamp_us: the time after the first contact sample
  int window = 0;  // samples from first contact, kept or not
};

Descent guarded_descent(Cell& cell, const Offset& offset, const DescentSettings& s, std::mt19937_64& rng);

}  // namespace ftskill::sim
