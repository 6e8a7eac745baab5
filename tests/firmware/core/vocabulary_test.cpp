// The core's shared vocabulary: the normalised wrench, the fault causes' names, console tokens.
#include <cstring>

#include "core/fault.hpp"
#include "core/normalised_wrench.hpp"
#include "core/text_writer.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(NormalisedWrench){};

TEST(NormalisedWrench, TheDefaultIsTheZeroWrenchEvenWhenValueInitialised) {
  const NormalisedWrench a;
  const NormalisedWrench b{};
  for (Unorm u : a) LONGS_EQUAL(kUnormHalf, u);
  CHECK_TRUE(a == b);
  LONGS_EQUAL(6, NormalisedWrench::size());
}

TEST(NormalisedWrench, IndexesTheAxesInOrderAndComparesEveryOne) {
  NormalisedWrench w{1, 2, 3, 4, 5, 6};
  LONGS_EQUAL(1, w[0]);
  LONGS_EQUAL(6, w[5]);
  LONGS_EQUAL(3, w.v[2]);
  NormalisedWrench x = w;
  CHECK_TRUE(x == w);
  x[5] = 7;
  CHECK_TRUE(x != w);
}

TEST_GROUP(Fault){};

TEST(Fault, EveryCauseHasItsOwnNameAndNothingOutsideHasOne) {
  for (std::uint8_t a = 0; a < kFaultCount; ++a) {
    CHECK_TRUE(std::strlen(to_string(static_cast<Fault>(a))) > 0);
    CHECK_TRUE(std::strcmp("unknown", to_string(static_cast<Fault>(a))) != 0);
    for (std::uint8_t b = static_cast<std::uint8_t>(a + 1); b < kFaultCount; ++b) {
      CHECK_TRUE(std::strcmp(to_string(static_cast<Fault>(a)), to_string(static_cast<Fault>(b))) != 0);
    }
  }
  STRCMP_EQUAL("force-limit", to_string(Fault::kForceLimit));
  STRCMP_EQUAL("contract", to_string(Fault::kContract));
  STRCMP_EQUAL("unknown", to_string(static_cast<Fault>(kFaultCount)));
}

TEST_GROUP(Token){};

TEST(Token, ANameBecomesOneConsoleToken) {
  char buffer[32];
  TextWriter w(buffer, sizeof buffer);
  w.str("zone=").token("error recovery").str(" x");
  STRCMP_EQUAL("zone=error-recovery x", buffer);
}
