// firmware/core/contract.hpp — contract checks that route to the port's one safe-state handler.
//
// A contract violation is a bug (an index past a compile-time capacity, a null reference, an
// impossible state), not a condition to recover from: recoverable conditions return a Status.
// FTSKILL_EXPECT(cond) calls ftskill::contract_violation(file, line) when cond is false. Each
// port defines that function once: the board records the site in no-init RAM, drives its outputs
// safe (a stop frame, then silence) and resets; the host program prints the site and aborts; the
// tests fail the running test.
#pragma once

namespace ftskill {

// Defined by the port (or the test harness). Never returns.
[[noreturn]] void contract_violation(const char* file, int line);

}  // namespace ftskill

#define FTSKILL_EXPECT(cond)                                \
  do {                                                      \
    if (!(cond)) ::ftskill::contract_violation(__FILE__, __LINE__); \
  } while (false)
