// firmware/som/som.hpp — a bounded self-organizing map (Kohonen) in integer arithmetic: the
// contact-state monitor of seed 003 (Cervera, del Pobil, Marta, Serna 1996).
//
// WHAT IT IS
//   A two-dimensional lattice of units, each with a weight vector w_i of the map's input
//   dimension n and a label (a contact state or error class, or kUnlabelled). Trained without
//   labels, labelled afterwards, it names the state of a sample by its best-matching unit
//   (seed 003 §3.1, §3.2):
//     best match        c = argmin_i ||x - w_i||², the FIRST unit (lowest index) wins a tie
//     unknown state     ||x - w_c|| > mu, mu stored with the map (§6.2)
//     activation        o_i = exp(-k ||x - w_i||), for the map view (§3.2), from a table
//     training          w_i := w_i + h_ci(t) [x - w_i]  (§3.1), on line, off by default
//   The training schedule is SOM_PAK's (som_training in som_rout.c, the package the seed used):
//     alpha(t)  = alpha(0) (L - t) / L                       linear decay to 0
//     radius(t) = 1 + (radius(0) - 1) (L - t) / L            linear decay to 1
//     bubble    h_ci = alpha(t)                      if ||r_c - r_i|| <= radius(t), else 0
//     gaussian  h_ci = alpha(t) exp(-||r_c - r_i||² / (2 radius(t)²))
//   for t = 0 .. L-1. docs/som.md gives the reasons for every choice made here.
//
// LATTICE (SOM_PAK's convention)
//   Unit i sits at column x = i % width, row y = i / width. Rect: position (x, y). Hexa: odd rows
//   are shifted half a unit to the right and rows are sqrt(3)/2 apart, position
//   (x + (y odd ? 1/2 : 0), y sqrt(3)/2), so every inner unit has six neighbours at distance 1
//   (SOM_PAK's hexa_dist). lattice_distance4() is 4 ||r_b - r_t||², an exact integer for both.
//
// NUMBER FORMAT, AND WHY NOTHING CAN OVERFLOW OR SATURATE
//   A component (input or weight) is a Component: a Unorm re-centred at 0.5, c = u - 16384, so
//   1 LSB = 1/32768 as everywhere in ftskill (core/unorm.hpp) and 16384 LSB = one full scale
//   (docs/conventions.md, "Normalised wrench": u = 0.5 + 0.5 v / s). Valid components lie in
//   [kComponentMin, kComponentMax] = [-16384, +16383], the range of a 15-bit two's-complement
//   number held in an int16_t (+1.0 full scale is one LSB short: centred(1.0) = 16383).
//   1. Inputs are checked on entry (an out-of-range component refuses the sample, counted in
//      diagnostics().invalid_inputs); set_weights() checks its values. A training update moves a
//      weight to w + round(f (x - w) / 2^15) with 0 <= f <= 2^15, which lies between w and x
//      (|round(f d / 2^15)| <= |d|, same sign as d), so weights never leave the range either.
//   2. Hence every difference x_k - w_k lies in [-32767, +32767]: it fits an int16 lane exactly,
//      and the packed SSUB16 of the board (two differences an instruction) can neither wrap nor
//      need saturation.
//   3. Each square is at most 32767² = 1,073,676,289 < 2^30, so a squared distance over at most
//      8 components is below 8 x 2^30 = 2^33: exact in the 64-bit SquaredDistance (SMLALD
//      accumulates two squares an instruction into 64 bits), and exact in a double (< 2^53), so a
//      double-precision reference finds the same winners and ties.
//   4. The update product |f (x - w)| <= 2^15 x 32767 < 2^30 fits an int32 with its rounding
//      constant. The schedule's products stay below 2^48 in 64 bits (plan_update()).
//   Weights are rounded to the component grid after each update (round half up). A change
//   smaller than half an LSB (h_ci |x - w| < 1/2 LSB) is lost: at the very end of a linear decay,
//   and in the far tail of a gaussian all along. The tests measure what that costs against a
//   double-precision SOM (weights within 0.002 full scale for bubble, 0.016 for gaussian, the
//   same labels); docs/som.md, "Agreement with the reference".
//
// TABLES
//   One table, exp(-u) for u in [0, 16] in steps of 1/64 (1,025 Unorms, 2,050 bytes of flash,
//   computed at compile time), read with linear interpolation by exp_neg(); |error| <= 2 LSB
//   (table rounding 0.5 + interpolation of a convex function (1/64)²/8 = 1 LSB + final rounding
//   0.5). It serves both the activation (u = k d) and the gaussian neighbourhood
//   (u = dist² / (2 radius²)); both are 0 from u = 16 on (exp(-16) < 0.13 LSB).
//
// CAPACITY
//   kMaxWidth x kMaxHeight units of up to kMaxInputs inputs, fixed at compile time; the shape in
//   use (reshape()) may be smaller. Memory: kMaxUnits x (2 kStride + 1) bytes plus 120 bytes of
//   state; sizeof on the board (arm-none-eabi): 32 x 32 x 8, the board's capacity, 17,528 bytes;
//   22 x 15 x 6, the seed's map, 4,416 bytes. Flash: the exp table, 2,050 bytes. No heap, no
//   exceptions, no recursion, no floating point at run time (the table is computed at compile
//   time); libgcc's 64-bit division in start_update() only.
//
// COST (n = inputs, P = ceil(n / 2), U = units in use). Instructions counted under QEMU
//   (-icount, netduinoplus2, -Os as the board image; test board.bench.som, docs/som.md, "Cost"):
//   best_match()        O(U x P), no division but one for the winner's column. On the board the
//                       loop is assembly for n = 5..8 (detail::search_rows, two units an
//                       iteration): 12 instructions a unit at n = 6, 14 at n = 8, plus about 230:
//                       22 x 15 x 6 in 4,190 (goal < 5,000, asserted by board.bench.som),
//                       32 x 32 x 8 in 14,610.
//                       The host (x86-64, SSE2) searches rows of 8 one unit a step and moves a row in
//                       one update in 16-bit lanes (detail::search_rows, update_row_host); every
//                       other target runs the portable C++. All give the same integers.
//   activation()        one 64-bit integer square root + a table read: about 400.
//   start_update()      best_match() + about 930 (three 64-bit divisions for the schedule).
//   continue_update()   at most TrainingConfig::units_per_call units, each about 42 + 9n
//                       (bubble) or 73 + 9n (gaussian): the per-call bound of on-line training
//                       (16 units of 8 inputs, gaussian: 2,350).
//   Everything else O(1) but reshape() and clear_labels() (O(kMaxUnits)).
//   Thread model: not thread-safe; call every function of one map from one task.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
#include <arm_acle.h>  // the compiler's ACLE intrinsics (not a vendor header): __ssub16, __smuad, __smlad, __smlald
#endif

