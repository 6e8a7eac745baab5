// firmware/config/field_text.cpp — the text form of one field (board_config.hpp): decimal numbers
// read and written without the C library's strtod and printf (newlib's allocate), and the lines
// that describe a refusal.
#include <cmath>
#include <cstring>

#include "config/board_config.hpp"
#include "core/text_writer.hpp"

namespace ftskill::config {
namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactPow10 = 22;   // 10^22 is the largest power of ten a double holds exactly
constexpr int kMaxMantissaDigits = 19;  // fit in a u64
constexpr double kFloatMax = 3.4028234663852886e38;

// x 10^k in double: at most three roundings (k in [-66, 66]; beyond it the result is 0 or inf
// for every float-sized x anyway, so k is clamped by the caller).
double scale10(double x, int k) {
  while (k > kMaxExactPow10) {
    x *= kPow10[kMaxExactPow10];
    k -= kMaxExactPow10;
  }
  while (k < -kMaxExactPow10) {
    x /= kPow10[kMaxExactPow10];
    k += kMaxExactPow10;
  }
  return k >= 0 ? x * kPow10[k] : x / kPow10[-k];
}

// A decimal number as the text wrote it: (-1)^negative x mantissa x 10^exponent. Digits past the
// 19th significant one are dropped (they move the value by less than 1e-18, relative).
struct Decimal {
  bool negative = false;
  bool integer = true;  // no point and no exponent in the text
  std::uint64_t mantissa = 0;
  int exponent = 0;
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits [exponent]; all of t[0 .. n).
bool read_decimal(const char* t, std::size_t n, Decimal& out) {
  Decimal d;
  std::size_t i = 0;
  if (i < n && (t[i] == '+' || t[i] == '-')) d.negative = t[i++] == '-';
  int kept = 0;
  bool any = false;
  bool fraction = false;
  for (; i < n; ++i) {
    if (t[i] == '.' && !fraction) {
      fraction = true;
      d.integer = false;
      continue;
    }
    if (!is_digit(t[i])) break;
    any = true;
    const auto digit = static_cast<std::uint64_t>(t[i] - '0');
    if (d.mantissa == 0 && digit == 0) {
      if (fraction) --d.exponent;  // a leading zero: only its place counts
    } else if (kept < kMaxMantissaDigits) {
      d.mantissa = d.mantissa * 10 + digit;
      ++kept;
      if (fraction) --d.exponent;
    } else if (!fraction) {
      ++d.exponent;  // a dropped integer digit still counts its place
    }
  }
  if (!any) return false;
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    d.integer = false;
    ++i;
    bool negative = false;
    if (i < n && (t[i] == '+' || t[i] == '-')) negative = t[i++] == '-';
    if (i == n) return false;
    int e = 0;
    for (; i < n && is_digit(t[i]); ++i) {
      if (e < 100000) e = e * 10 + (t[i] - '0');
    }
    d.exponent += negative ? -e : e;
  }
  if (i != n) return false;
  out = d;
  return true;
}

enum class Reading : std::uint8_t { kOk, kBadText, kOutOfRange };

// The nearest float (see board_config.hpp for the one exception); kOutOfRange beyond the float
// range.
Reading decimal_to_float(const Decimal& d, float& out) {
  double v = 0.0;
  if (d.mantissa != 0) {
    const int e = d.exponent < -400 ? -400 : (d.exponent > 400 ? 400 : d.exponent);
    v = scale10(static_cast<double>(d.mantissa), e);
    if (!(v <= kFloatMax)) return Reading::kOutOfRange;
  }
  const auto f = static_cast<float>(v);
  out = d.negative ? -f : f;
  return Reading::kOk;
}

bool text_to_float(const char* t, std::size_t n, float& out) {
  Decimal d;
  return read_decimal(t, n, d) && decimal_to_float(d, out) == Reading::kOk;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// x > 0 in exactly p significant digits (1..9), trailing zeros dropped, plain between 1e-5 and
// 1e9, else d.ddde±X. Returns the length written to out (no NUL; at most 16 characters).
std::size_t write_significant(double x, int p, char* out) {
  int e = 0;  // x = m x 10^e, 1 <= m < 10
  for (double y = x; y >= 10.0; y /= 10.0) ++e;
  for (double y = x; y < 1.0; y *= 10.0) --e;
  const auto limit = static_cast<std::uint64_t>(kPow10[p]);
  std::uint64_t q = static_cast<std::uint64_t>(scale10(x, p - 1 - e) + 0.5);
  if (q >= limit) {  // the estimate of e was one low, or rounding carried into a new digit
    ++e;
    q = static_cast<std::uint64_t>(scale10(x, p - 1 - e) + 0.5);
  } else if (q < limit / 10) {
    --e;
    q = static_cast<std::uint64_t>(scale10(x, p - 1 - e) + 0.5);
  }
  if (q >= limit) q = limit - 1;  // cannot happen after one correction; keeps p digits regardless
  char digits[9];
  for (int k = p - 1; k >= 0; --k) {
    digits[k] = static_cast<char>('0' + q % 10);
    q /= 10;
  }
  while (p > 1 && digits[p - 1] == '0') --p;
  std::size_t n = 0;
  if (e >= 9 || e < -5) {
    out[n++] = digits[0];
    if (p > 1) out[n++] = '.';
    for (int k = 1; k < p; ++k) out[n++] = digits[k];
    out[n++] = 'e';
    if (e < 0) out[n++] = '-';
    const int a = e < 0 ? -e : e;
    if (a >= 10) out[n++] = static_cast<char>('0' + a / 10);
    out[n++] = static_cast<char>('0' + a % 10);
  } else if (e >= 0) {
    for (int k = 0; k <= e; ++k) out[n++] = k < p ? digits[k] : '0';
    if (p > e + 1) out[n++] = '.';
    for (int k = e + 1; k < p; ++k) out[n++] = digits[k];
  } else {
    out[n++] = '0';
    out[n++] = '.';
    for (int k = 0; k < -e - 1; ++k) out[n++] = '0';
    for (int k = 0; k < p; ++k) out[n++] = digits[k];
  }
  return n;
}

// The shortest decimal that text_to_float() reads back to f's bits. out holds
// kFieldTextCapacity; NUL-terminated; returns the length.
std::size_t write_float(float f, char* out) {
  std::size_t n = 0;
  if (std::signbit(f)) out[n++] = '-';
  const double x = static_cast<double>(f < 0.0f ? -f : f);
  if (x == 0.0) {
    out[n++] = '0';
    out[n] = '\0';
    return n;
  }
  std::size_t len = 0;
  for (int p = 1; p <= 9; ++p) {
    len = write_significant(x, p, out + n);
    float back = 0.0f;
    if (text_to_float(out, n + len, back) && same_bits(back, f)) break;
  }
  out[n + len] = '\0';
  return n + len;
}

// An integer field's value (already an exact integer) or a float's, as the text form writes it.
void write_value(TextWriter& w, FieldKind kind, float v) {
  if (kind == FieldKind::kF32) {
    char text[kFieldTextCapacity];
    (void)write_float(v, text);
    w.str(text);
  } else {
    w.i64(static_cast<std::int32_t>(v));
  }
}

bool matches(const char* t, std::size_t n, const char* word) { return std::strlen(word) == n && std::strncmp(t, word, n) == 0; }

// The word text means for an integer or flag field; kOutOfRange for an integer no word holds.
Reading integer_word(const FieldRow& r, const char* t, std::size_t n, std::uint32_t& word) {
  if (r.kind == FieldKind::kBool && (matches(t, n, "true") || matches(t, n, "false"))) {
    word = matches(t, n, "true") ? 1u : 0u;
    return Reading::kOk;
  }
  Decimal d;
  if (!read_decimal(t, n, d) || !d.integer) return Reading::kBadText;
  if (d.exponent != 0 || d.mantissa > 0xFFFFFFFFull) return Reading::kOutOfRange;
  const auto m = static_cast<std::int64_t>(d.mantissa);
  const std::int64_t v = d.negative ? -m : m;
  if (r.kind == FieldKind::kI32 ? (v < -2147483648LL || v > 2147483647LL) : v < 0) return Reading::kOutOfRange;
  word = static_cast<std::uint32_t>(v);
  return Reading::kOk;
}

}  // namespace

std::size_t format_range(const FieldRow& row, char* out, std::size_t cap) {
  TextWriter w(out, cap);
  if (row.kind == FieldKind::kBool) {
    w.str("0 or 1");
  } else if (row.choices != nullptr) {
    w.str("one of ");
    for (std::size_t k = 0; k < row.choice_count; ++k) {
      if (k > 0) w.str(", ");
      w.u64(row.choices[k]);
    }
  } else {
    write_value(w, row.kind, row.min);
    w.str(" .. ");
    write_value(w, row.kind, row.max);
  }
  return w.length();
}

std::size_t describe(const FieldError& e, char* out, std::size_t cap, const char* unknown_name) {
  TextWriter w(out, cap);
  switch (e.problem) {
    case FieldProblem::kNone: w.str("ok"); break;
    case FieldProblem::kUnknownName:
      w.str("no field named ").str(unknown_name != nullptr ? unknown_name : "?");
      break;
    case FieldProblem::kOutOfRange:
    case FieldProblem::kNotAChoice:
    case FieldProblem::kBadText: {
      const FieldRow& r = field(e.field);
      char range[64];
      (void)format_range(r, range, sizeof range);
      w.str(r.name).str(" must be ").str(range);
      if (r.kind != FieldKind::kBool) w.ch(' ').str(r.unit);
      break;
    }
    case FieldProblem::kMustBeZero: w.str(field(e.field).name).str(" must be 0 past calibration.channels"); break;
    case FieldProblem::kCalibrationRank:
      w.str("calibration.matrix: rank below 6 (a wrench direction cannot be measured)");
      break;
  }
  return w.length();
}

FieldError parse_field(BoardConfig& c, const char* name, std::size_t name_len, const char* text, std::size_t text_len) {
  const std::size_t index = find_field(name, name_len);
  if (index == kNoField) {
    FieldError e;
    e.problem = FieldProblem::kUnknownName;
    return e;
  }
  const FieldRow& r = field(index);
  if (text == nullptr) return field_error(index, FieldProblem::kBadText);
  std::uint32_t word = 0;
  Reading reading = Reading::kOk;
  if (r.kind == FieldKind::kF32) {
    Decimal d;
    float v = 0.0f;
    reading = read_decimal(text, text_len, d) ? decimal_to_float(d, v) : Reading::kBadText;
    std::memcpy(&word, &v, sizeof word);
  } else {
    reading = integer_word(r, text, text_len, word);
  }
  if (reading == Reading::kBadText) return field_error(index, FieldProblem::kBadText);
  if (reading == Reading::kOutOfRange) return field_error(index, FieldProblem::kOutOfRange);
  return set_field_word(c, index, word);
}

std::size_t format_field(const BoardConfig& c, std::size_t index, char* out, std::size_t cap) {
  if (out == nullptr || cap < kFieldTextCapacity) return 0;
  const FieldRow& r = field(index);
  const std::uint32_t word = field_word(c, index);
  if (r.kind == FieldKind::kF32) {
    float v;
    std::memcpy(&v, &word, sizeof v);
    return write_float(v, out);
  }
  TextWriter w(out, cap);
  if (r.kind == FieldKind::kI32) {
    w.i64(static_cast<std::int32_t>(word));
  } else {
    w.u64(word);
  }
  return w.length();
}

}  // namespace ftskill::config
