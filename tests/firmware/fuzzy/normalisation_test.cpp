// tests/firmware/fuzzy/normalisation_test.cpp — what the full scales do to the rules' answers:
// the radiused-square's acquisition records (wrenches at the TCP, measured in the simulated cell,
// `ftskill sim --peg radiused-square --kb acq --json`, back-computed from its unclipped patterns)
// are named by the chamfered rules only when Mx, My and Mz have their own full scales (docs/fuzzy.md
// section 1, docs/ft-pipeline.md "Limits and full scale").
#include "ft/normalise.hpp"
#include "fuzzy/fuzzy.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

struct Record {
  const char* name;
  float wrench[6];  // fx, fy, fz (N), mx, my, mz (N·m), tool frame at the peg tip
  MotionPrimitive motion;  // the primitive the exploration offset asks for
};

// The rounded corner adds 0.015-0.03 N·m of Mx, My to every contact of the radiused-square.
constexpr Record kRadiused[] = {
    {"Rz+ (rotation -2 deg)", {0.028f, 0.014f, 18.3f, 0.0150f, 0.0167f, 0.098f}, MotionPrimitive::kRzPlus},
    {"Rz- (rotation +2 deg)", {0.004f, 0.034f, 18.3f, -0.0157f, -0.0166f, -0.098f}, MotionPrimitive::kRzMinus},
    {"Z+ (floor)", {-0.006f, -0.004f, 18.0f, -0.0284f, 0.0326f, 0.0012f}, MotionPrimitive::kZPlus},
    {"X- (peg at +x)", {-3.0f, 0.012f, 18.0f, -0.0090f, -0.1405f, -0.0033f}, MotionPrimitive::kXMinus},
};

MotionPrimitive classify(const Record& r, float force_fs, float tilt_fs, float mz_fs) {
  ft::NormalisationConfig c;
  for (int i = 0; i < 3; ++i) c.full_scale[i] = force_fs;
  c.full_scale[3] = tilt_fs;
  c.full_scale[4] = tilt_fs;
  c.full_scale[5] = mz_fs;
  ft::Normaliser n;
  CHECK_TRUE(n.configure(c) == Status::kOk);
  ft::Vec6 w;
  for (int i = 0; i < 6; ++i) w(i) = r.wrench[i];
  NormalisedWrench p;
  n.normalise(w, p);
  return fuzzy::Classifier{}.classify(p, fuzzy::RuleSet::kChamfered).motion;
}

}  // namespace

TEST_GROUP(PerAxisFullScale){};

TEST(PerAxisFullScale, TheRulesNameEveryRadiusedRecordWithTiltMomentsAt04AndMzAt004) {
  for (const Record& r : kRadiused) {
    const MotionPrimitive m = classify(r, 2.0f, 0.4f, 0.04f);
    if (m != r.motion) FAIL(r.name);
  }
}

TEST(PerAxisFullScale, OneMomentFullScaleOf004MissesTheRotationsAndTheFloor) {
  // Mx, My of 0.015-0.03 N·m read "pos"/"neg" at 0.04 N·m: no chamfered rule wants that with
  // Mz or Fz alone, so the acquisition stored nothing for Rz+, Rz-, Z+ (docs/experiments.md).
  CHECK_TRUE(classify(kRadiused[0], 2.0f, 0.04f, 0.04f) != MotionPrimitive::kRzPlus);
  CHECK_TRUE(classify(kRadiused[1], 2.0f, 0.04f, 0.04f) != MotionPrimitive::kRzMinus);
  CHECK_TRUE(classify(kRadiused[2], 2.0f, 0.04f, 0.04f) != MotionPrimitive::kZPlus);
}

TEST(PerAxisFullScale, OneMomentFullScaleOf04LosesASmallTwist) {
  // The square's rotation jam at the hole entrance shows 0.014-0.05 N·m of Mz. Its low end, at
  // 0.4 N·m, is 0.4825: "med" 0.65 against "neg" 0.35 (limits 0.45 / 0.55), so Z+ wins over Rz-;
  // at 0.04 N·m it is 0.325, fully "neg".
  const Record jam{"rotation jam", {0.0f, 0.0f, 5.0f, 0.0f, 0.0f, -0.014f}, MotionPrimitive::kRzMinus};
  CHECK_TRUE(classify(jam, 2.0f, 0.4f, 0.4f) != MotionPrimitive::kRzMinus);
  CHECK_TRUE(classify(jam, 2.0f, 0.4f, 0.04f) == MotionPrimitive::kRzMinus);
}