#if !(defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32) && defined(__SSE2__)
#include <emmintrin.h>  // the compiler's SSE2 intrinsics, host only: the host's packed search
#endif

#include "core/unorm.hpp"
#include "platform/status.hpp"

namespace ftskill::som {

// ----- components -----

using Component = std::int16_t;
constexpr std::int32_t kFullScale = 16384;  // one full scale in LSB (0.5 as a Unorm)
constexpr Component kComponentMin = -16384;
constexpr Component kComponentMax = 16383;

constexpr bool component_valid(std::int32_t c) { return c >= kComponentMin && c <= kComponentMax; }

// A normalised component (Unorm, 0.5 = zero) as a Component: u - 16384, exact except that 1.0
// and above become kComponentMax. O(1).
constexpr Component centred(Unorm u) {
  const std::int32_t c = static_cast<std::int32_t>(u) - kFullScale;
  return static_cast<Component>(c > kComponentMax ? kComponentMax : c);
}
// Back to a Unorm (c + 16384; kComponentMax gives 32767, one LSB below 1.0). Contract: c valid.
constexpr Unorm uncentred(Component c) { return static_cast<Unorm>(static_cast<std::int32_t>(c) + kFullScale); }

// ----- lattice -----

enum class Topology : std::uint8_t { kRect = 0, kHexa = 1 };
enum class Neighbourhood : std::uint8_t { kBubble = 0, kGaussian = 1 };

// 4 x the squared lattice distance between units (bx, by) and (tx, ty), exact. Rect:
// 4 (dx² + dy²). Hexa (odd rows shifted +1/2, rows sqrt(3)/2 apart): (2 dx')² + 3 dy² with
// 2 dx' = (2 bx + by mod 2) - (2 tx + ty mod 2); equals 4 hexa_dist² of SOM_PAK. Coordinates
// >= 0. O(1), about 8 instructions.
constexpr std::uint32_t lattice_distance4(Topology t, int bx, int by, int tx, int ty) {
  const int dy = by - ty;
  if (t == Topology::kRect) {
    const int dx = bx - tx;
    return static_cast<std::uint32_t>(4 * (dx * dx + dy * dy));
  }
  const int dx2 = (2 * bx + (by & 1)) - (2 * tx + (ty & 1));
  return static_cast<std::uint32_t>(dx2 * dx2 + 3 * dy * dy);
}

// ----- exp(-u) and square roots -----

namespace detail {
constexpr int kExpStepsPerUnit = 64;                    // table step 1/64
constexpr int kExpEnd = 16;                             // exp(-u) = 0 from u = 16 on
constexpr int kExpEntries = kExpEnd * kExpStepsPerUnit + 1;
constexpr int kExpIndexShift = 10;                      // u in 1/65536: index = u >> 10

// e^x for 0 <= x <= 16, in double, at compile time only: a Taylor series on x / 32, squared
// five times (relative error < 1e-14).
constexpr double exp_at_compile_time(double x) {
  const double y = x / 32.0;
  double term = 1.0;
  double sum = 1.0;
  for (int k = 1; k < 24; ++k) {
    term *= y / k;
    sum += term;
  }
  for (int k = 0; k < 5; ++k) sum *= sum;
  return sum;
}
struct ExpTable {
  std::uint16_t v[kExpEntries];
};
constexpr ExpTable make_exp_table() {
  ExpTable t{};
  for (int i = 0; i < kExpEntries; ++i) {
    const double e = 1.0 / exp_at_compile_time(static_cast<double>(i) / kExpStepsPerUnit);
    t.v[i] = static_cast<std::uint16_t>(e * 32768.0 + 0.5);
  }
  return t;
}
inline constexpr ExpTable kExpTable = make_exp_table();  // flash: 2,050 bytes
}  // namespace detail

// exp(-u) as a Unorm, u = u_q16 / 65536 >= 0; 0 for u >= 16. |exp_neg(u_q16) - 32768 exp(-u)|
// <= 2 (TABLES above; the tests sweep every u_q16 below 16 x 65536). O(1), about 10
// instructions, no division.
constexpr Unorm exp_neg(std::uint32_t u_q16) {
  const std::uint32_t i = u_q16 >> detail::kExpIndexShift;
  if (i >= static_cast<std::uint32_t>(detail::kExpEntries - 1)) return 0;
  const std::uint32_t f = u_q16 & ((1u << detail::kExpIndexShift) - 1u);
  const std::uint32_t a = detail::kExpTable.v[i];
  const std::uint32_t b = detail::kExpTable.v[i + 1];
  return static_cast<Unorm>(a - (((a - b) * f + (1u << (detail::kExpIndexShift - 1))) >> detail::kExpIndexShift));
}

// floor(sqrt(v)), exact, for any v. O(log v): at most 32 iterations of shifts, compares and
// subtractions (19 for a squared distance of this map, < 2^38).
constexpr std::uint32_t isqrt_floor(std::uint64_t v) {
  std::uint64_t rem = v;
  std::uint64_t root = 0;
  std::uint64_t bit = std::uint64_t{1} << 62;
  while (bit > rem) bit >>= 2;
  while (bit != 0) {
    if (rem >= root + bit) {
      rem -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<std::uint32_t>(root);
}
// sqrt(v) rounded to nearest (ties cannot occur: sqrt(v) = r + 1/2 has no integer solution).
constexpr std::uint32_t isqrt_rounded(std::uint64_t v) {
  const std::uint32_t r = isqrt_floor(v);
  return v - static_cast<std::uint64_t>(r) * r > r ? r + 1 : r;
}

// ----- the packed distance kernel -----

using SquaredDistance = std::uint64_t;  // in LSB² (one full scale squared = 2^28)

namespace detail {
// Two ways to sum (x_k - w_k)² over 2P components, with the same result:
// squared_distance_packed: two components a step, SSUB16 then SMLALD on a Cortex-M4 (the lane
// differences cannot wrap, NUMBER FORMAT 2.; the squares accumulate in 64 bits); plain C++
// emulations of both instructions elsewhere. squared_distance_scalar: one component a step. The
// map uses packed where the core has the DSP instructions (__ARM_FEATURE_SIMD32), scalar
// elsewhere; the tests check that the two agree, at the range edges too.
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
constexpr bool kPackedArithmetic = true;
#else
constexpr bool kPackedArithmetic = false;
#endif
inline std::uint32_t ssub16(std::uint32_t a, std::uint32_t b) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return static_cast<std::uint32_t>(__ssub16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
#else
  const std::uint32_t lo = (a - b) & 0xFFFFu;
  const std::uint32_t hi = ((a >> 16) - (b >> 16)) & 0xFFFFu;
  return lo | (hi << 16);
#endif
}
inline std::int64_t smlald(std::uint32_t a, std::uint32_t b, std::int64_t acc) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return __smlald(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b), acc);
#else
  const std::int32_t a_lo = static_cast<std::int16_t>(a & 0xFFFFu), a_hi = static_cast<std::int16_t>(a >> 16);
  const std::int32_t b_lo = static_cast<std::int16_t>(b & 0xFFFFu), b_hi = static_cast<std::int16_t>(b >> 16);
  return acc + static_cast<std::int64_t>(a_lo * b_lo) + static_cast<std::int64_t>(a_hi * b_hi);
#endif
}
// SMUAD and SMLAD of a difference with itself: the sum of the squares of its two lanes (plus acc),
// modulo 2^32. Used for the first two pairs only, where the sum of four squares is below 2^32
// (NUMBER FORMAT 3.: 4 x 32767² = 4,294,705,156), so the unsigned 32-bit result is exact; SMLAD
// may set the Q flag then, which nothing reads.
inline std::uint32_t smuad_square(std::uint32_t d) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return static_cast<std::uint32_t>(__smuad(static_cast<int16x2_t>(d), static_cast<int16x2_t>(d)));
#else
  const std::int32_t lo = static_cast<std::int16_t>(d & 0xFFFFu), hi = static_cast<std::int16_t>(d >> 16);
  return static_cast<std::uint32_t>(lo * lo) + static_cast<std::uint32_t>(hi * hi);
#endif
}
inline std::uint32_t smlad_square(std::uint32_t d, std::uint32_t acc) {
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32
  return static_cast<std::uint32_t>(
      __smlad(static_cast<int16x2_t>(d), static_cast<int16x2_t>(d), static_cast<std::int32_t>(acc)));
#else
  return acc + smuad_square(d);
#endif
}
// x as P words of two components each, loaded once for a whole search.
template <int P>
struct PackedInput {
  std::uint32_t pair[P];
};
template <int P>
inline PackedInput<P> pack(const Component* x) {
  PackedInput<P> in;
  for (int p = 0; p < P; ++p) std::memcpy(&in.pair[p], x + 2 * p, sizeof in.pair[p]);
  return in;
}
// Always inlined: it is the body of the search loop, where a call would cost more than the work.
// Pairs 0 and 1: SSUB16, SMUAD, SMLAD into an exact unsigned 32-bit sum (four squares < 2^32);
// pairs 2 and 3: SMLALD on top of it in 64 bits (the whole sum < 2^33).
template <int P>
[[gnu::always_inline]] inline SquaredDistance packed_distance(const PackedInput<P>& x, const Component* w) {
  std::uint32_t b;
  std::memcpy(&b, w, sizeof b);
  std::uint32_t low = smuad_square(ssub16(x.pair[0], b));
  if constexpr (P >= 2) {
    std::memcpy(&b, w + 2, sizeof b);
    low = smlad_square(ssub16(x.pair[1], b), low);
  }
  std::int64_t acc = static_cast<std::int64_t>(low);
#pragma GCC unroll 8
  for (int p = 2; p < P; ++p) {
    std::memcpy(&b, w + 2 * p, sizeof b);
    const std::uint32_t d = ssub16(x.pair[p], b);
    acc = smlald(d, d, acc);
  }
  return static_cast<SquaredDistance>(acc);
}
// The whole search loop in Thumb-2 assembly, for 3 and 4 pairs (5..8 inputs: the seed's map and
// the board's capacity), where the compiler's own code of the loop above takes 19 and 25
// instructions a unit. A unit costs 12 (P = 3) or 14 (P = 4) instructions when it does not win:
// one LDM of the row (the pad pair included when the row is 16 bytes, so the pointer moves by
// the row), the SSUB16s, SMUAD + SMLAD for pairs 0 and 1, SMLALD for the rest, a 64-bit compare
// (CMP, SBCS) and its branch, and half of the loop's CMP and BNE (two units an iteration; an odd
// first unit is taken before the loop). The arithmetic is packed_distance()'s
// instruction for instruction and the compare is the same strict `d < best`, so it finds the unit
// the portable loop finds (the tests run the portable loop; the board bench checks the two agree).
// w runs from `first` to `end` (at least one row); returns the winner's row and its distance.
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32 && defined(__thumb2__)
constexpr bool kSearchInAssembly = true;
constexpr bool kHostPackedUpdate = false;
inline void update_row_host(Component*, const Component*, std::int32_t) {}
// One unit's 64-bit compare with the best so far (its row already loaded and summed into r1:r0).
#define FTSKILL_SOM_SEARCH_COMPARE \
  "cmp r0, %[blo]\n\t"             \
  "sbcs r2, r1, %[bhi]\n\t"        \
  "bcs 2f\n\t"                     \
  "mov %[blo], r0\n\t"             \
  "mov %[bhi], r1\n\t"             \
  "sub %[bw], %[w], %[row]\n\t"    \
  "2:\n\t"
#define FTSKILL_SOM_SEARCH_THREE_PAIRS \
  "ssub16 r0, %[x0], r0\n\t"           \
  "ssub16 r1, %[x1], r1\n\t"           \
  "ssub16 r2, %[x2], r2\n\t"           \
  "smuad r0, r0, r0\n\t"               \
  "smlad r0, r1, r1, r0\n\t"           \
  "movs r1, #0\n\t"                    \
  "smlald r0, r1, r2, r2\n\t"
#define FTSKILL_SOM_SEARCH_FOUR_PAIRS \
  "ssub16 r0, %[x0], r0\n\t"          \
  "ssub16 r1, %[x1], r1\n\t"          \
  "ssub16 r2, %[x2], r2\n\t"          \
  "ssub16 r3, %[x3], r3\n\t"          \
  "smuad r0, r0, r0\n\t"              \
  "smlad r0, r1, r1, r0\n\t"          \
  "movs r1, #0\n\t"                   \
  "smlald r0, r1, r2, r2\n\t"         \
  "smlald r0, r1, r3, r3\n\t"
#define FTSKILL_SOM_SEARCH_LOOP \
  "cmp %[w], %[end]\n\t"        \
  "bne 1b\n\t"
template <int P, int kRowBytes>
inline const Component* search_rows(const PackedInput<P>& x, const Component*, const Component* first,
                                    const Component* end, SquaredDistance& best_out) {
  static_assert((P == 3 && (kRowBytes == 12 || kRowBytes == 16)) || (P == 4 && kRowBytes == 16), "P 3 or 4");
  constexpr int kRow = kRowBytes / 2;  // components a row
  register std::uint32_t r0 asm("r0");
  register std::uint32_t r1 asm("r1");
  register std::uint32_t r2 asm("r2");
  register std::uint32_t r3 asm("r3");
  // The loop takes two units an iteration; an odd first unit is done here, so it always starts
  // with a best (the first unit's, which any later unit must beat strictly).
  const Component* w = first;
  const Component* bw = first;
  SquaredDistance first_d = 0;
  if (((end - first) / kRow) % 2 != 0) {
    first_d = packed_distance<P>(x, first);
    w = first + kRow;
  } else {
    first_d = ~SquaredDistance{0};
  }
  std::uint32_t blo = static_cast<std::uint32_t>(first_d), bhi = static_cast<std::uint32_t>(first_d >> 32);
  if (w != end) {
    if constexpr (P == 3 && kRowBytes == 12) {
      asm volatile("1:\n\t"
                   "ldmia %[w]!, {r0, r1, r2}\n\t" FTSKILL_SOM_SEARCH_THREE_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                   "ldmia %[w]!, {r0, r1, r2}\n\t" FTSKILL_SOM_SEARCH_THREE_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                       FTSKILL_SOM_SEARCH_LOOP
                   : [w] "+r"(w), [blo] "+r"(blo), [bhi] "+r"(bhi), [bw] "+r"(bw), "=&r"(r0), "=&r"(r1), "=&r"(r2)
                   : [x0] "r"(x.pair[0]), [x1] "r"(x.pair[1]), [x2] "r"(x.pair[2]), [end] "r"(end),
                     [row] "I"(kRowBytes)
                   : "cc");
    } else if constexpr (P == 3) {
      asm volatile("1:\n\t"
                   "ldmia %[w]!, {r0, r1, r2, r3}\n\t" FTSKILL_SOM_SEARCH_THREE_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                   "ldmia %[w]!, {r0, r1, r2, r3}\n\t" FTSKILL_SOM_SEARCH_THREE_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                       FTSKILL_SOM_SEARCH_LOOP
                   : [w] "+r"(w), [blo] "+r"(blo), [bhi] "+r"(bhi), [bw] "+r"(bw), "=&r"(r0), "=&r"(r1), "=&r"(r2),
                     "=&r"(r3)
                   : [x0] "r"(x.pair[0]), [x1] "r"(x.pair[1]), [x2] "r"(x.pair[2]), [end] "r"(end),
                     [row] "I"(kRowBytes)
                   : "cc");
    } else {
      asm volatile("1:\n\t"
                   "ldmia %[w]!, {r0, r1, r2, r3}\n\t" FTSKILL_SOM_SEARCH_FOUR_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                   "ldmia %[w]!, {r0, r1, r2, r3}\n\t" FTSKILL_SOM_SEARCH_FOUR_PAIRS FTSKILL_SOM_SEARCH_COMPARE
                       FTSKILL_SOM_SEARCH_LOOP
                   : [w] "+r"(w), [blo] "+r"(blo), [bhi] "+r"(bhi), [bw] "+r"(bw), "=&r"(r0), "=&r"(r1), "=&r"(r2),
                     "=&r"(r3)
                   : [x0] "r"(x.pair[0]), [x1] "r"(x.pair[1]), [x2] "r"(x.pair[2]), [x3] "r"(x.pair[3]),
                     [end] "r"(end), [row] "I"(kRowBytes)
                   : "cc");
    }
  }
  best_out = (static_cast<SquaredDistance>(bhi) << 32) | blo;
  return bw;
}
#undef FTSKILL_SOM_SEARCH_LOOP
#undef FTSKILL_SOM_SEARCH_FOUR_PAIRS
#undef FTSKILL_SOM_SEARCH_THREE_PAIRS
#undef FTSKILL_SOM_SEARCH_COMPARE
#elif defined(__SSE2__)
// The host (x86-64, where SSE2 is part of the base instruction set): rows of 8 components, one
// unit a step in 128-bit lanes. PSUBW gives the 8 differences (they fit 16 bits, NUMBER FORMAT
// 2.), PMADDWD the 4 sums of two squares (each < 2^31, exact), then the two halves are summed in
// 32 bits (< 2^32, exact as unsigned) and those two in 64: the same integer as the board's, with
// the same strict `d < best`. Pad components are 0 in the input and in every row, so they add 0.
// Only for rows of 8 components (kStride 8, the host's capacity); the portable loop otherwise.
constexpr bool kSearchInAssembly = true;
template <int P, int kRowBytes>
inline const Component* search_rows(const PackedInput<P>&, const Component* in, const Component* first,
                                    const Component* end, SquaredDistance& best_out) {
  static_assert(kRowBytes == 16, "rows of 8 components");
  const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in));
  SquaredDistance best = ~SquaredDistance{0};
  const Component* bw = first;
  for (const Component* w = first; w != end; w += 8) {
    const __m128i d = _mm_sub_epi16(x, _mm_loadu_si128(reinterpret_cast<const __m128i*>(w)));
    const __m128i s = _mm_madd_epi16(d, d);
    const __m128i t = _mm_add_epi32(s, _mm_srli_epi64(s, 32));
    const SquaredDistance dist = static_cast<SquaredDistance>(static_cast<std::uint32_t>(_mm_cvtsi128_si32(t))) +
                                 static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(t, 8)));
    if (dist < best) {
      best = dist;
      bw = w;
    }
  }
  best_out = best;
  return bw;
}
// The training update of one row of 8 on the host: w_k + floor((f d_k + 2^14) / 2^15), the
// portable update_unit()'s arithmetic in 16-bit lanes. f <= 2^15; the product f d needs 32 bits,
// made from PMULLW and PMULHW; the result lies between w and x, so the packs and the add neither
// saturate nor wrap. f = 2^15 (alpha 1, the neighbourhood's centre) gives d exactly: w becomes x.
// Pad components are 0 in x and w and stay 0.
constexpr bool kHostPackedUpdate = true;
inline void update_row_host(Component* w, const Component* x, std::int32_t f) {
  const __m128i wv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w));
  const __m128i xv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(x));
  if (f >= 32768) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(w), xv);
    return;
  }
  const __m128i d = _mm_sub_epi16(xv, wv);
  const __m128i fv = _mm_set1_epi16(static_cast<std::int16_t>(f));
  const __m128i lo = _mm_mullo_epi16(fv, d);
  const __m128i hi = _mm_mulhi_epi16(fv, d);
  const __m128i half = _mm_set1_epi32(1 << 14);
  const __m128i p0 = _mm_srai_epi32(_mm_add_epi32(_mm_unpacklo_epi16(lo, hi), half), 15);
  const __m128i p1 = _mm_srai_epi32(_mm_add_epi32(_mm_unpackhi_epi16(lo, hi), half), 15);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(w), _mm_add_epi16(wv, _mm_packs_epi32(p0, p1)));
}
#else
constexpr bool kSearchInAssembly = false;
constexpr bool kHostPackedUpdate = false;
inline void update_row_host(Component*, const Component*, std::int32_t) {}
// Never called without the DSP instructions (the search takes the portable loop); declared so
// that the map's code names one function on every target.
template <int P, int kRowBytes>
inline const Component* search_rows(const PackedInput<P>&, const Component*, const Component* first, const Component*,
                                    SquaredDistance&) {
  return first;
}
#endif
template <int P>
inline SquaredDistance squared_distance_packed(const Component* x, const Component* w) {
  return packed_distance<P>(pack<P>(x), w);
}
// Unrolled, with the first four squares summed in 32 bits as the board does (exact: below 2^32),
// so that the host compiler keeps the sums in registers (and may use its own packed
// multiply-adds); the result is the same integer whatever the order.
template <int P>
inline SquaredDistance squared_distance_scalar(const Component* x, const Component* w) {
  std::uint32_t low = 0;
  SquaredDistance high = 0;
#pragma GCC unroll 8
  for (int k = 0; k < 2 * P; ++k) {
    const std::int32_t d = static_cast<std::int32_t>(x[k]) - w[k];
    if (k < 4) {
      low += static_cast<std::uint32_t>(d * d);
    } else {
      high += static_cast<std::uint32_t>(d * d);
    }
  }
  return high + low;
}
template <int P>
inline SquaredDistance squared_distance(const Component* x, const Component* w) {
  return kPackedArithmetic ? squared_distance_packed<P>(x, w) : squared_distance_scalar<P>(x, w);
}
}  // namespace detail

