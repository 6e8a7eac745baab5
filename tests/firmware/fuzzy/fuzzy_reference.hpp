// tests/firmware/fuzzy/fuzzy_reference.hpp — a double-precision reference of seed 000 §4.2.2,
// written from the seed's text independently of firmware/fuzzy: the membership code branch for
// branch, and the rules from the seed's product formulas as text ("X_pos = F_xpos * F_ymed * ...").
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace ftskill::fuzzy::reference {

struct Membership {
  double neg, med, pos;
};

struct Limits {
  double force_neg, force_med, moment_neg, moment_med;
};

// The seed's code, for "the force in the X direction", with m_fneg/m_fmed as parameters.
inline Membership fuzzify(double x, double m_neg, double m_med) {
  Membership m{0, 0, 0};
  if (x < m_neg) {
    m = {1, 0, 0};
  } else if (x >= m_neg && x < 0.5) {
    m = {(0.5 - x) / (0.5 - m_neg), (x - m_neg) / (0.5 - m_neg), 0};
  } else if (x >= 0.5 && x <= m_med) {
    m = {0, (m_med - x) / (m_med - 0.5), (x - 0.5) / (m_med - 0.5)};
  } else if (x > m_med) {
    m = {0, 0, 1};
  }
  return m;
}

// Seed 000 §4.2.2, the twelve formulas as printed (names of the motions in the seed's order).
inline const std::array<const char*, 12>& seed_formulas() {
  static const std::array<const char*, 12> f = {
      "X+   = Fxpos*Fymed*Fzpos*Mxmed*Mypos*Mzmed", "X-   = Fxneg*Fymed*Fzpos*Mxmed*Myneg*Mzmed",
      "Y+   = Fxmed*Fypos*Fzpos*Mxneg*Mymed*Mzmed", "Y-   = Fxmed*Fyneg*Fzpos*Mxpos*Mymed*Mzmed",
      "Z+   = Fxmed*Fymed*Fzpos*Mxmed*Mymed*Mzmed", "Z-   = Fxmed*Fymed*Fzmed*Mxmed*Mymed*Mzmed",
      "Rz+  = Fxmed*Fymed*Fzpos*Mxmed*Mymed*Mzpos", "Rz-  = Fxmed*Fymed*Fzpos*Mxmed*Mymed*Mzneg",
      "X+Y+ = Fxpos*Fypos*Fzpos*Mxneg*Mypos*Mzmed", "X+Y- = Fxpos*Fyneg*Fzpos*Mxpos*Mypos*Mzmed",
      "X-Y+ = Fxneg*Fypos*Fzpos*Mxneg*Myneg*Mzmed", "X-Y- = Fxneg*Fyneg*Fzpos*Mxpos*Myneg*Mzmed",
  };
  return f;
}

// Term of input i (0..5: Fx Fy Fz Mx My Mz) in formula r: 0 neg, 1 med, 2 pos.
inline int formula_term(std::size_t r, int i) {
  static const char* names[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  const std::string f = seed_formulas().at(r);
  const std::size_t at = f.find(names[i]);
  if (at == std::string::npos) throw std::logic_error("formula without " + std::string(names[i]));
  const std::string t = f.substr(at + 2, 3);
  if (t == "neg") return 0;
  if (t == "med") return 1;
  if (t == "pos") return 2;
  throw std::logic_error("bad term " + t);
}

// formula_term() for every rule and input, parsed once.
inline const std::array<std::array<int, 6>, 12>& term_table() {
  static const std::array<std::array<int, 6>, 12> t = [] {
    std::array<std::array<int, 6>, 12> x{};
    for (std::size_t r = 0; r < 12; ++r)
      for (int i = 0; i < 6; ++i) x[r][static_cast<std::size_t>(i)] = formula_term(r, i);
    return x;
  }();
  return t;
}

inline double pick(const Membership& m, int term) { return term == 0 ? m.neg : (term == 1 ? m.med : m.pos); }

// Activations of the twelve rules; chamferless drops the Fx and Fy factors (seed: "without
// considering force in the X and Y axis").
inline std::array<double, 12> activations(const double x[6], const Limits& l, bool chamferless) {
  Membership m[6];
  for (int i = 0; i < 3; ++i) m[i] = fuzzify(x[i], l.force_neg, l.force_med);
  for (int i = 3; i < 6; ++i) m[i] = fuzzify(x[i], l.moment_neg, l.moment_med);
  std::array<double, 12> a{};
  for (std::size_t r = 0; r < 12; ++r) {
    double p = 1.0;
    for (int i = chamferless ? 2 : 0; i < 6; ++i) p *= pick(m[i], term_table()[r][static_cast<std::size_t>(i)]);
    a[r] = p;
  }
  return a;
}

// Index of the maximum (first on a tie) or -1 if every activation is 0; and the runner-up value.
inline int winner(const std::array<double, 12>& a, double* runner_up = nullptr) {
  int best = -1;
  double bv = 0, second = 0;
  for (int r = 0; r < 12; ++r) {
    if (a[r] > bv) {
      second = bv;
      bv = a[r];
      best = r;
    } else if (a[r] > second) {
      second = a[r];
    }
  }
  if (runner_up) *runner_up = second;
  return best;
}

}  // namespace ftskill::fuzzy::reference
