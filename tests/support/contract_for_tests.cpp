// The tests' contract handler: a contract violation fails the running test with its site, so a
// suite can also expect one (see tests/support/contract_expect.hpp).
#include "support/contract_expect.hpp"

#include <cstdio>
#include <cstdlib>

#include "CppUTest/TestHarness.h"
#include "core/contract.hpp"

namespace ftskill::test {
namespace {
bool g_expecting = false;
int g_violations = 0;
}  // namespace

void expect_contract_violation() { g_expecting = true; }
int contract_violations() { return g_violations; }
void reset_contract_violations() { g_violations = 0; g_expecting = false; }
bool expecting_contract_violation() { return g_expecting; }

}  // namespace ftskill::test

namespace ftskill {

[[noreturn]] void contract_violation(const char* file, int line) {
  ++test::g_violations;
  char text[256];
  std::snprintf(text, sizeof text, "contract violation at %s:%d", file, line);
  if (test::g_expecting) {
    test::g_expecting = false;
    // Leave the test through CppUTest's exit path (longjmp), as the board would leave through reset.
    UtestShell::getCurrent()->exitTest();
  }
  UtestShell::getCurrent()->fail(text, file, static_cast<size_t>(line));
  std::abort();  // not reached: fail() leaves the test
}

}  // namespace ftskill