// ----- values the map hands out and takes -----

using Label = std::uint8_t;              // a state or error class, 0..254
constexpr Label kUnlabelled = 0xFF;
using UnitIndex = std::uint16_t;         // y x width + x
constexpr UnitIndex kNoUnit = 0xFFFF;
constexpr std::uint32_t kNoThreshold = 0xFFFFFFFFu;  // mu: never unknown
constexpr std::uint32_t kRadiusOne = 65536;          // radius in 1/65536 lattice units
constexpr std::uint32_t kRadiusMax = 64u * kRadiusOne;
constexpr std::uint16_t kDefaultSteepness = 10u * 256u;  // k = 10 per full scale (docs/som.md)

// The lattice in use. width 1..kMaxWidth, height 1..kMaxHeight, inputs 1..kMaxInputs.
struct Shape {
  std::uint8_t width = 0;
  std::uint8_t height = 0;
  std::uint8_t inputs = 0;
  Topology topology = Topology::kRect;
};

// What best_match() found. Not found (unit == kNoUnit, unknown = true) only when the map has no
// shape or the sample had a component out of range.
struct Match {
  UnitIndex unit = kNoUnit;
  std::uint8_t x = 0;  // column of the unit
  std::uint8_t y = 0;  // row of the unit
  Label label = kUnlabelled;
  bool unknown = true;                    // squared_distance > mu²
  SquaredDistance squared_distance = 0;   // ||x - w_c||² in LSB²
  constexpr bool found() const { return unit != kNoUnit; }
};

