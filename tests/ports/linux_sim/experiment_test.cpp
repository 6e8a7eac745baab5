// The host composition root (sim/experiment.hpp) across insertions: what one insertion leaves
// behind (a fault, a stopped board) must not keep the next one from starting.
#include "sim/experiment.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::sim;

// MuJoCo and the standard library allocate behind CppUTest's new/delete accounting.
TEST_GROUP(Experiment) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

// An overload (the force-limit stop of a collision) latches the board's fault; the harness clears
// it (ROBOT_COMMAND reposition-done) before the next insertion, which then starts and completes.
TEST(Experiment, InsertionAfterAnOverloadStartsAndCompletes) {
  ExperimentSettings s;
  s.insertion_timeout_s = 30.0;
  Experiment ex(s, nullptr);
  const InsertionOutcome hit = ex.collide({10.0, 0.0, 0.0}, 2.0);
  STRCMP_EQUAL("overload", hit.stop.c_str());
  const InsertionOutcome next = ex.insert({0.7, 0.8, 0.8});
  STRCMP_EQUAL("insertion complete", next.stop.c_str());
  CHECK_TRUE(next.success);
  const InsertionOutcome again = ex.collide({10.0, 0.0, 0.0}, 2.0);
  STRCMP_EQUAL("overload", again.stop.c_str());
  const InsertionOutcome last = ex.insert({-0.8, 1.1, -0.8});
  CHECK_TRUE(last.success);
}
