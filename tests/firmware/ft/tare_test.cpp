// firmware/ft tare: averaged bias, refusals while moving or in contact, abandoned when not still,
// drift warning and re-tare.
#include "ft/tare.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;

namespace {
Vec6 w6(float fx, float fz, float mz = 0.0f) {
  Vec6 w;
  w << fx, 0, fz, 0, 0, mz;
  return w;
}
TareConfig small_windows() {
  TareConfig c;
  c.window_samples = 10;
  c.at_startup = false;
  c.drift_window_samples = 20;
  c.drift_force_n = 0.3f;
  return c;
}
}  // namespace

TEST_GROUP(Tare) {
  Tare tare;
  void setup() override { CHECK_TRUE(ok(tare.configure(small_windows()))); }
};

TEST(Tare, BiasIsTheMeanOfTheWindow) {
  CHECK_TRUE(ok(tare.request(false, false)));
  CHECK_TRUE(tare.state() == TareState::kCollecting);
  for (int k = 0; k < 9; ++k) CHECK_TRUE(tare.update(w6(1.0f + 0.02f * (k % 2), -5.0f), false, false) == TareEvent::kNone);
  CHECK_TRUE(tare.update(w6(1.02f, -5.0f), false, false) == TareEvent::kTared);
  DOUBLES_EQUAL(1.01, tare.bias()(0), 1e-5);
  DOUBLES_EQUAL(-5.0, tare.bias()(2), 1e-5);
  const Vec6 z = tare.apply(w6(1.01f, -5.0f));
  DOUBLES_EQUAL(0.0, z(0), 1e-5);
}

TEST(Tare, RefusedWhileMovingOrInContactAndSaysWhy) {
  CHECK_TRUE(tare.request(true, false) == Status::kRefused);
  CHECK_TRUE(tare.refusal() == TareRefusal::kMoving);
  CHECK_TRUE(tare.request(false, true) == Status::kRefused);
  CHECK_TRUE(tare.refusal() == TareRefusal::kInContact);
  CHECK_TRUE(tare.state() == TareState::kUntared);
}

TEST(Tare, RefusedWhenTheWrenchShowsContact) {
  CHECK_TRUE(ok(tare.request(false, false)));
  for (int k = 0; k < 10; ++k) (void)tare.update(w6(0, 0), false, false);
  CHECK_TRUE(tare.has_bias());
  // 5 N over the bias is contact even if the robot does not say so: the next tare is refused and
  // the bias kept.
  CHECK_TRUE(tare.shows_contact(w6(5.0f, 0)));
  CHECK_TRUE(ok(tare.request(false, false)));
  CHECK_TRUE(tare.update(w6(5.0f, 0), false, false) == TareEvent::kAbandoned);
  CHECK_TRUE(tare.refusal() == TareRefusal::kInContact);
  DOUBLES_EQUAL(0.0, tare.bias()(0), 1e-7);
}

TEST(Tare, AbandonedWhenMotionStartsOrTheSignalIsNotStill) {
  CHECK_TRUE(ok(tare.request(false, false)));
  (void)tare.update(w6(0, 0), false, false);
  CHECK_TRUE(tare.update(w6(0, 0), true, false) == TareEvent::kAbandoned);
  CHECK_TRUE(tare.refusal() == TareRefusal::kMoving);
  CHECK_FALSE(tare.has_bias());
  CHECK_TRUE(ok(tare.request(false, false)));
  TareEvent last = TareEvent::kNone;
  for (int k = 0; k < 10; ++k) last = tare.update(w6(k % 2 == 0 ? -0.8f : 0.8f, 0), false, false);  // 1.6 N spread > 1 N
  CHECK_TRUE(last == TareEvent::kAbandoned);
  CHECK_TRUE(tare.refusal() == TareRefusal::kNotStill);
  CHECK_FALSE(tare.has_bias());
}

TEST(Tare, StartupTareBeginsOnTheFirstSample) {
  TareConfig c = small_windows();
  c.at_startup = true;
  CHECK_TRUE(ok(tare.configure(c)));
  TareEvent last = TareEvent::kNone;
  for (int k = 0; k < 10; ++k) last = tare.update(w6(2.0f, 0), false, false);
  CHECK_TRUE(last == TareEvent::kTared);
  DOUBLES_EQUAL(2.0, tare.bias()(0), 1e-6);
}

TEST(Tare, DriftPastTheThresholdWarns) {
  CHECK_TRUE(ok(tare.request(false, false)));
  for (int k = 0; k < 10; ++k) (void)tare.update(w6(0, 0), false, false);
  // 0.2 N of drift: under the threshold, no warning.
  for (int k = 0; k < 20; ++k) CHECK_TRUE(tare.update(w6(0.2f, 0), false, false) == TareEvent::kNone);
  CHECK_FALSE(tare.drift_warning());
  TareEvent last = TareEvent::kNone;
  for (int k = 0; k < 20; ++k) last = tare.update(w6(0.5f, 0), false, false);
  CHECK_TRUE(last == TareEvent::kDriftWarning);
  CHECK_TRUE(tare.drift_warning());
  DOUBLES_EQUAL(0.5, tare.last_drift()(0), 1e-5);
  DOUBLES_EQUAL(0.0, tare.bias()(0), 1e-7);  // warn only
}

TEST(Tare, DriftIsNotWatchedInContactOrMotion) {
  CHECK_TRUE(ok(tare.request(false, false)));
  for (int k = 0; k < 10; ++k) (void)tare.update(w6(0, 0), false, false);
  for (int k = 0; k < 100; ++k) CHECK_TRUE(tare.update(w6(0.5f, 0), k % 19 == 0, false) == TareEvent::kNone);
  CHECK_FALSE(tare.drift_warning());
}

TEST(Tare, RetareActionMovesTheBias) {
  TareConfig c = small_windows();
  c.drift_action = DriftAction::kRetare;
  CHECK_TRUE(ok(tare.configure(c)));
  CHECK_TRUE(ok(tare.request(false, false)));
  for (int k = 0; k < 10; ++k) (void)tare.update(w6(0, 0), false, false);
  TareEvent last = TareEvent::kNone;
  for (int k = 0; k < 20; ++k) last = tare.update(w6(0.6f, 0), false, false);
  CHECK_TRUE(last == TareEvent::kRetared);
  DOUBLES_EQUAL(0.6, tare.bias()(0), 1e-5);
}

TEST(Tare, RefusesBadConfiguration) {
  TareConfig c;
  c.window_samples = 0;
  CHECK_TRUE(tare.configure(c) == Status::kInvalidArgument);
  TareConfig d;
  d.contact_force_n = -1.0f;
  CHECK_TRUE(tare.configure(d) == Status::kInvalidArgument);
}
