#include "ft/calibration.hpp"

#include <cmath>

namespace ftskill::ft {

namespace {

// Gaussian elimination with full pivoting on a 6 x 6 system, in place. Returns the rank (pivots
// above tol x the largest |entry|); when the rank is 6 and b is given, b becomes the solution.
// Hand-written rather than Eigen's decompositions: those reference the heap allocator even at
// fixed size (the board image must not link malloc).
template <typename T>
int eliminate(T (&a)[kAxes][kAxes], T* b, T tol) {
  int col_of[kAxes];
  for (int i = 0; i < kAxes; ++i) col_of[i] = i;
  T largest = 0;
  for (const auto& row : a) {
    for (T v : row) largest = std::fabs(v) > largest ? std::fabs(v) : largest;
  }
  if (!(largest > 0)) return 0;
  int rank = 0;
  for (int k = 0; k < kAxes; ++k) {
    int pr = k, pc = k;
    T best = 0;
    for (int r = k; r < kAxes; ++r) {
      for (int c = k; c < kAxes; ++c) {
        if (std::fabs(a[r][c]) > best) {
          best = std::fabs(a[r][c]);
          pr = r;
          pc = c;
        }
      }
    }
    if (!(best > tol * largest)) break;
    ++rank;
    for (int c = 0; c < kAxes; ++c) {
      const T t = a[k][c];
      a[k][c] = a[pr][c];
      a[pr][c] = t;
    }
    if (b != nullptr) {
      const T t = b[k];
      b[k] = b[pr];
      b[pr] = t;
    }
    for (int r = 0; r < kAxes; ++r) {
      const T t = a[r][k];
      a[r][k] = a[r][pc];
      a[r][pc] = t;
    }
    const int tc = col_of[k];
    col_of[k] = col_of[pc];
    col_of[pc] = tc;
    for (int r = k + 1; r < kAxes; ++r) {
      const T f = a[r][k] / a[k][k];
      for (int c = k; c < kAxes; ++c) a[r][c] -= f * a[k][c];
      if (b != nullptr) b[r] -= f * b[k];
    }
  }
  if (rank == kAxes && b != nullptr) {
    T x[kAxes];
    for (int r = kAxes - 1; r >= 0; --r) {
      T v = b[r];
      for (int c = r + 1; c < kAxes; ++c) v -= a[r][c] * x[c];
      x[r] = v / a[r][r];
    }
    for (int i = 0; i < kAxes; ++i) b[col_of[i]] = x[i];
  }
  return rank;
}

}  // namespace

CalibrationCheck check_calibration(const CalibrationConfig& config) {
  if (config.channels < kMinChannels || config.channels > kMaxChannels) return CalibrationCheck::kBadChannelCount;
  for (int r = 0; r < kAxes; ++r) {
    for (int c = 0; c < kMaxChannels; ++c) {
      const float v = config.matrix[r][c];
      if (!std::isfinite(v)) return CalibrationCheck::kNonFinite;
      if (c >= config.channels && v != 0.0f) return CalibrationCheck::kUnusedColumnSet;
    }
  }
  for (int c = 0; c < kMaxChannels; ++c) {
    if (!std::isfinite(config.offsets[c])) return CalibrationCheck::kNonFinite;
  }
  // Rank of M = rank of M M^T (6 x 6). Rows are scaled to unit length first: the torque rows of a
  // real sheet are orders of magnitude below the force rows, and the threshold must be relative.
  float row_norm[kAxes];
  for (int r = 0; r < kAxes; ++r) {
    float s = 0.0f;
    for (int c = 0; c < config.channels; ++c) s += config.matrix[r][c] * config.matrix[r][c];
    row_norm[r] = std::sqrt(s);
    if (!(row_norm[r] > 0.0f) || !std::isfinite(row_norm[r])) return CalibrationCheck::kRankDeficient;
  }
  float corr[kAxes][kAxes];
  for (int i = 0; i < kAxes; ++i) {
    for (int j = 0; j < kAxes; ++j) {
      float s = 0.0f;
      for (int c = 0; c < config.channels; ++c) s += (config.matrix[i][c] / row_norm[i]) * (config.matrix[j][c] / row_norm[j]);
      corr[i][j] = s;
    }
  }
  if (eliminate<float>(corr, nullptr, 1e-5f) < kAxes) return CalibrationCheck::kRankDeficient;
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
  channels_ = config.channels;
  for (int c = 0; c < kMaxChannels; ++c) {
    offsets_[c] = c < channels_ ? config.offsets[c] : 0.0f;
    for (int r = 0; r < kAxes; ++r) columns_[c][r] = c < channels_ ? config.matrix[r][c] : 0.0f;
  }
  configured_ = true;
  return Status::kOk;
}

Status gauge_counts_for_wrench(const CalibrationConfig& config, const Wrench& w, RawGaugeSample& out) {
  if (check_calibration(config) != CalibrationCheck::kOk) return Status::kInvalidArgument;
  const int n = config.channels;
  double y[kAxes] = {static_cast<double>(w.fx), static_cast<double>(w.fy), static_cast<double>(w.fz),
                     static_cast<double>(w.mx), static_cast<double>(w.my), static_cast<double>(w.mz)};
  for (double v : y) {
    if (!std::isfinite(v)) return Status::kInvalidArgument;
  }
  // counts - offsets = M^T (M M^T)^-1 w, the minimum-norm solution (exact inverse when square).
  double gram[kAxes][kAxes];
  for (int i = 0; i < kAxes; ++i) {
    for (int j = 0; j < kAxes; ++j) {
      double s = 0.0;
      for (int c = 0; c < n; ++c) s += static_cast<double>(config.matrix[i][c]) * static_cast<double>(config.matrix[j][c]);
      gram[i][j] = s;
    }
  }
  if (eliminate<double>(gram, y, 1e-13) < kAxes) return Status::kInvalidArgument;
  std::int32_t counts[kMaxChannels] = {};
  for (int c = 0; c < n; ++c) {
    double x = static_cast<double>(config.offsets[c]);
    for (int r = 0; r < kAxes; ++r) x += static_cast<double>(config.matrix[r][c]) * y[r];
    const double v = std::round(x);
    if (!(v >= -2147483648.0 && v <= 2147483647.0)) return Status::kOutOfRange;
    counts[c] = static_cast<std::int32_t>(v);
  }
  for (int c = 0; c < kMaxChannels; ++c) out.counts[c] = c < n ? counts[c] : 0;
  out.channels = static_cast<std::uint8_t>(n);
  return Status::kOk;
}

}  // namespace ftskill::ft
