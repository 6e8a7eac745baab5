// ports/linux/sim/descent.cpp — see descent.hpp.
#include "sim/descent.hpp"

#include <cmath>

#include "ft/ft_types.hpp"

namespace ftskill::sim {

Descent guarded_descent(Cell& cell, const Offset& offset, const DescentSettings& s, std::mt19937_64& rng) {
  Descent out;
  cell.reset(offset);
  const double dt = cell.params().timestep_s;
  const double step_m = s.speed_mm_s * 1e-3 * dt;
  const int steps_per_sample = std::max(1, static_cast<int>(std::lround(1.0 / (s.rate_hz * dt))));
  const long long max_steps = static_cast<long long>(s.max_travel_mm * 1e-3 / step_m);
  std::normal_distribution<double> force_noise(0.0, s.noise_n), moment_noise(0.0, s.noise_nm);
  // The mean contact wrench of the physics steps since the previous sample: a box anti-aliasing
  // filter (the cell's contacts can switch faster than a slow sample rate).
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  int summed = 0;
  for (long long i = 1; i <= max_steps; ++i) {
    cell.command_increment(0, 0, -step_m, 0);
    cell.step();
    cell.refresh();
    sum += ft::to_vec6(cell.contact_wrench()).cast<double>();
    ++summed;
    if (i % steps_per_sample != 0) continue;
    Wrench w = ft::to_wrench((sum / summed).cast<float>(), 0);
    sum.setZero();
    summed = 0;
    w.fx += static_cast<float>(force_noise(rng));
    w.fy += static_cast<float>(force_noise(rng));
    w.fz += static_cast<float>(force_noise(rng));
    w.mx += static_cast<float>(moment_noise(rng));
    w.my += static_cast<float>(moment_noise(rng));
    w.mz += static_cast<float>(moment_noise(rng));
    const double f = std::sqrt(static_cast<double>(w.fx) * w.fx + static_cast<double>(w.fy) * w.fy +
                               static_cast<double>(w.fz) * w.fz);
    if (!out.contacted && f < s.contact_n) continue;
    out.contacted = true;
    // The sample's time after the first contact sample: the window's place at the sample rate.
    w.timestamp_us = static_cast<std::uint64_t>(std::llround(out.window * 1e6 / s.rate_hz));
    ++out.window;
    if (!s.contact_only || f >= s.contact_n) out.samples.push_back(w);
    if (out.window >= s.window_samples || f > s.max_force_n) break;
  }
  return out;
}

}  // namespace ftskill::sim
