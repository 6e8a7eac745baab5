#include "proto/e2e.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::proto;

TEST_GROUP(E2e){};

TEST(E2e, CrcMatchesTheProfileOneVectors) {
  std::uint8_t data[8] = {};
  CHECK_EQUAL(0xCC, e2e_crc(0x123, data, 8));
  data[1] = 0x01;
  CHECK_EQUAL(0x91, e2e_crc(0x123, data, 8));
}

TEST(E2e, ProtectWritesCounterAndCrcThatTheCheckAccepts) {
  CanFrame f;
  f.id = 0x123;
  f.dlc = 8;
  e2e_protect(f, 1);
  CHECK_EQUAL(0x91, f.data[0]);
  CHECK_EQUAL(1, e2e_counter(f));
  CHECK_TRUE(e2e_crc_ok(f));
}

TEST(E2e, CheckRefusesAnyFlippedBitAndAnotherDataId) {
  CanFrame f;
  f.id = 0x101;
  f.dlc = 8;
  f.data[4] = 0x5A;
  e2e_protect(f, 7);
  for (int byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      CanFrame g = f;
      g.data[byte] = static_cast<std::uint8_t>(g.data[byte] ^ (1u << bit));
      CHECK_FALSE(e2e_crc_ok(g));
    }
  }
  CanFrame other = f;
  other.id = 0x102;
  CHECK_FALSE(e2e_crc_ok(other));
}

TEST(E2e, SenderCounterRunsZeroToFourteenAndWraps) {
  E2eCounter c;
  for (int i = 0; i < 15; ++i) CHECK_EQUAL(i, c.next());
  CHECK_EQUAL(0, c.next());
}

TEST(E2e, FirstFrameIsAcceptedThenInOrderFramesAcrossTheWrap) {
  E2eCounterCheck check;
  CHECK_TRUE(check.check(13) == CounterVerdict::kInitial);
  CHECK_TRUE(check.check(14) == CounterVerdict::kOk);
  CHECK_TRUE(check.check(0) == CounterVerdict::kOk);
  CHECK_TRUE(check.check(1) == CounterVerdict::kOk);
}

TEST(E2e, RejectsFrameWithRepeatedCounter) {
  E2eCounterCheck check;
  (void)check.check(4);
  CHECK_TRUE(check.check(4) == CounterVerdict::kRepeated);
  CHECK_TRUE(check.check(4) == CounterVerdict::kRepeated);
  CHECK_TRUE(check.check(4) == CounterVerdict::kRepeated);  // repeats never re-synchronise
  CHECK_TRUE(check.check(5) == CounterVerdict::kOk);
}

TEST(E2e, AcceptsLostFramesUpToMaxDelta) {
  E2eCounterCheck check(3);
  (void)check.check(0);
  CHECK_TRUE(check.check(3) == CounterVerdict::kOkSomeLost);
  CHECK_TRUE(check.check(7) == CounterVerdict::kWrongSequence);
}

TEST(E2e, RejectsFrameWithStaleCounter) {
  E2eCounterCheck check;
  (void)check.check(5);
  (void)check.check(6);
  CHECK_TRUE(check.check(5) == CounterVerdict::kWrongSequence);  // an old frame replayed
  CHECK_TRUE(check.check(7) == CounterVerdict::kOk);
}

TEST(E2e, RestartedSenderResynchronisesAfterTwoInOrderRefusals) {
  E2eCounterCheck check(3, 2);
  (void)check.check(9);
  CHECK_TRUE(check.check(0) == CounterVerdict::kWrongSequence);  // delta 6
  CHECK_TRUE(check.check(1) == CounterVerdict::kWrongSequence);
  CHECK_TRUE(check.check(2) == CounterVerdict::kResync);
  CHECK_TRUE(check.check(3) == CounterVerdict::kOk);
}

TEST(E2e, ResetAcceptsTheNextFrameAsInitial) {
  E2eCounterCheck check;
  (void)check.check(2);
  check.reset();
  CHECK_TRUE(check.check(2) == CounterVerdict::kInitial);
}
