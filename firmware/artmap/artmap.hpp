// firmware/artmap/artmap.hpp — bounded Fuzzy ARTMAP (Carpenter, Grossberg, Markuzon, Reynolds,
// Rosen 1992) in integer arithmetic: the network of seed 000's neural-network controller (§3.2).
//
// WHAT IT IS
//   Two Fuzzy ART modules and a map field. ARTa clusters contact patterns a in [0,1]^M, ARTb
//   clusters targets b in [0,1]^MB (the motion vector, docs/conventions.md, "ARTb motion vector"), and the map field ties
//   each ARTa category to one ARTb category. docs/artmap.md gives the equations; in brief:
//     complement coding   I = (a, 1 - a), |I| = M
//     choice              T_j = |I ^ w_j| / (alpha + |w_j|)         (^ = component-wise min)
//     vigilance           |I ^ w_J| >= rho * |I|
//     map field           with one-hot ARTb codes and fast map-field learning the test
//                         |y_b ^ w_ab_J| >= rho_map |y_b| holds iff label(J) == K, for every
//                         rho_map in (0, 1]; so a category stores its ARTb label.
//     match tracking      on a map-field mismatch rho_a := |I ^ w_J| / |I| + epsilon and the
//                         search goes on; epsilon is one least significant unit of |I ^ w|.
//     learning            w_J := beta (I ^ w_J) + (1 - beta) w_J; a new category learns I
//                         at once (fast commit), whatever beta.
//   The uncommitted category (w = 1, T_u = M / (alpha + 2M)) takes part in the choice while
//   learning, as in the paper: it wins ties against no one (committed categories win ties,
//   lowest index first). predict() chooses among committed categories only (test mode) and
//   reports whether the choice passes the base vigilance rho_a.
//
// INTEGER ARITHMETIC
//   Inputs and weights are Unorm (1.0 = 32768). |I ^ w| and |w| are exact integer sums (at most
//   2M x 32768). Choice is compared by cross-multiplication in 64 bits
//   (T_i > T_j  <=>  n_i (alpha + s_j) > n_j (alpha + s_i)) and vigilance as n >= rho x M, so
//   there is no division anywhere. Slow learning rounds each weight change to the nearest Unorm.
//   Results equal a double-precision implementation fed with the same Unorm values (the tests
//   compare them on every data set).
//
// CAPACITY
//   kCapacityA ARTa and kCapacityB ARTb categories, fixed at compile time (plus an optional
//   lower run-time limit in Config). When a pair needs a new category and there is none left the
//   pair is refused: learn() returns Status::kFull, nothing at all changes (neither ARTa, ARTb
//   nor the map field), diagnostics().refused counts it. Nothing is ever overwritten.
//
// COST (N_a, N_b = committed categories)
//   predict          O(N_a x 2M) min/add, 2 64-bit multiplies per category, no allocation.
//   learn            O(N_b x 2MB) for ARTb, then O(N_a x 2M) plus one O(N_a) pass per
//                    match-tracking step (at most N_a + 1 steps; usually 1 or 2).
//   memory           kCapacityA x (4M + 10) + kCapacityB x (4MB + 4) bytes in the object (the
//                    seed's 6 x 6 network with 256 / 16 categories: 9,152 bytes).
//   Not thread-safe; call from one task. Every function is bounded; none allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
#include <arm_acle.h>  // the compiler's ACLE intrinsics (not a vendor header): __uqsub16
#endif

#include "core/bytes.hpp"
#include "core/unorm.hpp"
#include "platform/status.hpp"

