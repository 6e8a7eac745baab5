// firmware/quality/quality.cpp — the evaluator's arithmetic and the table's checks. What each
// function guarantees and costs is in quality.hpp.
#include "quality/quality.hpp"

#include <cmath>

#include "quality/quality_image.hpp"

namespace ftskill::quality {

bool parse_grade(const char* s, Grade& out) {
  if (s == nullptr) return false;
  for (int g = 0; g < kGradeCount; ++g) {
    const char* name = to_string(static_cast<Grade>(g));
    int k = 0;
    while (name[k] != '\0' && s[k] == name[k]) ++k;
    if (name[k] == '\0' && s[k] == '\0') {
      out = static_cast<Grade>(g);
      return true;
    }
  }
  return false;
}

const char* to_string(TableRefusal r) {
  switch (r) {
    case TableRefusal::kNone: return "ok";
    case TableRefusal::kTooShort: return "too short for a quality rules image header";
    case TableRefusal::kBadMagic: return "not a quality rules image (magic)";
    case TableRefusal::kVersion: return "unsupported layout version";
    case TableRefusal::kSize: return "size does not match";
    case TableRefusal::kCrc: return "CRC-32 does not check";
    case TableRefusal::kNotFinite: return "a number is not finite";
    case TableRefusal::kBreakpointOrder: return "breakpoints out of order";
    case TableRefusal::kInvalidField: return "a field is out of range";
  }
  return "?";
}

namespace {

TableRefusal check_terms(const InputTerms& in, int& bad_grade) {
  for (int g = 0; g < kGradeCount; ++g) {
    const Triangle& t = in.term[g];
    bad_grade = g;
    if (!std::isfinite(t.a) || !std::isfinite(t.b) || !std::isfinite(t.c)) return TableRefusal::kNotFinite;
    if (!(t.a <= t.b && t.b <= t.c && t.a < t.c)) return TableRefusal::kBreakpointOrder;
  }
  const bool rising = in.term[1].b > in.term[0].b;
  for (int g = 1; g < kGradeCount; ++g) {
    bad_grade = g;
    const float step = in.term[g].b - in.term[g - 1].b;
    if (rising ? !(step > 0.0f) : !(step < 0.0f)) return TableRefusal::kBreakpointOrder;
  }
  bad_grade = -1;
  return TableRefusal::kNone;
}

TableRefusal check_one(const FuzzySystem& s, RefusalSite& site) {
  for (int i = 0; i < 2; ++i) {
    site.input = i;
    const TableRefusal r = check_terms(s.input[i], site.grade);
    if (r != TableRefusal::kNone) return r;
  }
  site.input = -1;
  for (int g = 0; g < kGradeCount; ++g) {
    site.grade = g;
    if (!std::isfinite(s.output[g])) return TableRefusal::kNotFinite;
  }
  site.grade = -1;
  if (!std::isfinite(s.no_rule_output)) return TableRefusal::kNotFinite;
  for (int k = 0; k < kRulesPerSystem; ++k) {
    if (static_cast<std::uint8_t>(s.consequent[k]) >= kGradeCount) {
      site.grade = k;  // the rule's index, R(k + 1)
      return TableRefusal::kInvalidField;
    }
  }
  return TableRefusal::kNone;
}

// Eq. 17 with the sums of Eq. 16's firing strengths; see quality.hpp, DEFINED EDGES.
LayerOutput centroid(const FuzzySystem& s, const float mu1[kGradeCount], const float mu2[kGradeCount]) {
  float weighted = 0.0f;
  float total = 0.0f;
  for (int j = 0; j < kGradeCount; ++j) {
    const float m2 = mu2[j];
    if (!(m2 > 0.0f)) continue;
    for (int i = 0; i < kGradeCount; ++i) {
      const float m1 = mu1[i];
      if (!(m1 > 0.0f)) continue;
      const float w = m1 < m2 ? m1 : m2;
      weighted += w * s.output[static_cast<std::uint8_t>(s.consequent[rule_index(i, j)])];
      total += w;
    }
  }
  if (!(total > 0.0f)) return LayerOutput{s.no_rule_output, false};
  return LayerOutput{weighted / total, true};
}

}  // namespace

TableRefusal check_system(const FuzzySystem& s, RefusalSite* where) {
  RefusalSite site;
  if (where != nullptr) site.system = where->system;
  const TableRefusal r = check_one(s, site);
  if (where != nullptr) *where = r == TableRefusal::kNone ? RefusalSite{where->system, -1, -1} : site;
  return r;
}

TableRefusal check_table(const RuleTable& t, RefusalSite* where) {
  for (int k = 0; k < kSystemCount; ++k) {
    RefusalSite site;
    site.system = k;
    const TableRefusal r = check_system(t.system[k], &site);
    if (r != TableRefusal::kNone) {
      if (where != nullptr) *where = site;
      return r;
    }
  }
  if (where != nullptr) *where = RefusalSite{};
  return TableRefusal::kNone;
}

float membership(const Triangle& t, float x) {
  if (x < t.a || x > t.c) return 0.0f;
  if (!(x < t.b) && !(x > t.b)) return 1.0f;  // x == b, without -Wfloat-equal's complaint
  if (x < t.b) return (x - t.a) / (t.b - t.a);
  return (t.c - x) / (t.c - t.b);
}

void fuzzify(const InputTerms& terms, float x, float mu[kGradeCount]) {
  const float first = terms.term[0].b, last = terms.term[kGradeCount - 1].b;
  const float lo = first < last ? first : last, hi = first < last ? last : first;
  const float v = x < lo ? lo : (x > hi ? hi : x);
  for (int g = 0; g < kGradeCount; ++g) mu[g] = membership(terms.term[g], v);
}

void rule_strengths(const FuzzySystem& s, float x1, float x2, float w[kRulesPerSystem]) {
  float mu1[kGradeCount], mu2[kGradeCount];
  fuzzify(s.input[0], x1, mu1);
  fuzzify(s.input[1], x2, mu2);
  for (int i = 0; i < kGradeCount; ++i) {
    for (int j = 0; j < kGradeCount; ++j) w[rule_index(i, j)] = mu1[i] < mu2[j] ? mu1[i] : mu2[j];
  }
}

LayerOutput infer(const FuzzySystem& s, float x1, float x2) {
  float mu1[kGradeCount], mu2[kGradeCount];
  fuzzify(s.input[0], x1, mu1);
  fuzzify(s.input[1], x2, mu2);
  return centroid(s, mu1, mu2);
}

Evaluation evaluate(const RuleTable& t, const StepInputs& in) {
  if (!std::isfinite(in.fy) || !std::isfinite(in.fz) || !std::isfinite(in.z) || !std::isfinite(in.dz)) {
    return Evaluation{{t.system[kForces].no_rule_output, false},
                      {t.system[kProgress].no_rule_output, false},
                      {t.system[kScore].no_rule_output, false},
                      false};
  }
  Evaluation e{};
  e.a = infer(t.system[kForces], std::fabs(in.fy), std::fabs(in.fz));  // Eqs. 11, 12
  e.b = infer(t.system[kProgress], in.z, in.dz);
  e.score = infer(t.system[kScore], e.a.value, e.b.value);
  e.scored = true;
  return e;
}

TableRefusal QualityEvaluator::set_table(const RuleTable& t) {
  const TableRefusal r = check_table(t);
  if (r != TableRefusal::kNone) {
    ++refusals_;
    return r;
  }
  table_ = t;
  return r;
}

TableRefusal QualityEvaluator::load(const std::uint8_t* image, std::size_t len) {
  const TableRefusal r = decode_image(image, len, table_);  // writes table_ only when it takes the image
  if (r != TableRefusal::kNone) ++refusals_;
  return r;
}

}  // namespace ftskill::quality
