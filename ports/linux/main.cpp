// ports/linux/main.cpp — the `ftskill` host program: composition root of the host port.
//
//   ftskill --help | --version
//   ftskill SUBCOMMAND --help
// Subcommands are contracts for users who script them (docs/conventions.md, "Host program contracts"): keep names, options and
// JSON fields stable, extend rather than rename. Each one lives in commands/NAME.cpp.
#include <cstdio>

#include <CLI/CLI.hpp>

#define FTSKILL_COMMAND(name) void register_##name(CLI::App& app);
#include "commands.inc"
#undef FTSKILL_COMMAND

int main(int argc, char** argv) {
  CLI::App app{"ftskill: force/torque sensor interface firmware, host port.\n"
               "Learns compliant peg-in-hole assembly and sends motion corrections over CAN.",
               "ftskill"};
  app.set_version_flag("--version", "ftskill " FTSKILL_VERSION);
  app.require_subcommand(1);
#define FTSKILL_COMMAND(name) register_##name(app);
#include "commands.inc"
#undef FTSKILL_COMMAND
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}