namespace ftskill::artmap {

// Settings. The defaults are seed 000's (§3.2.1): rho_a 0.2 (base), rho_b 0.9, rho_map 0.9,
// fast learning (beta = 1), epochs 2; alpha 0.001 (the paper's "small alpha").
struct Config {
  Unorm rho_a = unorm_from_float(0.2f);    // base vigilance of ARTa, [0, 1]
  Unorm rho_b = unorm_from_float(0.9f);    // vigilance of ARTb, [0, 1]
  Unorm rho_map = unorm_from_float(0.9f);  // map-field vigilance, (0, 1]
  Unorm alpha = unorm_from_float(0.001f);  // choice parameter, (0, 1]; 0.001 becomes 33/32768
  Unorm beta = kUnormOne;                  // learning rate, (0, 1]; 1 = fast learning
  std::uint16_t epochs = 2;                // passes of train() over a set, >= 1
  std::uint16_t limit_a = 0;               // run-time cap on ARTa categories, 0 = kCapacityA
  std::uint16_t limit_b = 0;               // run-time cap on ARTb categories, 0 = kCapacityB
};

constexpr std::uint16_t kNoCategory = 0xFFFF;

// What predict() found: the ARTa category chosen and the ARTb category it maps to.
struct Prediction {
  std::uint16_t category_a = kNoCategory;
  std::uint16_t category_b = kNoCategory;
  std::uint32_t match = 0;   // |I ^ w_J| in Unorm units; match / (M x 32768) is the match value
  bool familiar = false;     // match >= rho_a |I|
  constexpr bool found() const { return category_b != kNoCategory; }
};

struct Diagnostics {
  std::uint16_t capacity_a = 0;  // effective capacity (compile-time or Config limit)
  std::uint16_t used_a = 0;
  std::uint16_t peak_a = 0;      // most categories ever committed by this object
  std::uint16_t capacity_b = 0;
  std::uint16_t used_b = 0;
  std::uint16_t peak_b = 0;
  std::uint32_t refused = 0;     // pairs refused because a module was full (Status::kFull)
  std::uint32_t conflicts = 0;   // pairs refused because match tracking passed 1 (kRefused)
  std::uint32_t invalid = 0;     // calls with a component > 1 or a bad class index
  std::uint32_t learned = 0;     // pairs learned
  std::uint32_t match_tracking_steps = 0;  // map-field resets, summed
};

// A writer of the export format: any type with  Status write(const std::uint8_t*, std::size_t).
// A reader: any type with  Status read(std::uint8_t*, std::size_t). Two plain ones over memory:
class SpanSink {
 public:
  SpanSink(std::uint8_t* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
  Status write(const std::uint8_t* p, std::size_t n) {
    if (n > capacity_ - used_) return Status::kFull;
    for (std::size_t i = 0; i < n; ++i) data_[used_ + i] = p[i];
    used_ += n;
    return Status::kOk;
  }
  std::size_t used() const { return used_; }

 private:
  std::uint8_t* data_;
  std::size_t capacity_;
  std::size_t used_ = 0;
};

class SpanSource {
 public:
  SpanSource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  Status read(std::uint8_t* p, std::size_t n) {
    if (n > size_ - pos_) return Status::kCorrupt;
    for (std::size_t i = 0; i < n; ++i) p[i] = data_[pos_ + i];
    pos_ += n;
    return Status::kOk;
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

namespace detail {
// |x ^ w| = sum of min(x_i, w_i) over d (even) components, two ways with the same result:
// overlap_packed: two components a step, min(a, b) = a - sat(a - b) lane-wise (one UQSUB16 on a
// Cortex-M4; no borrow can cross lanes as each lane's result is >= 0); overlap_scalar: plain
// C++, which host compilers vectorise. The network uses packed where the core has the DSP
// instructions (__ARM_FEATURE_SIMD32), scalar elsewhere; tests and the QEMU benchmark check that
// the two agree.
inline std::uint32_t uqsub16(std::uint32_t a, std::uint32_t b) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return __uqsub16(a, b);
#else
  const std::uint32_t lo_a = a & 0xFFFFu, lo_b = b & 0xFFFFu, hi_a = a >> 16, hi_b = b >> 16;
  return (lo_a > lo_b ? lo_a - lo_b : 0u) | ((hi_a > hi_b ? hi_a - hi_b : 0u) << 16);
#endif
}
template <int D>
inline std::uint32_t overlap_packed(const Unorm* x, const Unorm* w) {
  static_assert(D % 2 == 0, "complement-coded dimension is even");
  std::uint32_t n = 0;
#pragma GCC unroll 64
  for (int i = 0; i < D; i += 2) {
    std::uint32_t a, b;
    std::memcpy(&a, x + i, sizeof a);
    std::memcpy(&b, w + i, sizeof b);
    const std::uint32_t m = a - uqsub16(a, b);
    n += (m & 0xFFFFu) + (m >> 16);
  }
  return n;
}
template <int D>
inline std::uint32_t overlap_scalar(const Unorm* x, const Unorm* w) {
  std::uint32_t n = 0;
  for (int i = 0; i < D; ++i) n += x[i] < w[i] ? x[i] : w[i];
  return n;
}
template <int D>
inline std::uint32_t overlap(const Unorm* x, const Unorm* w) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return overlap_packed<D>(x, w);
#else
  return overlap_scalar<D>(x, w);
#endif
}
}  // namespace detail

// Version of the weights export format (see export_weights()).
constexpr std::uint16_t kExportFormat = 1;

// M: ARTa input dimension (seed 000: I_a = 6). MB: ARTb input dimension (I_b = 6).
template <int M, int kCapacityA, int kCapacityB, int MB = 6>
class FuzzyArtmap {
  static_assert(M >= 1 && M <= 64, "ARTa input dimension 1..64");
  static_assert(MB >= 1 && MB <= 64, "ARTb input dimension 1..64");
  static_assert(kCapacityA >= 1 && kCapacityA < kNoCategory, "ARTa capacity 1..65534");
  static_assert(kCapacityB >= 1 && kCapacityB < kNoCategory, "ARTb capacity 1..65534");

