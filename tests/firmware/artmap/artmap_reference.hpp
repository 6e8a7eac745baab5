// tests/firmware/artmap/artmap_reference.hpp — a floating-point Fuzzy ARTMAP written from the
// paper's textbook description (Carpenter et al. 1992), used as the oracle of the integer
// firmware/artmap. It shares no code with it: double arithmetic, divisions, an explicit search
// in order of decreasing choice with resets, the uncommitted node as a real node with w = 1, and
// match tracking with a small epsilon. Host only (std::vector).
//
// Inputs are doubles; the tests feed it the Unorm values the firmware sees (x / 32768), so the
// two must agree exactly. Slow learning rounds each weight to the Unorm grid after the update,
// as the firmware stores weights in that format.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace ftskill::test {

struct ReferenceSettings {
  double rho_a = 0.2, rho_b = 0.9, alpha = 0.001, beta = 1.0;
  bool quantize = true;  // round slow-learning weights to 1/32768
};

class FuzzyArtReference {
 public:
  FuzzyArtReference(std::size_t dims, double rho, double alpha, double beta, bool quantize)
      : dims_(dims), rho_(rho), alpha_(alpha), beta_(beta), quantize_(quantize) {}

  std::vector<double> code(const std::vector<double>& a) const {
    std::vector<double> i(a);
    for (double x : a) i.push_back(1.0 - x);
    return i;
  }
  static double norm(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }
  static std::vector<double> fuzzy_and(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) r[k] = std::min(a[k], b[k]);
    return r;
  }
  double choice(const std::vector<double>& in, const std::vector<double>& w) const {
    return norm(fuzzy_and(in, w)) / (alpha_ + norm(w));
  }
  double match(const std::vector<double>& in, const std::vector<double>& w) const {
    return norm(fuzzy_and(in, w)) / norm(in);
  }
  // Categories in the order the search visits them: decreasing T, the uncommitted node (index
  // size()) included, ties to the lower index.
  std::vector<std::size_t> search_order(const std::vector<double>& in, bool with_uncommitted) const {
    std::vector<std::size_t> order(w_.size() + (with_uncommitted ? 1 : 0));
    std::iota(order.begin(), order.end(), 0);
    const std::vector<double> ones(2 * dims_, 1.0);
    std::vector<double> t(order.size());
    for (std::size_t j = 0; j < order.size(); ++j) t[j] = choice(in, j < w_.size() ? w_[j] : ones);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t[a] > t[b]; });
    return order;
  }
  void learn(std::size_t j, const std::vector<double>& in) {
    if (j == w_.size()) {
      w_.push_back(in);  // fast commit
      return;
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      double v = beta_ * std::min(in[k], w_[j][k]) + (1.0 - beta_) * w_[j][k];
      if (quantize_) {
        // The firmware's storage: w - round((w - m) beta) on the 1/32768 grid.
        const double d_units = (w_[j][k] - std::min(in[k], w_[j][k])) * 32768.0;
        const double step_units = std::floor((d_units * std::round(beta_ * 32768.0) + 16384.0) / 32768.0);
        v = w_[j][k] - step_units / 32768.0;
      }
      w_[j][k] = v;
    }
  }
  std::size_t size() const { return w_.size(); }
  double rho() const { return rho_; }
  const std::vector<double>& weights(std::size_t j) const { return w_[j]; }

 private:
  std::size_t dims_;
  double rho_, alpha_, beta_;
  bool quantize_;
  std::vector<std::vector<double>> w_;
};

class FuzzyArtmapReference {
 public:
  FuzzyArtmapReference(std::size_t dims_a, std::size_t dims_b, const ReferenceSettings& s)
      : s_(s), a_(dims_a, s.rho_a, s.alpha, s.beta, s.quantize), b_(dims_b, s.rho_b, s.alpha, s.beta, s.quantize) {}

  // Returns the ARTb category or -1 (the firmware's kFull/kRefused: nothing learned).
  int learn_class(const std::vector<double>& pattern, std::size_t k) { return learn_a(pattern, k) ? static_cast<int>(k) : -1; }

  int learn(const std::vector<double>& pattern, const std::vector<double>& target) {
    const std::vector<double> ib = b_.code(target);
    std::size_t k = b_.size();
    for (std::size_t j : b_.search_order(ib, true)) {
      if (j == b_.size() || b_.match(ib, b_.weights(j)) >= b_.rho()) {
        k = j;
        break;
      }
    }
    if (!learn_a(pattern, k)) return -1;
    b_.learn(k, ib);
    return static_cast<int>(k);
  }

  // ARTb category predicted in test mode (the committed node of highest choice), or -1 when
  // there is none; familiar: that node passes the base vigilance.
  int predict(const std::vector<double>& pattern, bool* familiar = nullptr) const {
    const std::vector<double> in = a_.code(pattern);
    for (std::size_t j : a_.search_order(in, false)) {
      if (familiar != nullptr) *familiar = a_.match(in, a_.weights(j)) >= s_.rho_a;
      return static_cast<int>(labels_[j]);
    }
    return -1;
  }
  std::size_t categories_a() const { return a_.size(); }
  std::size_t categories_b() const { return b_.size(); }
  std::size_t label(std::size_t j) const { return labels_[j]; }
  const std::vector<double>& weights_a(std::size_t j) const { return a_.weights(j); }

 private:
  bool learn_a(const std::vector<double>& pattern, std::size_t k) {
    const std::vector<double> in = a_.code(pattern);
    double rho = s_.rho_a;
    // Each pass searches afresh from the top: the nodes reset so far stay out because rho only grows.
    while (true) {
      std::size_t chosen = a_.size() + 1;
      for (std::size_t j : a_.search_order(in, true)) {
        if (j == a_.size() || a_.match(in, a_.weights(j)) >= rho) {
          chosen = j;
          break;
        }
      }
      if (chosen == a_.size()) {
        if (rho > 1.0) return false;  // the uncommitted node fails vigilance too
        a_.learn(chosen, in);
        labels_.push_back(k);
        return true;
      }
      if (labels_[chosen] == k) {
        a_.learn(chosen, in);
        return true;
      }
      rho = a_.match(in, a_.weights(chosen)) + 1e-9;  // match tracking
    }
  }

  ReferenceSettings s_;
  FuzzyArtReference a_, b_;
  std::vector<std::size_t> labels_;
};

}  // namespace ftskill::test
