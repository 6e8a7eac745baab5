// tests/build/stack_fixture.cpp — a minimal "image" with the shape cmake/stack_report.py walks (the
// eight task entries, board_main, the scheduler, the safe-state path), compiled four ways by
// tests/build/stack_analysis_test.cmake to prove the analysis bites:
//   STACK_CASE_OK         small frames: analysed, fits
//   STACK_CASE_DEEP       a 12 KiB frame under the control task: over the 8 KiB stack, exit 1
//   STACK_CASE_RECURSION  the safety task recurses: no bound, exit 2
//   STACK_CASE_VLA        a variable-length array (dynamic frame): no bound, exit 2
#include <cstdint>

namespace ftskill {

struct SchedulerCore {
  bool run_once();
};

struct Application {
  static void safety_entry(void* self);
  static void ft_entry(void* self);
  static void control_entry(void* self);
  static void telemetry_entry(void* self);
  static void status_entry(void* self);
  static void heartbeat_entry(void* self);
  static void persist_entry(void* self);
  static void report_entry(void* self);
};

namespace board {
[[noreturn]] void enter_safe_state();
}

}  // namespace ftskill

using namespace ftskill;

volatile std::uint32_t g_sink;
void (*volatile g_tasks[8])(void*) = {&Application::safety_entry, &Application::ft_entry,
                                      &Application::control_entry, &Application::telemetry_entry,
                                      &Application::status_entry, &Application::heartbeat_entry,
                                      &Application::persist_entry, &Application::report_entry};

__attribute__((noinline)) void touch(volatile std::uint8_t* p, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; i += 64) p[i] = static_cast<std::uint8_t>(i);
}

#if defined(STACK_CASE_RECURSION)
__attribute__((noinline)) std::uint32_t walk(std::uint32_t n) {
  volatile std::uint8_t frame[32];
  touch(frame, sizeof frame);
  return n == 0 ? 0u : walk(n - 1) + frame[0];
}
#endif

void Application::safety_entry(void*) {
#if defined(STACK_CASE_RECURSION)
  g_sink = walk(g_sink);
#else
  volatile std::uint8_t frame[64];
  touch(frame, sizeof frame);
#endif
}
void Application::ft_entry(void*) { g_sink = g_sink + 1; }
void Application::control_entry(void*) {
#if defined(STACK_CASE_DEEP)
  volatile std::uint8_t frame[12288];
#elif defined(STACK_CASE_VLA)
  volatile std::uint8_t frame[g_sink % 512 + 1];
#else
  volatile std::uint8_t frame[256];
#endif
  touch(frame, sizeof frame);
}
void Application::telemetry_entry(void*) { g_sink = g_sink + 2; }
void Application::status_entry(void*) { g_sink = g_sink + 3; }
void Application::heartbeat_entry(void*) { g_sink = g_sink + 4; }
void Application::persist_entry(void*) { g_sink = g_sink + 5; }
void Application::report_entry(void*) { g_sink = g_sink + 6; }

bool SchedulerCore::run_once() {
  g_tasks[g_sink % 8](nullptr);
  return true;
}

[[noreturn]] void board::enter_safe_state() {
  for (;;) g_sink = 0;
}

extern "C" void hard_fault_handler() { board::enter_safe_state(); }

int board_main() {
  SchedulerCore s;
  for (;;) {
    if (!s.run_once()) board::enter_safe_state();
  }
}

extern "C" [[noreturn]] void reset_handler() {
  (void)board_main();
  for (;;) {
  }
}