// On-line training (off by default). One schedule of `steps` updates, SOM_PAK's (see WHAT IT IS);
// two phases (ordering, tuning) are two schedules, one configure_training() each.
struct TrainingConfig {
  bool enabled = false;
  Neighbourhood neighbourhood = Neighbourhood::kBubble;
  std::uint32_t steps = 0;                 // L >= 1 when enabled
  Unorm alpha = 0;                         // alpha(0) in (0, 1] when enabled
  std::uint32_t radius_q16 = kRadiusOne;   // radius(0) x 65536, in [1, 64] lattice units
  std::uint16_t units_per_call = 64;       // units continue_update() visits at most, >= 1
};

struct TrainingState {
  std::uint32_t step = 0;         // updates started under the current schedule (t of the last + 1)
  bool pending = false;           // an update is under way: continue_update() finishes it
  bool finished = false;          // all `steps` updates done
  UnitIndex winner = kNoUnit;     // of the update under way, or of the last one
  Unorm alpha = 0;                // alpha(t) of that update
  std::uint32_t radius_q16 = 0;   // radius(t) of that update
};

struct UpdateProgress {
  std::uint16_t visited = 0;  // units examined by this call (<= units_per_call)
  bool done = true;           // no update is pending after this call
};

struct Diagnostics {
  std::uint32_t invalid_inputs = 0;     // samples refused for a component out of range
  std::uint32_t invalid_weights = 0;    // set_weights() calls refused for a value out of range
  std::uint32_t updates_completed = 0;  // training updates finished, over all schedules
};

