#include "app/application.hpp"

#include "core/text_writer.hpp"

namespace ftskill {

namespace {

constexpr bool valid_specs() {
  for (const TaskSpec& s : Application::kTaskSpecs) {
    if (s.name == nullptr || s.period_us == 0 || s.budget_us == 0 || s.budget_us > s.period_us) return false;
  }
  // The safety supervisor must be the one most urgent task.
  for (std::size_t i = 1; i < Application::kTaskCount; ++i) {
    if (Application::kTaskSpecs[i].priority <= Application::kTaskSpecs[0].priority) return false;
  }
  return true;
}
static_assert(valid_specs(), "Application::kTaskSpecs: bad period, budget or priority");

constexpr TaskConfig bind(const TaskSpec& spec, void (*entry)(void*), void* self) {
  return TaskConfig{spec.name, spec.period_us, spec.budget_us, spec.priority, entry, self};
}

}  // namespace

Application::Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, bool report_to_console)
    : clock_(clock),
      console_(console),
      report_to_console_(report_to_console),
      tasks_{bind(kTaskSpecs[0], &Application::safety_entry, this),
             bind(kTaskSpecs[1], &Application::heartbeat_entry, this),
             bind(kTaskSpecs[2], &Application::report_entry, this)},
      scheduler_(clock, tasks_, watchdog) {}

void Application::safety_entry(void* self) { ++static_cast<Application*>(self)->safety_checks_; }

void Application::heartbeat_entry(void* self) { ++static_cast<Application*>(self)->heartbeats_; }

void Application::report_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  if (app->report_to_console_) app->write_report();
}

void Application::write_line(const char* text, std::size_t len) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text);
  std::size_t sent = 0;
  // Bounded: a console that accepts nothing for 64 attempts loses the rest of the line.
  for (int attempts = 0; sent < len && attempts < 64; ++attempts) {
    sent += console_.write(bytes + sent, len - sent);
  }
}

void Application::write_report() {
  char buffer[160];
  TextWriter w(buffer, sizeof buffer);
  w.str("uptime_ms=").u64(clock_.now_us() / 1000).str(" passes=").u64(scheduler_.counters().passes)
      .str(" idle=").u64(scheduler_.counters().idle_passes).ch('\n');
  write_line(w.c_str(), w.length());
  for (std::size_t i = 0; i < scheduler_.task_count(); ++i) {
    const TaskConfig& c = scheduler_.config(i);
    const TaskStatus& s = scheduler_.status(i);
    w.clear();
    w.str("task ").str(c.name).str(" runs=").u64(s.runs).str(" overruns=").u64(s.overruns)
        .str(" skipped=").u64(s.skipped).str(" worst_us=").u64(s.worst_run_us)
        .str(" budget_us=").u64(c.budget_us).str(" period_us=").u64(c.period_us).ch('\n');
    write_line(w.c_str(), w.length());
  }
}

}  // namespace ftskill