 public:
  static constexpr int kInputs = M;
  static constexpr int kTargets = MB;
  using Input = Unorm[M];  // one ARTa input (for the controller: a NormalisedWrench's v)
  using Target = Unorm[MB];

  // One training pair for train(): a pattern and its target (motion vector).
  struct Pair {
    Unorm pattern[M];
    Unorm target[MB];
  };

  FuzzyArtmap() { clear(); }
  explicit FuzzyArtmap(const Config& config) {
    clear();
    if (!ok(configure(config))) ++diag_.invalid;
  }

  // Replace the settings (the weights stay). kInvalidArgument, settings unchanged, when a value
  // is outside its range or a limit is below the categories already committed.
  Status configure(const Config& c) {
    if (c.rho_a > kUnormOne || c.rho_b > kUnormOne || c.rho_map == 0 || c.rho_map > kUnormOne ||
        c.alpha == 0 || c.alpha > kUnormOne || c.beta == 0 || c.beta > kUnormOne || c.epochs == 0 ||
        c.limit_a > kCapacityA || c.limit_b > kCapacityB || (c.limit_a != 0 && c.limit_a < used_a_) ||
        (c.limit_b != 0 && c.limit_b < used_b_)) {
      return Status::kInvalidArgument;
    }
    config_ = c;
    return Status::kOk;
  }
  const Config& config() const { return config_; }

  // Forget every category (counters other than peak stay). O(1).
  void clear() {
    used_a_ = 0;
    used_b_ = 0;
  }

  // The ARTb category of the committed ARTa category with the highest choice T_j (ties: the
  // lower index), as Fuzzy ARTMAP predicts in test mode. familiar tells whether that category
  // also passes the base vigilance rho_a (|I ^ w_J| >= rho_a |I|); a caller that wants "no
  // prediction" for unfamiliar patterns tests it. Not found only when the network is empty or a
  // component is > 1 (counted as invalid). O(N_a x 2M).
  Prediction predict(const Input& a) const {
    Prediction p;
    Unorm in[2 * M];
    if (!complement_code(a, in)) {
      ++diag_.invalid;
      return p;
    }
    std::uint32_t best_n = 0;
    std::uint32_t best_s = 0;
    std::uint16_t best = kNoCategory;
    for (std::uint16_t j = 0; j < used_a_; ++j) {
      const std::uint32_t n = overlap<2 * M>(in, wa_[j]);
      if (best == kNoCategory || chooses(n, sa_[j], best_n, best_s)) {
        best = j;
        best_n = n;
        best_s = sa_[j];
      }
    }
    if (best != kNoCategory) {
      p.category_a = best;
      p.category_b = label_[best];
      p.match = best_n;
      p.familiar = best_n >= static_cast<std::uint32_t>(config_.rho_a) * M;
    }
    return p;
  }

