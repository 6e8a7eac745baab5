// Shared by every fuzz target: a contract violation is a finding, so it aborts (libFuzzer then
// saves the input as a crash file).
#include <cstdio>
#include <cstdlib>

namespace ftskill {
[[noreturn]] void contract_violation(const char* file, int line) {
  std::fprintf(stderr, "contract violation at %s:%d\n", file, line);
  std::abort();
}
}  // namespace ftskill
