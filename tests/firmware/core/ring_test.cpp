#include "core/ring.hpp"
#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(Ring){};

TEST(Ring, PopsInTheOrderPushed) {
  Ring<int, 3> r;
  CHECK(r.empty());
  CHECK(r.push(1));
  CHECK(r.push(2));
  int v = 0;
  CHECK(r.pop(v));
  LONGS_EQUAL(1, v);
  CHECK(r.pop(v));
  LONGS_EQUAL(2, v);
  CHECK(r.empty());
}

TEST(Ring, AFullRingRefusesAndKeepsWhatItHolds) {
  Ring<int, 2> r;
  CHECK(r.push(1));
  CHECK(r.push(2));
  CHECK(r.full());
  CHECK_FALSE(r.push(3));
  LONGS_EQUAL(2, r.size());
  LONGS_EQUAL(1, r.at(0));
  LONGS_EQUAL(2, r.at(1));
}

TEST(Ring, AnEmptyRingPopsNothingAndLeavesTheTargetAlone) {
  Ring<int, 2> r;
  int v = 42;
  CHECK_FALSE(r.pop(v));
  LONGS_EQUAL(42, v);
}

TEST(Ring, WrapsAroundItsStorage) {
  Ring<int, 3> r;
  int v = 0;
  for (int i = 0; i < 10; ++i) {
    CHECK(r.push(i));
    CHECK(r.push(i + 100));
    LONGS_EQUAL(i, r.front());
    CHECK(r.pop(v));
    LONGS_EQUAL(i, v);
    CHECK(r.pop(v));
    LONGS_EQUAL(i + 100, v);
  }
  CHECK(r.empty());
}

TEST(Ring, ClearEmptiesIt) {
  Ring<int, 2> r;
  CHECK(r.push(1));
  r.clear();
  CHECK(r.empty());
  CHECK(r.push(5));
  LONGS_EQUAL(5, r.front());
}

TEST(Ring, FrontOfAnEmptyRingIsAContractViolation) {
  Ring<int, 2> r;
  test::expect_contract_violation();
  (void)r.front();
}

TEST(Ring, AtPastTheEndIsAContractViolation) {
  Ring<int, 2> r;
  CHECK(r.push(1));
  test::expect_contract_violation();
  (void)r.at(1);
}

TEST(Ring, DiscardFrontDropsTheOldestOnly) {
  Ring<int, 3> r;
  CHECK_FALSE(r.discard_front());
  CHECK(r.push(1));
  CHECK(r.push(2));
  CHECK(r.discard_front());
  LONGS_EQUAL(1, r.size());
  LONGS_EQUAL(2, r.front());
}