  // predict(), then the motion vector of the ARTb category: the centre of its box
  // ((u + v) / 2 per component, rounded down; equal to the learned vector while a category holds
  // one target). kEmpty when nothing is predicted or the choice is not familiar (fails rho_a),
  // kNotSupported when the category was made by learn_class() and has no prototype. O(N_a x 2M + MB).
  Status predict_target(const Input& a, Target& out) const {
    const Prediction p = predict(a);
    if (!p.found() || !p.familiar) return Status::kEmpty;
    return prototype_b(p.category_b, out);
  }

  // Prototype (box centre) of ARTb category k. kOutOfRange for k >= used_b, kNotSupported
  // without a prototype (a category made by learn_class()).
  Status prototype_b(std::uint16_t k, Target& out) const {
    if (k >= used_b_) return Status::kOutOfRange;
    if (sb_[k] == 2u * MB * kUnormOne) return Status::kNotSupported;
    for (int i = 0; i < MB; ++i) {
      const std::uint32_t lo = wb_[k][i];
      const std::uint32_t hi = kUnormOne - wb_[k][MB + i];
      out[i] = static_cast<Unorm>((lo + hi) / 2u);
    }
    return Status::kOk;
  }

  // Learn one pair through ARTb (seed 000: a contact pattern and its motion vector).
  //   kOk                learned (possibly after match tracking)
  //   kFull              ARTa or ARTb needed a new category and is at capacity; nothing changed
  //   kRefused           match tracking passed vigilance 1: the same pattern (to the last Unorm
  //                      unit) is already tied to another ARTb category; nothing changed
  //   kInvalidArgument   a component > 1; nothing changed
  Status learn(const Input& a, const Target& b) {
    Unorm in_b[2 * MB];
    if (!complement_code(b, in_b)) {
      ++diag_.invalid;
      return Status::kInvalidArgument;
    }
    // ARTb (plain Fuzzy ART): choose K, but change nothing until ARTa has accepted the pair.
    const std::uint16_t k = search_b(in_b);
    if (k == kNoCategory) {
      ++diag_.refused;
      return Status::kFull;
    }
    return learn_pair(a, k, in_b);
  }

  // Learn one pair whose target is given as an ARTb class index ("each label its own ARTb
  // class", the classifier use of ftskill fam). class_b < effective capacity_b, else
  // kInvalidArgument. Statuses as learn(). Classes above used_b commit the ones in between.
  Status learn_class(const Input& a, std::uint16_t class_b) {
    if (class_b >= capacity_b()) {
      ++diag_.invalid;
      return Status::kInvalidArgument;
    }
    return learn_pair(a, class_b, nullptr);
  }

  // config().epochs passes over pairs[0..count) with learn(). kOk when every pair was learned or
  // was already known; kFull when any was refused for capacity (counted), kRefused when any was
  // contradictory, kInvalidArgument when any had a bad component; the others are still learned.
  Status train(const Pair* pairs, std::size_t count) {
    Status worst = Status::kOk;
    for (std::uint16_t e = 0; e < config_.epochs; ++e) {
      for (std::size_t i = 0; i < count; ++i) {
        const Status s = learn(pairs[i].pattern, pairs[i].target);
        if (s == Status::kFull || (s != Status::kOk && worst == Status::kOk)) worst = s;
      }
    }
    return worst;
  }

  Diagnostics diagnostics() const {
    Diagnostics d = diag_;
    d.capacity_a = capacity_a();
    d.used_a = used_a_;
    d.capacity_b = capacity_b();
    d.used_b = used_b_;
    return d;
  }
  std::uint16_t categories_a() const { return used_a_; }
  std::uint16_t categories_b() const { return used_b_; }
  // Read-only views for tests, the docs and the controller's status reports.
  const Unorm* weights_a(std::uint16_t j) const { return j < used_a_ ? wa_[j] : nullptr; }
  const Unorm* weights_b(std::uint16_t k) const { return k < used_b_ ? wb_[k] : nullptr; }
  std::uint16_t label(std::uint16_t j) const { return j < used_a_ ? label_[j] : kNoCategory; }