// ----- the map -----

template <int kMaxWidth, int kMaxHeight, int kMaxInputs>
class SelfOrganizingMap {
  static_assert(kMaxWidth >= 1 && kMaxWidth <= 255, "width 1..255 (a column fits a byte)");
  static_assert(kMaxHeight >= 1 && kMaxHeight <= 255, "height 1..255 (a row fits a byte)");
  static_assert(kMaxWidth * kMaxHeight < kNoUnit, "units must be indexable by a UnitIndex");
  static_assert(kMaxInputs >= 1 && kMaxInputs <= 8, "1..8 inputs: the distance bound is proved for 8");

 public:
  static constexpr int kMaxUnits = kMaxWidth * kMaxHeight;
  static constexpr int kStride = (kMaxInputs + 1) / 2 * 2;  // components a row, even (packed pairs)
  using Input = Component[kMaxInputs];  // components past inputs() are ignored

  // An empty map: no shape (best_match() finds nothing), training off. O(kMaxUnits x kStride).
  SelfOrganizingMap() { reset(Shape{}); }

  // ----- shape, weights, labels, settings -----

  // Take a new shape: weights 0 (the centre of every range), every unit unlabelled, mu =
  // kNoThreshold, k = kDefaultSteepness, training off (config default, schedule reset, any update
  // under way dropped). kInvalidArgument, nothing changed, when a dimension is 0 or above its
  // capacity. O(kMaxUnits x kStride).
  Status reshape(const Shape& s) {
    if (s.width == 0 || s.width > kMaxWidth || s.height == 0 || s.height > kMaxHeight || s.inputs == 0 ||
        s.inputs > kMaxInputs || (s.topology != Topology::kRect && s.topology != Topology::kHexa)) {
      return Status::kInvalidArgument;
    }
    reset(s);
    return Status::kOk;
  }
  const Shape& shape() const { return shape_; }
  int units() const { return units_; }
  int inputs() const { return shape_.inputs; }

