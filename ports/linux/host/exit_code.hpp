// ports/linux/host/exit_code.hpp — exit codes of every ftskill subcommand, and the way a
// subcommand reports a failure: throw CommandError with a message naming the bad input.
#pragma once

#include <stdexcept>
#include <string>

namespace ftskill::host {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    // the job ran and its result is a failure (a test below goal, an insertion failed)
  kExitUsage = 2,      // bad command line (CLI11 uses 105-ish codes for parse errors; see main.cpp)
  kExitBadInput = 3,   // a file or value could not be read or is malformed
  kExitIoError = 4,    // the OS refused (file not writable, device missing)
};

class CommandError : public std::runtime_error {
 public:
  CommandError(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// Runs a subcommand body; prints "ftskill NAME: message" on stderr and turns a CommandError into
// its exit code. Exits the process with the code (CLI11 callbacks cannot return one).
template <typename F>
void run_command(const char* name, F&& body) {
  int code = kExitOk;
  try {
    code = body();
  } catch (const CommandError& e) {
    std::fprintf(stderr, "ftskill %s: %s\n", name, e.what());
    code = e.code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftskill %s: %s\n", name, e.what());
    code = kExitFailure;
  }
  std::fflush(stdout);
  std::exit(code);
}

}  // namespace ftskill::host