  // ----- persistence -----
  // Export format kExportFormat, little-endian u16 words:
  //   format, M, MB, used_a, used_b,
  //   used_a x (2M weights, label), used_b x (2MB weights).
  // serialized_size() bytes; the sink's first failing status is returned. O(size).
  std::size_t serialized_size() const {
    return 10u + static_cast<std::size_t>(used_a_) * (4u * M + 2u) + static_cast<std::size_t>(used_b_) * 4u * MB;
  }
  template <typename Sink>
  Status export_weights(Sink& sink) const {
    const std::uint16_t head[5] = {kExportFormat, static_cast<std::uint16_t>(M), static_cast<std::uint16_t>(MB),
                                   used_a_, used_b_};
    Status s = put_words(sink, head, 5);
    for (std::uint16_t j = 0; ok(s) && j < used_a_; ++j) {
      s = put_words(sink, wa_[j], 2 * M);
      if (ok(s)) s = put_words(sink, &label_[j], 1);
    }
    for (std::uint16_t k = 0; ok(s) && k < used_b_; ++k) s = put_words(sink, wb_[k], 2 * MB);
    return s;
  }
  // Replace the weights with an export. kCorrupt when the format, dimensions, counts (above the
  // effective capacity), a weight (> 1, or a box with lower > upper) or a label (>= used_b) is
  // wrong, or the source ends early: the network is then left empty. O(size).
  template <typename Source>
  Status import_weights(Source& source) {
    clear();
    const Status s = read_weights<true>(*this, source);
    if (!ok(s)) clear();
    return s;
  }
  // What import_weights() would answer for this export, changing nothing (an image transfer
  // checks before it stores). O(size).
  template <typename Source>
  Status check_weights(Source& source) const {
    return read_weights<false>(*this, source);
  }

 private:
  std::uint16_t capacity_a() const { return config_.limit_a == 0 ? kCapacityA : config_.limit_a; }
  std::uint16_t capacity_b() const { return config_.limit_b == 0 ? kCapacityB : config_.limit_b; }

  template <int D>
  static bool complement_code(const Unorm (&x)[D], Unorm (&out)[2 * D]) {
    for (int i = 0; i < D; ++i) {
      if (x[i] > kUnormOne) return false;
      out[i] = x[i];
      out[D + i] = static_cast<Unorm>(kUnormOne - x[i]);
    }
    return true;
  }

  // |I ^ w| (detail::overlap).
  template <int D2>
  static std::uint32_t overlap(const Unorm* in, const Unorm* w) {
    return detail::overlap<D2>(in, w);
  }

  // T(n, s) > T(best_n, best_s), exactly: n (alpha + best_s) > best_n (alpha + s).
  bool chooses(std::uint32_t n, std::uint32_t s, std::uint32_t best_n, std::uint32_t best_s) const {
    const std::uint64_t lhs = static_cast<std::uint64_t>(n) * (config_.alpha + best_s);
    const std::uint64_t rhs = static_cast<std::uint64_t>(best_n) * (config_.alpha + s);
    return lhs > rhs;
  }

  // Does the uncommitted category (n = D/2 x one, s = D x one) beat committed (n, s)?
  template <int D>
  bool uncommitted_wins(std::uint32_t n, std::uint32_t s) const {
    constexpr std::uint32_t un = static_cast<std::uint32_t>(D) * kUnormOne;
    constexpr std::uint32_t us = 2u * D * kUnormOne;
    return chooses(un, us, n, s);
  }

  // ARTb search: the resonating committed category, used_b_ for "commit a new one", or
  // kNoCategory when a new one is needed and ARTb is full.
  std::uint16_t search_b(const Unorm (&in)[2 * MB]) const {
    const std::uint32_t threshold = static_cast<std::uint32_t>(config_.rho_b) * MB;
    std::uint16_t best = kNoCategory;
    std::uint32_t best_n = 0, best_s = 0;
    for (std::uint16_t k = 0; k < used_b_; ++k) {
      if (sb_[k] == 2u * MB * kUnormOne) continue;  // a class without prototype takes no part
      const std::uint32_t n = overlap<2 * MB>(in, wb_[k]);
      if (n < threshold) continue;
      if (best == kNoCategory || chooses(n, sb_[k], best_n, best_s)) {
        best = k;
        best_n = n;
        best_s = sb_[k];
      }
    }
    if (best != kNoCategory && !uncommitted_wins<MB>(best_n, best_s)) return best;
    return used_b_ < capacity_b() ? used_b_ : kNoCategory;
  }

