// The frame check (docs/fuzzy.md, "The analytic check"): for each chamfered rule, the offset the rule corrects produces, in a
// quasi-static chamfer contact model, exactly the pattern that makes the rule win. It also shows
// why the moment reference must be the TCP: about a wrist sensor 100 mm up the signs of Mx/My flip.
#include <array>
#include <cmath>
#include <cstdio>

#include "chamfer_contact_model.hpp"
#include "fuzzy/fuzzy.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::fuzzy;

namespace {

constexpr double kForceFullScale = 40.0;   // N (seed 000 §3.2: 40 N force threshold)
constexpr double kMomentFullScale = 2.0;   // N m (seed: 20 N dm)
constexpr double kContactForce = 20.0;     // N, pushed down to this Fz
constexpr double kOffset = 0.0008;         // m (the seed's offsets are 0.5 to 1.1 mm)
constexpr double kAngle = 0.8 * M_PI / 180.0;

Unorm normalise(double v, double full_scale) { return unorm_from_float(static_cast<float>(0.5 + 0.5 * v / full_scale)); }

NormalisedWrench pattern_of(const contact::Wrench& w, bool sensor_frame) {
  const auto& m = sensor_frame ? w.moment_sensor : w.moment_tcp;
  return {normalise(w.force[0], kForceFullScale),  normalise(w.force[1], kForceFullScale),
          normalise(w.force[2], kForceFullScale),  normalise(m[0], kMomentFullScale),
          normalise(m[1], kMomentFullScale),       normalise(m[2], kMomentFullScale)};
}

// The offset of the peg from the hole that primitive m corrects: the opposite of its direction.
contact::Wrench contact_for(MotionPrimitive m, contact::Geometry g) {
  const MotionDirection d = motion_direction(m);
  if (m == MotionPrimitive::kZMinus) return contact::Wrench{};  // free space above the hole
  if (m == MotionPrimitive::kZPlus) g.bottom = true;             // pressing on a flat floor, centred
  return contact::settle(g, -d.axis[0] * kOffset, -d.axis[1] * kOffset, -d.axis[5] * kAngle, kContactForce);
}

void print(MotionPrimitive m, const NormalisedWrench& p, const Classification& k) {
  std::printf("\n  %-5s fx %.3f fy %.3f fz %.3f mx %.3f my %.3f mz %.3f -> %s %.3f", to_string(m),
              unorm_to_float(p[0]), unorm_to_float(p[1]), unorm_to_float(p[2]), unorm_to_float(p[3]),
              unorm_to_float(p[4]), unorm_to_float(p[5]), to_string(k.motion), unorm_to_float(k.activation));
}

}  // namespace

TEST_GROUP(ChamferContact) {
  Classifier classifier;
};

TEST(ChamferContact, EachChamferedRuleIsWhatTheContactProducesForTheOffsetItCorrects) {
  contact::Geometry g;
  for (int i = 0; i < kMotionPrimitiveCount; ++i) {
    const auto m = static_cast<MotionPrimitive>(i);
    const NormalisedWrench p = pattern_of(contact_for(m, g), false);
    const Classification k = classifier.classify(p, RuleSet::kChamfered);
    print(m, p, k);
    CHECK_TEXT(k.motion == m, to_string(m));
    CHECK(k.activation > k.runner_up);
  }
}

TEST(ChamferContact, LateralForcePointsToTheHoleAtTheChamfersFrictionRatio) {
  contact::Geometry g;
  const contact::Wrench w = contact::settle(g, 0, kOffset, 0, kContactForce);  // peg at +y
  // Force on the peg toward the hole centre (-y), Fy/Fz = -(1 - mu)/(1 + mu) (docs/experiments.md, "Physics validation (no firmware)").
  DOUBLES_EQUAL(-(1 - g.mu) / (1 + g.mu), w.force[1] / w.force[2], 1e-6);
  DOUBLES_EQUAL(0.0, w.force[0], 1e-9);
}

TEST(ChamferContact, MzOpposesTheRotationOffset) {
  contact::Geometry g;
  CHECK(contact::settle(g, 0, 0, kAngle, kContactForce).moment_tcp[2] < 0);
  CHECK(contact::settle(g, 0, 0, -kAngle, kContactForce).moment_tcp[2] > 0);
}

TEST(ChamferContact, FirstContactOnAChamferIsDecidedChamfered) {
  contact::Geometry g;
  for (MotionPrimitive m : {MotionPrimitive::kXPlus, MotionPrimitive::kYMinus, MotionPrimitive::kXMinusYPlus}) {
    const ChamferDecision d = decide_chamfer(pattern_of(contact_for(m, g), false));
    CHECK_TEXT(d.rules == RuleSet::kChamfered, to_string(m));
    CHECK(d.conclusive);
  }
}

TEST(ChamferContact, ChamferlessContactIsDecidedChamferlessAndItsRulesNameTheCorrection) {
  contact::Geometry g;
  g.chamfer = 0;
  for (MotionPrimitive m : {MotionPrimitive::kXPlus, MotionPrimitive::kXMinus, MotionPrimitive::kYPlus,
                            MotionPrimitive::kYMinus, MotionPrimitive::kXPlusYPlus, MotionPrimitive::kXPlusYMinus,
                            MotionPrimitive::kXMinusYPlus, MotionPrimitive::kXMinusYMinus}) {
    const contact::Wrench w = contact_for(m, g);
    DOUBLES_EQUAL(0.0, w.force[0], 1e-9);  // lands flat: no lateral force, only moments
    const NormalisedWrench p = pattern_of(w, false);
    const ChamferDecision d = decide_chamfer(p);
    CHECK_TEXT(d.rules == RuleSet::kChamferless && d.conclusive, to_string(m));
    const Classification k = classifier.classify(p, RuleSet::kChamferless);
    print(m, p, k);
    CHECK_TEXT(k.motion == m, to_string(m));
  }
}

TEST(ChamferContact, MomentsAboutAWristSensorWouldNotMatchTheSeedsRules) {
  // Without moving the moment reference to the TCP, r x F of the chamfer force about a point
  // 100 mm up dominates and flips Mx/My: the lateral rules no longer name the correction.
  contact::Geometry g;
  for (MotionPrimitive m : {MotionPrimitive::kXPlus, MotionPrimitive::kXMinus, MotionPrimitive::kYPlus,
                            MotionPrimitive::kYMinus, MotionPrimitive::kXPlusYPlus, MotionPrimitive::kXMinusYMinus}) {
    const Classification k = classifier.classify(pattern_of(contact_for(m, g), true), RuleSet::kChamfered);
    CHECK_TEXT(k.motion != m, to_string(m));
  }
}
