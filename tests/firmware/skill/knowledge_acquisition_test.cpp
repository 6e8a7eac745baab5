// firmware/skill/knowledge_acquisition: the ACQ-PKB routine's commands, primitive by primitive.
#include "skill/knowledge_acquisition.hpp"

#include <vector>

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

using Kind = AcquisitionCommand::Kind;

int as_int(MotionPrimitive m) { return static_cast<int>(m); }
int as_int(Kind k) { return static_cast<int>(k); }
int as_int(MotionPurpose p) { return static_cast<int>(p); }

}  // namespace

TEST_GROUP(KnowledgeAcquisition) {
  KnowledgeAcquisition a;
  KnowledgeAcquisitionSettings s;
  void setup() override { CHECK_TRUE(ok(a.start(s, 1000))); }
};

TEST(KnowledgeAcquisition, XPlusIsOffsetDescendRecordRetreatReturn) {
  const AcquisitionCommand offset = a.begin();
  CHECK_EQUAL(as_int(Kind::kMotion), as_int(offset.kind));
  CHECK_EQUAL(as_int(MotionPrimitive::kXMinus), as_int(offset.primitive));
  CHECK_EQUAL(s.offset_um, offset.amount);
  CHECK_EQUAL(as_int(MotionPurpose::kAcquisitionOffset), as_int(offset.purpose));
  for (int i = 0; i < 2; ++i) {  // light contact: down again
    const AcquisitionDecision d = a.on_measurement(s.record_merit_milli - 1, false);
    CHECK_FALSE(d.record);
    CHECK_EQUAL(as_int(MotionPrimitive::kZMinus), as_int(d.next.primitive));
    CHECK_EQUAL(s.descent_step_um, d.next.amount);
    CHECK_EQUAL(as_int(MotionPurpose::kAcquisitionDescent), as_int(d.next.purpose));
  }
  const AcquisitionDecision rec = a.on_measurement(s.record_merit_milli, false);
  CHECK_TRUE(rec.record);
  CHECK_EQUAL(as_int(MotionPrimitive::kXPlus), as_int(rec.recorded));
  CHECK_EQUAL(as_int(MotionPrimitive::kZPlus), as_int(rec.next.primitive));
  CHECK_EQUAL(2 * s.descent_step_um, rec.next.amount);  // by the distance descended
  CHECK_EQUAL(as_int(MotionPurpose::kAcquisitionRetreat), as_int(rec.next.purpose));
  const AcquisitionDecision back = a.on_measurement(0, false);
  CHECK_FALSE(back.returned);
  CHECK_EQUAL(as_int(MotionPrimitive::kXPlus), as_int(back.next.primitive));
  CHECK_EQUAL(as_int(MotionPurpose::kAcquisitionReturn), as_int(back.next.purpose));
  const AcquisitionDecision next = a.on_measurement(0, false);
  CHECK_TRUE(next.returned);
  CHECK_EQUAL(1, a.index());
  CHECK_EQUAL(as_int(MotionPrimitive::kXPlus), as_int(next.next.primitive));  // X-: offset to X+
}

TEST(KnowledgeAcquisition, TheGuardEndsTheDescent) {
  (void)a.begin();
  const AcquisitionDecision d = a.on_measurement(0, true);
  CHECK_TRUE(d.record);
  CHECK_EQUAL(as_int(MotionPurpose::kAcquisitionReturn), as_int(d.next.purpose));  // nothing descended
}

TEST(KnowledgeAcquisition, NoContactAfterTheDescentLimit) {
  s.max_descent_steps = 3;
  CHECK_TRUE(ok(a.start(s, 0)));
  (void)a.begin();
  for (int i = 0; i < 3; ++i) CHECK_EQUAL(as_int(Kind::kMotion), as_int(a.on_measurement(0, false).next.kind));
  CHECK_EQUAL(as_int(Kind::kNoContact), as_int(a.on_measurement(0, false).next.kind));
}

TEST(KnowledgeAcquisition, AllTwelveInTheSeedsOrderThenFinished) {
  std::vector<MotionPrimitive> recorded;
  int offsets = 0, returns = 0, retreats = 0, measures = 0;
  AcquisitionCommand c = a.begin();
  bool after_descent = false;
  for (int guard = 0; guard < 1000 && c.kind != Kind::kFinished; ++guard) {
    if (c.kind == Kind::kMeasure) ++measures;
    if (c.kind == Kind::kMotion) {
      offsets += c.purpose == MotionPurpose::kAcquisitionOffset ? 1 : 0;
      returns += c.purpose == MotionPurpose::kAcquisitionReturn ? 1 : 0;
      retreats += c.purpose == MotionPurpose::kAcquisitionRetreat ? 1 : 0;
    }
    // Contact one step after every descent.
    const AcquisitionDecision d = a.on_measurement(after_descent ? s.record_merit_milli : 0, false);
    after_descent = d.next.kind == Kind::kMotion && d.next.purpose == MotionPurpose::kAcquisitionDescent;
    if (d.record) recorded.push_back(d.recorded);
    c = d.next;
  }
  CHECK_EQUAL(as_int(Kind::kFinished), as_int(c.kind));
  CHECK_EQUAL(12u, recorded.size());
  for (int k = 0; k < kMotionPrimitiveCount; ++k) CHECK_EQUAL(k, as_int(recorded[static_cast<std::size_t>(k)]));
  CHECK_EQUAL(10, offsets);   // all but Z+ (straight down) and Z- (free space)
  CHECK_EQUAL(10, returns);
  CHECK_EQUAL(11, retreats);  // all but Z-
  CHECK_EQUAL(2, measures);   // Z+ and Z- start without a motion
  CHECK_EQUAL(12, a.index());
  CHECK_EQUAL(as_int(Kind::kFinished), as_int(a.begin().kind));
}

TEST(KnowledgeAcquisition, RotationsAreOffsetByTheAngle) {
  AcquisitionCommand c = a.begin();
  while (a.index() < 6) c = a.on_measurement(a.index() == 5 ? 0 : s.guard_merit_milli, true).next;
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(c.primitive));  // Rz+: offset to Rz-
  CHECK_EQUAL(s.offset_mdeg, c.amount);
}

TEST(KnowledgeAcquisition, IsBoundedInTime) {
  CHECK_FALSE(a.expired(1000 + s.timeout_us));
  CHECK_TRUE(a.expired(1000 + s.timeout_us + 1));
}

TEST(KnowledgeAcquisition, InvalidSettingsAreRefusedAndChangeNothing) {
  (void)a.begin();
  (void)a.on_measurement(s.record_merit_milli, false);
  (void)a.on_measurement(0, false);
  (void)a.on_measurement(0, false);
  CHECK_EQUAL(1, a.index());
  KnowledgeAcquisitionSettings bad = s;
  bad.guard_merit_milli = bad.record_merit_milli - 1;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(a.start(bad, 0)));
  bad = s;
  bad.offset_mdeg = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(a.start(bad, 0)));
  bad = s;
  bad.max_descent_steps = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(a.start(bad, 0)));
  CHECK_EQUAL(1, a.index());
  CHECK_EQUAL(s.guard_merit_milli, a.guard_merit_milli());
}
