// The host program's contract handler: print the site and abort (a core dump for gdb).
#include <cstdio>
#include <cstdlib>

#include "core/contract.hpp"

namespace ftskill {

[[noreturn]] void contract_violation(const char* file, int line) {
  std::fprintf(stderr, "ftskill: contract violation at %s:%d\n", file, line);
  std::abort();
}

}  // namespace ftskill