  // ARTa search with match tracking for ARTb category k, then learning in both modules.
  // in_b: the complement-coded target (learn()) or nullptr (learn_class()).
  Status learn_pair(const Input& a, std::uint16_t k, const Unorm* in_b) {
    Unorm in[2 * M];
    if (!complement_code(a, in)) {
      ++diag_.invalid;
      return Status::kInvalidArgument;
    }
    for (std::uint16_t j = 0; j < used_a_; ++j) n_[j] = overlap<2 * M>(in, wa_[j]);
    std::uint32_t threshold = static_cast<std::uint32_t>(config_.rho_a) * M;
    constexpr std::uint32_t kFullMatch = static_cast<std::uint32_t>(M) * kUnormOne;
    std::uint16_t chosen = kNoCategory;
    std::uint32_t steps = 0;
    while (true) {
      std::uint16_t best = kNoCategory;
      std::uint32_t best_n = 0, best_s = 0;
      for (std::uint16_t j = 0; j < used_a_; ++j) {
        if (n_[j] < threshold) continue;
        if (best == kNoCategory || chooses(n_[j], sa_[j], best_n, best_s)) {
          best = j;
          best_n = n_[j];
          best_s = sa_[j];
        }
      }
      if (best == kNoCategory || uncommitted_wins<M>(best_n, best_s)) {
        if (threshold > kFullMatch) {  // even the uncommitted category fails vigilance
          diag_.match_tracking_steps += steps;
          ++diag_.conflicts;
          return Status::kRefused;
        }
        chosen = kNoCategory;  // commit a new category
        break;
      }
      if (label_[best] == k) {
        chosen = best;
        break;
      }
      ++steps;
      threshold = best_n + 1;  // match tracking: rho_a just above |I ^ w_J| / |I|
    }
    diag_.match_tracking_steps += steps;
    if (chosen == kNoCategory && used_a_ >= capacity_a()) {
      ++diag_.refused;
      return Status::kFull;
    }
    // Accepted: now change ARTb, then ARTa.
    if (k >= used_b_) {
      for (std::uint16_t c = used_b_; c <= k; ++c) {
        for (int i = 0; i < 2 * MB; ++i) wb_[c][i] = kUnormOne;
        sb_[c] = 2u * MB * kUnormOne;
      }
      if (in_b != nullptr) commit(wb_[k], sb_[k], in_b, 2 * MB);
      used_b_ = static_cast<std::uint16_t>(k + 1);
      if (used_b_ > diag_.peak_b) diag_.peak_b = used_b_;
    } else if (in_b != nullptr) {
      if (sb_[k] == 2u * MB * kUnormOne) {
        commit(wb_[k], sb_[k], in_b, 2 * MB);
      } else {
        update(wb_[k], sb_[k], in_b, 2 * MB);
      }
    }
    if (chosen == kNoCategory) {
      const std::uint16_t j = used_a_;
      commit(wa_[j], sa_[j], in, 2 * M);
      label_[j] = k;
      used_a_ = static_cast<std::uint16_t>(j + 1);
      if (used_a_ > diag_.peak_a) diag_.peak_a = used_a_;
    } else {
      update(wa_[chosen], sa_[chosen], in, 2 * M);
    }
    ++diag_.learned;
    return Status::kOk;
  }

  // Fast commit: a new category learns the input exactly.
  static void commit(Unorm* w, std::uint32_t& s, const Unorm* in, int d2) {
    s = 0;
    for (int i = 0; i < d2; ++i) {
      w[i] = in[i];
      s += in[i];
    }
  }

  // w := beta (I ^ w) + (1 - beta) w, each change rounded to the nearest Unorm.
  void update(Unorm* w, std::uint32_t& s, const Unorm* in, int d2) const {
    s = 0;
    for (int i = 0; i < d2; ++i) {
      const std::uint32_t m = in[i] < w[i] ? in[i] : w[i];
      const std::uint32_t d = w[i] - m;
      const std::uint32_t step = (d * config_.beta + (1u << (kUnormShift - 1))) >> kUnormShift;
      w[i] = static_cast<Unorm>(w[i] - step);
      s += w[i];
    }
  }

