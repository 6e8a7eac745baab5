// ports/linux/sim/sim_ft_front_end.cpp — see sim_ft_front_end.hpp.
#include "sim/sim_ft_front_end.hpp"

#include <cmath>
#include <stdexcept>

namespace ftskill::sim {

ft::CalibrationConfig default_sim_calibration() {
  ft::CalibrationConfig c;
  c.channels = 6;
  // Diagonal sensitivities with a few per cent of cross-talk, as on a real sheet.
  const float force_lsb = 0.01f, moment_lsb = 0.0005f;
  const float coupling[6][6] = {
      {1.00f, 0.03f, -0.02f, 0.01f, 0.00f, 0.02f},  {-0.02f, 1.00f, 0.01f, 0.00f, 0.03f, -0.01f},
      {0.01f, -0.01f, 1.00f, 0.02f, -0.02f, 0.00f}, {0.00f, 0.02f, 0.01f, 1.00f, -0.03f, 0.01f},
      {0.02f, 0.00f, -0.01f, 0.02f, 1.00f, 0.02f},  {-0.01f, 0.01f, 0.00f, -0.02f, 0.01f, 1.00f}};
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 6; ++k) c.matrix[r][k] = coupling[r][k] * (r < 3 ? force_lsb : moment_lsb);
  }
  const float offsets[6] = {312.0f, -145.0f, 870.0f, -60.0f, 220.0f, -410.0f};
  for (int k = 0; k < 6; ++k) c.offsets[k] = offsets[k];
  return c;
}

SimFtFrontEnd::SimFtFrontEnd(const Cell& cell, const Clock& clock, const SensorModelConfig& config)
    : cell_(cell), clock_(clock), config_(config), rng_(config.seed * 0x9E3779B97F4A7C15ull + 1) {
  const ft::CalibrationCheck check = ft::check_calibration(config.calibration);
  if (check != ft::CalibrationCheck::kOk) {
    throw std::invalid_argument(std::string("sensor calibration: ") + ft::to_string(check));
  }
  if (!(config.noise_counts >= 0.0)) throw std::invalid_argument("sensor noise_counts: must be >= 0");
  if (config.quantisation_counts < 1) throw std::invalid_argument("sensor quantisation_counts: must be >= 1");
  if (config.period_us == 0) throw std::invalid_argument("sensor period_us: must be > 0");
  peg_weight_n_ = peg_mass_kg(cell.params()) * 9.80665;
  peg_com_z_m_ = -0.5 * cell.params().peg_length_mm * 1e-3;
  next_us_ = clock.now_us();
}

void SimFtFrontEnd::restart() { next_us_ = clock_.now_us(); }

double SimFtFrontEnd::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  auto uniform = [this] {
    std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  };
  const double u1 = uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * 3.14159265358979323846 * u2);
}

Wrench SimFtFrontEnd::measured_wrench() const {
  Wrench w = cell_.contact_wrench();
  if (config_.include_tool_load) {
    // The peg's weight at its centre of mass (0, 0, zc) of the sensor frame.
    const double g_world[3] = {0.0, 0.0, -peg_weight_n_};
    double g[3];
    cell_.world_vector_in_tool(g_world, g);
    w.fx += static_cast<float>(g[0]);
    w.fy += static_cast<float>(g[1]);
    w.fz += static_cast<float>(g[2]);
    // m = c x f with c = (0, 0, zc).
    w.mx += static_cast<float>(-peg_com_z_m_ * g[1]);
    w.my += static_cast<float>(peg_com_z_m_ * g[0]);
  }
  return w;
}

Status SimFtFrontEnd::read(RawGaugeSample& out) {
  const std::uint64_t now = clock_.now_us();
  if (now < next_us_) return Status::kEmpty;
  RawGaugeSample s;
  const Wrench w = measured_wrench();
  const bool repeats = has_last_ && w.fx == last_wrench_.fx && w.fy == last_wrench_.fy && w.fz == last_wrench_.fz &&
                       w.mx == last_wrench_.mx && w.my == last_wrench_.my && w.mz == last_wrench_.mz;
  if (repeats) {
    s = last_counts_;
  } else {
    if (!ok(ft::gauge_counts_for_wrench(config_.calibration, w, s))) return Status::kIoError;
    has_last_ = true;
    last_wrench_ = w;
    last_counts_ = s;
  }
  for (int k = 0; k < s.channels; ++k) {
    double c = static_cast<double>(s.counts[k]);
    if (config_.noise_counts > 0.0) c += config_.noise_counts * gaussian();
    const double q = config_.quantisation_counts;
    s.counts[k] = static_cast<std::int32_t>(std::lround(c / q) * config_.quantisation_counts);
  }
  s.timestamp_us = now;
  s.sequence = ++sequence_;
  s.device_status = 0;
  out = s;
  // Next sample one period later; a late caller does not get a burst.
  next_us_ += config_.period_us;
  if (next_us_ <= now) next_us_ = now + config_.period_us;
  return Status::kOk;
}

}  // namespace ftskill::sim