  // Index of the unit at column x, row y; kNoUnit outside the lattice. O(1).
  UnitIndex unit_at(int x, int y) const {
    if (x < 0 || y < 0 || x >= shape_.width || y >= shape_.height) return kNoUnit;
    return static_cast<UnitIndex>(y * shape_.width + x);
  }

  // Replace the weights of unit i with x[0..inputs()). kOutOfRange for i >= units(),
  // kInvalidArgument (counted) for a component out of range; nothing changed then. O(n).
  Status set_weights(UnitIndex i, const Input& x) {
    if (i >= units_) return Status::kOutOfRange;
    Component in[kStride];
    if (!load(x, in)) {
      ++diag_.invalid_weights;
      return Status::kInvalidArgument;
    }
    std::memcpy(&w_[i][0], in, sizeof in);
    return Status::kOk;
  }
  // The weights of unit i (inputs() components), or nullptr for i >= units(). O(1).
  const Component* weights(UnitIndex i) const { return i < units_ ? &w_[i][0] : nullptr; }

  // Label unit i (kUnlabelled clears it). kOutOfRange for i >= units(). O(1).
  Status set_label(UnitIndex i, Label l) {
    if (i >= units_) return Status::kOutOfRange;
    label_[i] = l;
    return Status::kOk;
  }
  // The label of unit i; kUnlabelled for an unlabelled unit and for i >= units(). O(1).
  Label label(UnitIndex i) const { return i < units_ ? label_[i] : kUnlabelled; }
  // Forget every label. O(units).
  void clear_labels() {
    for (int i = 0; i < kMaxUnits; ++i) label_[i] = kUnlabelled;
  }

  // The unknown threshold mu in LSB (a distance, not its square): a sample is unknown when its
  // best-match distance exceeds mu (seed 003 §6.2). kNoThreshold: never unknown. O(1).
  void set_unknown_threshold(std::uint32_t mu) {
    mu_ = mu;
    mu_squared_ = mu == kNoThreshold ? ~SquaredDistance{0} : static_cast<SquaredDistance>(mu) * mu;
  }
  std::uint32_t unknown_threshold() const { return mu_; }

  // The activation steepness k, per full scale, x 256 (k_q8 = 2560: o = exp(-10 d / full scale)).
  // 0 makes every activation 1. O(1).
  void set_activation_steepness(std::uint16_t k_q8) { k_q8_ = k_q8; }
  std::uint16_t activation_steepness() const { return k_q8_; }

  // ----- monitoring -----

  // The best-matching unit of x (squared Euclidean distance over inputs(), first unit wins a
  // tie), its label and the unknown flag (distance > mu). Not found when the map has no shape
  // or a component of x is out of range (counted). Never changes the weights; during an update
  // under way it sees the units updated so far. O(U x P), see COST; one division.
  Match best_match(const Input& x) const {
    Match m;
    Component in[kStride];
    if (units_ == 0) return m;
    if (!load(x, in)) {
      ++diag_.invalid_inputs;
      return m;
    }
    SquaredDistance d = 0;
    m.unit = search(in, d);
    m.x = static_cast<std::uint8_t>(m.unit % shape_.width);
    m.y = static_cast<std::uint8_t>(m.unit / shape_.width);
    m.label = label_[m.unit];
    m.squared_distance = d;
    m.unknown = d > mu_squared_;
    return m;
  }

  // ||x - w_i||² for unit i; kOutOfRange for i >= units(), kInvalidArgument (counted) for a
  // component out of range. O(P).
  Status squared_distance(const Input& x, UnitIndex i, SquaredDistance& out) const {
    if (i >= units_) return Status::kOutOfRange;
    Component in[kStride];
    if (!load(x, in)) {
      ++diag_.invalid_inputs;
      return Status::kInvalidArgument;
    }
    out = distance_to(in, i);
    return Status::kOk;
  }

  // o = exp(-k d) for a squared distance d² (seed 003 §3.2), d = sqrt(d²) / 16384 in full
  // scales, as a Unorm (1.0 = 32768). |o - exp(-k d)| <= 2.5 + k/4 LSB (table 2, the 1/65536
  // floor of u 0.5, d rounded to 1/4 LSB k/4). O(1): one square root + a table read, about 440
  // instructions.
  Unorm activation(SquaredDistance squared) const {
    // 4 d in LSB, rounded: d² < 2^34, so 16 d² < 2^38 and 4 d < 2^19.
    const std::uint64_t d4 = isqrt_rounded(squared << 4);
    // u = k d = (k_q8 / 2^8) (d4 / 2^16); in 1/65536: k_q8 x d4 / 2^8 (the product < 2^35).
    const std::uint64_t u = (static_cast<std::uint64_t>(k_q8_) * d4) >> 8;
    return u >= (static_cast<std::uint64_t>(detail::kExpEnd) << 16) ? Unorm{0} : exp_neg(static_cast<std::uint32_t>(u));
  }

