#include "ft/calibration.hpp"

#include <cmath>

#include <Eigen/LU>

namespace ftskill::ft {

CalibrationCheck check_calibration(const CalibrationConfig& config) {
  if (config.channels < kMinChannels || config.channels > kMaxChannels) return CalibrationCheck::kBadChannelCount;
  Calibration::Matrix m;
  for (int r = 0; r < kAxes; ++r) {
    for (int c = 0; c < kMaxChannels; ++c) {
      const float v = config.matrix[r][c];
      if (!std::isfinite(v)) return CalibrationCheck::kNonFinite;
      if (c >= config.channels && v != 0.0f) return CalibrationCheck::kUnusedColumnSet;
      m(r, c) = v;
    }
  }
  for (int c = 0; c < kMaxChannels; ++c) {
    if (!std::isfinite(config.offsets[c])) return CalibrationCheck::kNonFinite;
  }
  // Rank of M via M M^T (6 x 6), scaled so the threshold is relative to the largest entry: the
  // columns of a real sheet differ by orders of magnitude between force and torque rows.
  Eigen::Matrix<float, kAxes, kAxes> gram = m * m.transpose();
  const float scale = gram.cwiseAbs().maxCoeff();
  if (!(scale > 0.0f) || !std::isfinite(scale)) return CalibrationCheck::kRankDeficient;
  Eigen::Matrix<float, kAxes, 1> d = gram.diagonal().cwiseSqrt();
  for (int i = 0; i < kAxes; ++i) {
    if (!(d(i) > 0.0f)) return CalibrationCheck::kRankDeficient;
  }
  // Row-normalised Gram matrix: its rank is the rank of M, its entries are in [-1, 1].
  const Eigen::Matrix<float, kAxes, kAxes> corr = d.cwiseInverse().asDiagonal() * gram * d.cwiseInverse().asDiagonal();
  Eigen::FullPivLU<Eigen::Matrix<float, kAxes, kAxes>> lu(corr);
  lu.setThreshold(1e-5f);
  if (lu.rank() < kAxes) return CalibrationCheck::kRankDeficient;
  return CalibrationCheck::kOk;
}

CalibrationConfig diagonal_calibration(float counts_per_n, float counts_per_nm) {
  CalibrationConfig c;
  c.channels = 6;
  for (int i = 0; i < 3; ++i) c.matrix[i][i] = 1.0f / counts_per_n;
  for (int i = 3; i < 6; ++i) c.matrix[i][i] = 1.0f / counts_per_nm;
  return c;
}

Status Calibration::configure(const CalibrationConfig& config) {
  last_check_ = check_calibration(config);
  if (last_check_ != CalibrationCheck::kOk) return Status::kInvalidArgument;
  config_ = config;
  for (int r = 0; r < kAxes; ++r) {
    for (int c = 0; c < kMaxChannels; ++c) matrix_(r, c) = config.matrix[r][c];
  }
  for (int c = 0; c < kMaxChannels; ++c) offsets_(c) = c < config.channels ? config.offsets[c] : 0.0f;
  channels_ = config.channels;
  configured_ = true;
  return Status::kOk;
}

Status gauge_counts_for_wrench(const CalibrationConfig& config, const Wrench& w, RawGaugeSample& out) {
  if (check_calibration(config) != CalibrationCheck::kOk) return Status::kInvalidArgument;
  const int n = config.channels;
  Eigen::Matrix<double, kAxes, kMaxChannels> m = Eigen::Matrix<double, kAxes, kMaxChannels>::Zero();
  for (int r = 0; r < kAxes; ++r) {
    for (int c = 0; c < n; ++c) m(r, c) = static_cast<double>(config.matrix[r][c]);
  }
  Eigen::Matrix<double, kAxes, 1> wv;
  wv << static_cast<double>(w.fx), static_cast<double>(w.fy), static_cast<double>(w.fz),
      static_cast<double>(w.mx), static_cast<double>(w.my), static_cast<double>(w.mz);
  for (int i = 0; i < kAxes; ++i) {
    if (!std::isfinite(wv(i))) return Status::kInvalidArgument;
  }
  const Eigen::Matrix<double, kAxes, kAxes> gram = m * m.transpose();
  const Eigen::Matrix<double, kAxes, 1> y = Eigen::FullPivLU<Eigen::Matrix<double, kAxes, kAxes>>(gram).solve(wv);
  const Eigen::Matrix<double, kMaxChannels, 1> x = m.transpose() * y;
  std::int32_t counts[kMaxChannels] = {};
  for (int c = 0; c < n; ++c) {
    const double v = std::round(x(c) + static_cast<double>(config.offsets[c]));
    if (!(v >= -2147483648.0 && v <= 2147483647.0)) return Status::kOutOfRange;
    counts[c] = static_cast<std::int32_t>(v);
  }
  for (int c = 0; c < kMaxChannels; ++c) out.counts[c] = c < n ? counts[c] : 0;
  out.channels = static_cast<std::uint8_t>(n);
  return Status::kOk;
}

}  // namespace ftskill::ft
