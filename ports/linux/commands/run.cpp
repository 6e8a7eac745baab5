// `ftskill run`: runs the firmware core (the same Application as the board image) in the host
// port, on a simulated clock (default: as fast as the CPU allows, deterministic) or in real time.
//
//   ftskill run [--clock sim|realtime] [--duration SECONDS] [--json FILE] [--quiet]
// Prints the board's console (task counters) and, with --json, writes
//   {"clock": "sim", "duration_s": 2.0, "tasks": [{"name", "runs", "overruns", "skipped",
//    "worst_us", "budget_us", "period_us"}], "passes": N, "idle_passes": N}
#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/application.hpp"
#include "host/exit_code.hpp"
#include "host/host_clock.hpp"
#include "host/stdio_console.hpp"

namespace {

struct RunOptions {
  std::string clock = "sim";
  double duration_s = 2.0;
  std::string json_path;
  bool quiet = false;
};

template <typename C>
void write_json(const RunOptions& o, const ftskill::Application& app) {
  nlohmann::json j;
  j["clock"] = o.clock;
  j["duration_s"] = o.duration_s;
  j["passes"] = app.scheduler().counters().passes;
  j["idle_passes"] = app.scheduler().counters().idle_passes;
  j["tasks"] = nlohmann::json::array();
  for (std::size_t i = 0; i < app.scheduler().task_count(); ++i) {
    const auto& c = app.scheduler().config(i);
    const auto& s = app.scheduler().status(i);
    j["tasks"].push_back({{"name", c.name}, {"runs", s.runs}, {"overruns", s.overruns}, {"skipped", s.skipped},
                          {"worst_us", s.worst_run_us}, {"budget_us", c.budget_us}, {"period_us", c.period_us}});
  }
  std::ofstream out(o.json_path);
  if (!out) throw ftskill::host::CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json_path);
  out << j.dump(2) << "\n";
}

int run(const RunOptions& o) {
  using namespace ftskill;
  host::StdioConsole console(stdout);
  const auto end_us = static_cast<std::uint64_t>(o.duration_s * 1e6);
  if (o.clock == "sim") {
    host::SimulatedClock clock;
    Application app(clock, console, nullptr, !o.quiet);
    while (clock.now_us() < end_us) {
      if (!app.step()) clock.advance_to_us(app.next_release_us());
    }
    app.write_report();
    if (!o.json_path.empty()) write_json<host::SimulatedClock>(o, app);
  } else {
    host::MonotonicClock clock;
    Application app(clock, console, nullptr, !o.quiet);
    while (clock.now_us() < end_us) {
      if (!app.step()) clock.sleep_until_us(app.next_release_us());
    }
    app.write_report();
    if (!o.json_path.empty()) write_json<host::MonotonicClock>(o, app);
  }
  return host::kExitOk;
}

}  // namespace

void register_run(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the firmware core on a simulated or real-time clock");
  cmd->add_option("--clock", opts->clock, "sim (deterministic, as fast as possible) or realtime")
      ->check(CLI::IsMember({"sim", "realtime"}))->capture_default_str();
  cmd->add_option("--duration", opts->duration_s, "seconds of firmware time to run")
      ->check(CLI::Range(0.001, 86400.0))->capture_default_str();
  cmd->add_option("--json", opts->json_path, "write the task counters as JSON to FILE");
  cmd->add_flag("--quiet", opts->quiet, "print only the final report");
  cmd->callback([opts]() { ftskill::host::run_command("run", [&] { return run(*opts); }); });
}