  // The activations of units [first, first + count) for x, into out[0..count): the map view, a
  // slice at a time. kOutOfRange when the slice passes units(), kInvalidArgument (counted) for a
  // component out of range; out untouched then. O(count x P), about 460 instructions a unit.
  Status activations(const Input& x, UnitIndex first, UnitIndex count, Unorm* out) const {
    if (static_cast<int>(first) + count > units_) return Status::kOutOfRange;
    Component in[kStride];
    if (!load(x, in)) {
      ++diag_.invalid_inputs;
      return Status::kInvalidArgument;
    }
    for (int i = 0; i < count; ++i) out[i] = activation(distance_to(in, static_cast<UnitIndex>(first + i)));
    return Status::kOk;
  }

  // ----- on-line training -----

  // Replace the training settings and restart the schedule (step 0; an update under way is
  // dropped, the units it already moved stay moved). kInvalidArgument, nothing changed, when
  // radius_q16 is outside [kRadiusOne, kRadiusMax], units_per_call is 0, alpha > 1, the
  // neighbourhood is unknown, or (enabled) steps or alpha is 0. O(1).
  Status configure_training(const TrainingConfig& c) {
    if (c.radius_q16 < kRadiusOne || c.radius_q16 > kRadiusMax || c.units_per_call == 0 || c.alpha > kUnormOne ||
        (c.neighbourhood != Neighbourhood::kBubble && c.neighbourhood != Neighbourhood::kGaussian) ||
        (c.enabled && (c.steps == 0 || c.alpha == 0))) {
      return Status::kInvalidArgument;
    }
    training_ = c;
    state_ = TrainingState{};
    return Status::kOk;
  }
  const TrainingConfig& training_config() const { return training_; }
  TrainingState training_state() const {
    TrainingState s = state_;
    s.finished = training_.enabled && !state_.pending && state_.step >= training_.steps;
    return s;
  }

  // Begin update t = training_state().step of the schedule with sample x: find its winner c,
  // fix alpha(t) and radius(t), and mark the units to visit (the box around c that can hold a
  // non-zero h_ci). No weight changes yet: continue_update() makes them.
  //   kOk                the update is pending
  //   kRefused           training is off, the map has no shape, or the schedule is finished
  //   kBusy              the previous update is still pending; nothing changed
  //   kInvalidArgument   a component of x is out of range (counted); nothing changed
  // Cost: best_match() + about 800 instructions (three 64-bit divisions, libgcc).
  Status start_update(const Input& x) {
    if (!training_.enabled || units_ == 0 || state_.step >= training_.steps) return Status::kRefused;
    if (state_.pending) return Status::kBusy;
    if (!load(x, sample_)) {
      ++diag_.invalid_inputs;
      return Status::kInvalidArgument;
    }
    SquaredDistance unused = 0;
    const UnitIndex c = search(sample_, unused);
    plan_update(c);
    return Status::kOk;
  }

  // Continue the pending update: visit at most units_per_call units of its box, in row order,
  // and move each by h_ci(t) (x - w_i). An update split over any number of calls leaves the same
  // weights as one done in a single call (each unit's change depends on x, c, alpha(t) and
  // radius(t) only). Nothing pending: visited 0, done. Cost: visited x (42 + 9n) instructions
  // (bubble) or x (73 + 9n) (gaussian), never more than units_per_call units.
  UpdateProgress continue_update() {
    UpdateProgress p;
    if (!state_.pending) return p;
    int x = cursor_x_, y = cursor_y_, visited = 0;
    bool pending = true;
    const int budget = training_.units_per_call;
    while (pending && visited < budget) {
      update_unit(x, y);
      ++visited;
      if (++x > box_x1_) {
        x = box_x0_;
        pending = ++y <= box_y1_;
      }
    }
    cursor_x_ = static_cast<std::uint8_t>(x);
    cursor_y_ = static_cast<std::uint8_t>(y);
    state_.pending = pending;
    if (!pending) ++diag_.updates_completed;
    p.visited = static_cast<std::uint16_t>(visited);
    p.done = !pending;
    return p;
  }

  // One whole training update (start_update(), then continue_update() until done), for the host
  // trainer and the tests. Statuses as start_update(). Cost: best_match() + O(box) (at most
  // every unit): not bounded per control period; the board uses the two calls above.
  Status train(const Input& x) {
    const Status s = start_update(x);
    if (!ok(s)) return s;
    while (!continue_update().done) {
    }
    return Status::kOk;
  }

  Diagnostics diagnostics() const { return diag_; }

 private:
  void reset(const Shape& s) {
    shape_ = s;
    units_ = s.width * s.height;
    std::memset(w_, 0, sizeof w_);
    clear_labels();
    set_unknown_threshold(kNoThreshold);
    k_q8_ = kDefaultSteepness;
    training_ = TrainingConfig{};
    state_ = TrainingState{};
  }

  // Copy x[0..inputs) into a padded row (the pad lanes 0, as in every weight row); false when a
  // component is out of range. O(n).
  bool load(const Input& x, Component (&out)[kStride]) const {
    for (int k = 0; k < kStride; ++k) out[k] = 0;
    for (int k = 0; k < shape_.inputs; ++k) {
      if (!component_valid(x[k])) return false;
      out[k] = x[k];
    }
    return true;
  }

  SquaredDistance distance_to(const Component* in, UnitIndex i) const {
    return with_pairs([&](auto pairs) { return detail::squared_distance<decltype(pairs)::value>(in, &w_[i][0]); });
  }
  // The first unit of least squared distance.
  UnitIndex search(const Component* in, SquaredDistance& best) const {
    return with_pairs([&](auto pairs) { return search_with<decltype(pairs)::value>(in, best); });
  }
  // Calls f(std::integral_constant<int, P>) for the shape's P = ceil(inputs / 2), so each kernel
  // is unrolled and keeps the components of x in registers. A P the shape rules out is still
  // compiled; it is capped at the pairs of a row so that it cannot read past one.
  template <typename F>
  auto with_pairs(F&& f) const {
    constexpr int kPairs = kStride / 2;
    switch ((shape_.inputs + 1) / 2) {
      case 1: return f(std::integral_constant<int, 1>{});
      case 2: return f(std::integral_constant<int, (2 < kPairs ? 2 : kPairs)>{});
      case 3: return f(std::integral_constant<int, (3 < kPairs ? 3 : kPairs)>{});
      default: return f(std::integral_constant<int, kPairs>{});
    }
  }
  template <int P>
  UnitIndex search_with(const Component* in, SquaredDistance& best_out) const {
    SquaredDistance best = ~SquaredDistance{0};  // above any distance (< 2^33)
    const Component* const first = &w_[0][0];
    const Component* const end = first + units_ * kStride;  // units_ >= 1 here
    const Component* best_w = first;
    const detail::PackedInput<P> x = detail::pack<P>(in);  // unused without the DSP instructions
    // The loop walks a pointer and keeps the winner's row, not its index (one instruction a unit
    // less); the index is computed once at the end.
    if constexpr (detail::kSearchInAssembly && (detail::kPackedArithmetic
                                                    ? (P == 3 || P == 4) && (P == 4 ? kStride == 8 : kStride >= 6)
                                                    : kStride == 8)) {
      const Component* const row = detail::search_rows<P, kStride * 2>(x, in, first, end, best_out);
      return static_cast<UnitIndex>((row - first) / kStride);
    }
    for (const Component* w = first; w != end; w += kStride) {
      const SquaredDistance d = detail::kPackedArithmetic ? detail::packed_distance<P>(x, w)
                                                          : detail::squared_distance_scalar<P>(in, w);
      if (d < best) {  // strict: the first unit keeps a tie
        best = d;
        best_w = w;
      }
    }
    best_out = best;
    return static_cast<UnitIndex>((best_w - first) / kStride);
  }