  template <typename Sink>
  static Status put_words(Sink& sink, const std::uint16_t* words, int count) {
    std::uint8_t bytes[2 * 2 * 64];
    for (int i = 0; i < count; ++i) put_le16(bytes + 2 * i, words[i]);
    return sink.write(bytes, static_cast<std::size_t>(count) * 2u);
  }
  template <typename Source>
  static Status get_words(Source& source, std::uint16_t* words, int count) {
    std::uint8_t bytes[2 * 2 * 64];
    if (!ok(source.read(bytes, static_cast<std::size_t>(count) * 2u))) return Status::kCorrupt;
    for (int i = 0; i < count; ++i) words[i] = get_le16(bytes + 2 * i);
    return Status::kOk;
  }
  static bool valid_weights(const Unorm* w, int d, std::uint32_t& s) {
    s = 0;
    for (int i = 0; i < d; ++i) {
      if (w[i] > kUnormOne || w[d + i] > kUnormOne) return false;
      if (static_cast<std::uint32_t>(w[i]) + w[d + i] > kUnormOne &&
          !(w[i] == kUnormOne && w[d + i] == kUnormOne)) {
        return false;  // lower corner above upper corner (all-ones: a class without prototype)
      }
      s += static_cast<std::uint32_t>(w[i]) + w[d + i];
    }
    return true;
  }
  // The export's checks; kApply: also into self's weights (self non-const), else into scratch.
  template <bool kApply, typename Self, typename Source>
  static Status read_weights(Self& self, Source& source) {
    std::uint16_t head[5];
    if (!ok(get_words(source, head, 5))) return Status::kCorrupt;
    if (head[0] != kExportFormat || head[1] != M || head[2] != MB || head[3] > self.capacity_a() ||
        head[4] > self.capacity_b()) {
      return Status::kCorrupt;
    }
    const std::uint16_t na = head[3];
    const std::uint16_t nb = head[4];
    Unorm scratch_w[2 * (M > MB ? M : MB)];
    std::uint16_t scratch_label = 0;
    std::uint32_t scratch_s = 0;
    for (std::uint16_t j = 0; j < na; ++j) {
      Unorm* w = scratch_w;
      std::uint16_t* label = &scratch_label;
      std::uint32_t* s = &scratch_s;
      if constexpr (kApply) {
        w = self.wa_[j];
        label = &self.label_[j];
        s = &self.sa_[j];
      }
      if (!ok(get_words(source, w, 2 * M)) || !ok(get_words(source, label, 1))) return Status::kCorrupt;
      if (!valid_weights(w, M, *s) || *label >= nb) return Status::kCorrupt;
    }
    for (std::uint16_t k = 0; k < nb; ++k) {
      Unorm* w = scratch_w;
      std::uint32_t* s = &scratch_s;
      if constexpr (kApply) {
        w = self.wb_[k];
        s = &self.sb_[k];
      }
      if (!ok(get_words(source, w, 2 * MB)) || !valid_weights(w, MB, *s)) return Status::kCorrupt;
    }
    if constexpr (kApply) {
      self.used_a_ = na;
      self.used_b_ = nb;
      if (self.used_a_ > self.diag_.peak_a) self.diag_.peak_a = self.used_a_;
      if (self.used_b_ > self.diag_.peak_b) self.diag_.peak_b = self.used_b_;
    }
    return Status::kOk;
  }

  Config config_{};
  mutable Diagnostics diag_{};
  std::uint16_t used_a_ = 0;
  std::uint16_t used_b_ = 0;
  Unorm wa_[kCapacityA][2 * M];
  std::uint32_t sa_[kCapacityA];     // |w_j|, kept with the weights
  std::uint16_t label_[kCapacityA];  // map field: ARTb category of each ARTa category
  std::uint32_t n_[kCapacityA];      // scratch of learn(): |I ^ w_j|
  Unorm wb_[kCapacityB][2 * MB];
  std::uint32_t sb_[kCapacityB];
};

}  // namespace ftskill::artmap
