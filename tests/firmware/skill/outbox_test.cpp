// firmware/skill/outbox: a bounded FIFO of Actions; overflow is a contract violation.
#include "skill/outbox.hpp"

#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

Action motion(std::int32_t amount) {
  Action a;
  a.kind = ActionKind::kMotion;
  a.amount = amount;
  return a;
}

}  // namespace

TEST_GROUP(Outbox){Outbox box; Action out;};

TEST(Outbox, EmptyTakesNothingAndLeavesTheOutputAlone) {
  out.amount = 77;
  CHECK_TRUE(box.empty());
  CHECK_FALSE(box.take(out));
  CHECK_EQUAL(77, out.amount);
}

TEST(Outbox, TakesInTheOrderPushedAcrossTheWrap) {
  for (std::uint16_t round = 0; round < 3; ++round) {
    for (std::uint16_t i = 0; i < 5; ++i) box.push(motion(round * 10 + i));
    CHECK_EQUAL(5u, box.size());
    for (std::uint16_t i = 0; i < 5; ++i) {
      CHECK_TRUE(box.take(out));
      CHECK_EQUAL(round * 10 + i, out.amount);
    }
    CHECK_TRUE(box.empty());
  }
}

TEST(Outbox, HoldsItsCapacity) {
  for (std::size_t i = 0; i < Outbox::kCapacity; ++i) box.push(motion(static_cast<std::int32_t>(i)));
  CHECK_EQUAL(Outbox::kCapacity, box.size());
  CHECK_TRUE(box.take(out));
  CHECK_EQUAL(0, out.amount);
}

TEST(Outbox, PushIntoAFullOutboxIsAContractViolation) {
  for (std::size_t i = 0; i < Outbox::kCapacity; ++i) box.push(motion(static_cast<std::int32_t>(i)));
  test::expect_contract_violation();
  box.push(motion(99));
  FAIL("a full outbox took another action");
}