  // The schedule of update t (SOM_PAK som_training) and the box of units it can move.
  void plan_update(UnitIndex c) {
    const std::uint64_t steps = training_.steps;
    const std::uint64_t left = steps - state_.step;  // L - t, in [1, L]
    const Unorm alpha = static_cast<Unorm>((static_cast<std::uint64_t>(training_.alpha) * left) / steps);
    const std::uint64_t radius =
        kRadiusOne + ((static_cast<std::uint64_t>(training_.radius_q16) - kRadiusOne) * left) / steps;
    const std::uint64_t radius_squared = radius * radius;  // < 2^44: radius(t) <= 64 x 2^16
    std::uint64_t reach = 0;  // the largest lattice_distance4 a unit may have to be moved
    if (training_.neighbourhood == Neighbourhood::kBubble) {
      // dist <= radius  <=>  4 dist² <= 4 radius², and 4 dist² is an integer: <= floor(4 r²).
      reach = radius_squared >> 30;  // 4 radius_q16² / 2^32
    } else {
      // u = dist² / (2 r²) = q / (8 r²) for q = 4 dist²; in 1/65536: q x 2^45 / radius_q16².
      // gauss_ = floor(2^61 / radius_q16²) <= 2^29 (radius >= 1), so u_q16 = (q gauss_) >> 16
      // (q < 2^19, the product < 2^48). Units with u >= 16 get h = 0 and are left out.
      gauss_ = (std::uint64_t{1} << 61) / radius_squared;
      reach = ((std::uint64_t{1} << 36) - 1u) / gauss_;
    }
    reach_ = reach;
    alpha_ = alpha;
    // The box: rect |dy| <= sqrt(reach / 4), hexa |dy| <= sqrt(reach / 3); |2 dx| - 1 <= sqrt(reach).
    const int cx = c % shape_.width;
    const int cy = c / shape_.width;
    const int half_h = static_cast<int>(isqrt_floor(reach / 3u));
    const int half_w = (static_cast<int>(isqrt_floor(reach)) + 1) / 2;
    box_x0_ = clamp_to(cx - half_w, shape_.width);
    box_x1_ = clamp_to(cx + half_w, shape_.width);
    box_y0_ = clamp_to(cy - half_h, shape_.height);
    box_y1_ = clamp_to(cy + half_h, shape_.height);
    cursor_x_ = box_x0_;
    cursor_y_ = box_y0_;
    winner_x_ = static_cast<std::uint8_t>(cx);
    winner_y_ = static_cast<std::uint8_t>(cy);
    state_.winner = c;
    state_.alpha = alpha;
    state_.radius_q16 = static_cast<std::uint32_t>(radius);
    state_.pending = true;
    ++state_.step;
  }
  static std::uint8_t clamp_to(int v, int size) {
    return static_cast<std::uint8_t>(v < 0 ? 0 : (v >= size ? size - 1 : v));
  }

  // h_ci(t) for one unit, then w_i := w_i + round(f (x - w_i) / 2^15). f <= 2^15 keeps w_i between
  // w_i and x (NUMBER FORMAT 1.). '>>' of a negative int32 is an arithmetic shift in GCC (and in
  // C++20), so the rounding is floor(f d / 2^15 + 1/2).
  void update_unit(int x, int y) {
    const std::uint32_t q = lattice_distance4(shape_.topology, winner_x_, winner_y_, x, y);
    if (q > reach_) return;
    std::int32_t f = alpha_;
    if (training_.neighbourhood == Neighbourhood::kGaussian) {
      const Unorm h = exp_neg(static_cast<std::uint32_t>((static_cast<std::uint64_t>(q) * gauss_) >> 16));
      f = static_cast<std::int32_t>((static_cast<std::uint32_t>(alpha_) * h + (1u << 14)) >> 15);
    }
    if (f == 0) return;
    Component* w = &w_[y * shape_.width + x][0];
    if constexpr (detail::kHostPackedUpdate && kStride == 8) {
      detail::update_row_host(w, sample_, f);
      return;
    }
    const int n = shape_.inputs;
    for (int k = 0; k < n; ++k) {
      const std::int32_t d = static_cast<std::int32_t>(sample_[k]) - w[k];
      w[k] = static_cast<Component>(w[k] + ((f * d + (1 << 14)) >> 15));
    }
  }

  Shape shape_{};
  int units_ = 0;
  std::uint32_t mu_ = kNoThreshold;
  SquaredDistance mu_squared_ = ~SquaredDistance{0};
  std::uint16_t k_q8_ = kDefaultSteepness;
  TrainingConfig training_{};
  TrainingState state_{};
  // The update under way (plan_update()).
  Component sample_[kStride] = {};
  std::uint64_t gauss_ = 0;
  std::uint64_t reach_ = 0;
  Unorm alpha_ = 0;
  std::uint8_t winner_x_ = 0, winner_y_ = 0;
  std::uint8_t box_x0_ = 0, box_x1_ = 0, box_y0_ = 0, box_y1_ = 0;
  std::uint8_t cursor_x_ = 0, cursor_y_ = 0;
  mutable Diagnostics diag_{};
  alignas(4) Component w_[kMaxUnits][kStride];
  Label label_[kMaxUnits];
};

}  // namespace ftskill::som
