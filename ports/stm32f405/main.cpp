// ports/stm32f405/main.cpp — composition root of the board image and its QEMU variant.
//
// The only place that knows every concrete type: it builds the static driver instances and hands
// them to the firmware core (ftskill::Application) by reference. The same Application runs on the
// host (ports/linux/commands/run.cpp, the simulation).
//
// Board (FTSKILL_QEMU=0):
//   CAN      bxCAN1 on PB8 (RX) / PB9 (TX), AF9, 500 kbit/s from APB1 = 42 MHz, automatic bus-off
//            recovery (drivers/bxcan); serviced from the safety task through CanBus::receive/send.
//   F/T      TI ADS131M06 on SPI1: PA5 SCK, PA6 MISO, PA7 MOSI (AF5), PA4 chip select (GPIO),
//            DRDY on PB0 (EXTI0, falling edge, active low); SPI mode 1 at 10.5 MHz (APB2 / 8);
//            OSR 4096 -> 1 kSPS at 8.192 MHz CLKIN (drivers/ads131m06).
//   storage  flash sectors 10 and 11 (drivers/stm32_flash) for the knowledge base and weights.
// QEMU variant (FTSKILL_QEMU=1, netduinoplus2): QEMU has no bxCAN, SPI ADC or flash controller, so
//   CAN      SLCAN on USART2 (PA2 TX / PA3 RX, 115200 8N1): connect it with a second -serial
//            (e.g. -serial pty) and drive it from the host (drivers/slcan SlcanAdapter);
//   F/T      a quiet front end: zero load, one sample a millisecond (gauge samples over a USART
//            are not implemented yet);
//   storage  none (kNotSupported): the GVN-PKB is loaded and pre-trained at every boot.
// FTSKILL_RUN_TICKS > 0 (the QEMU smoke image) bounds the run: after that many SysTick ticks it
// prints the task and module counters and the stack high-water mark on the console and exits
// through semihosting.
// Lockstep variant (FTSKILL_LOCKSTEP=1, QEMU only: ftskill-netduinoplus2-lockstep.elf): a host
//   drives the whole controller over USART2 (drivers/lockstep/lockstep.hpp is the protocol):
//   CAN      slcan::SlcanBus on the link's CAN port (the robot's frames arrive as SLCAN lines);
//   F/T      the link's front end (the host's raw gauge samples, stamped with the tick's time);
//   clock    the link's clock (the time of the last tick): SysTick schedules nothing;
//   storage  64 KiB of RAM with NOR semantics (lockstep::BoardRamFlash), blank at every boot;
//            the host may flash it (F/f records, e.g. a KB provisioning image) before K;
//   watchdog not started: the host may pause between ticks for as long as it likes (and QEMU
//            does not model the IWDG anyway).
//   The Application is built from the first event: a K line (its cell record) or, without one,
//   the first tick (CellParameters{}). X ends the run: report, stack high-water mark, X, exit 0.
//   The same composition runs on the host (ports/linux/sim/lockstep_host.cpp, InProcessBoard).
#include <cstdint>
#include <new>

#include "app/application.hpp"
#include "board.hpp"
#include "core/contract.hpp"
#include "core/text_writer.hpp"
#include "mmio.hpp"

#ifndef FTSKILL_LOCKSTEP
#define FTSKILL_LOCKSTEP 0
#endif
#if FTSKILL_LOCKSTEP && !FTSKILL_QEMU
#error "the lockstep image is a QEMU variant (FTSKILL_QEMU=1)"
#endif

#if FTSKILL_QEMU
#include "slcan/slcan.hpp"
#endif
#if FTSKILL_LOCKSTEP
#include "app/cell_config.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep/ram_flash.hpp"
#endif
#if !FTSKILL_QEMU
#include "ads131m06/ads131m06.hpp"
#include "bxcan/bxcan.hpp"
#include "stm32_flash/stm32_flash.hpp"
#endif

#ifndef FTSKILL_RUN_TICKS
#define FTSKILL_RUN_TICKS 0
#endif
#ifndef FTSKILL_BOARD_NAME
#define FTSKILL_BOARD_NAME "stm32f405"
#endif
#ifndef FTSKILL_VERSION
#define FTSKILL_VERSION "0.0.0"
#endif

namespace {

using namespace ftskill;

board::SysTickClock g_clock;
board::ConsoleUsart g_console;
board::Iwdg g_watchdog;

void print(const TextWriter& w) {
  (void)g_console.write(reinterpret_cast<const std::uint8_t*>(w.c_str()), w.length());
}

void print_banner() {
  char buffer[128];
  TextWriter w(buffer, sizeof buffer);
  w.str("ftskill ").str(FTSKILL_VERSION).str(" board=").str(FTSKILL_BOARD_NAME)
      .str(board::clock_ok() ? " sysclk=168MHz" : " sysclk=16MHz-HSI(HSE failed)").ch('\n');
  print(w);
  board::FaultRecord f{};
  if (board::last_fault(f)) {
    w.clear();
    w.str("last fault: kind=").str(board::fault_kind_name(f.kind)).str(" pc=0x").hex32(f.pc)
        .str(" lr=0x").hex32(f.lr).str(" cfsr=0x").hex32(f.cfsr).str(" count=").u64(f.count).ch('\n');
    print(w);
    board::clear_fault();
  }
}

using board::reg;
constexpr std::uint32_t kGpiobBase = 0x40020400u;
constexpr std::uint32_t kGpioOdr = 0x14;
constexpr std::uint32_t kGpioAfrl = 0x20;

#if FTSKILL_QEMU

// USART2 (PA2 TX, PA3 RX, AF7) at 115200 8N1, non-blocking both ways.
class Usart2 final : public SerialPort {
 public:
  static constexpr std::uint32_t kBase = 0x40004400u;
  void start() {
    reg(board::kRccAhb1enr) |= 1u << 0;   // GPIOA
    reg(board::kRccApb1enr) |= 1u << 17;  // USART2
    volatile std::uint32_t& moder = reg(board::kGpioaBase + board::kGpioModer);
    moder = (moder & ~(0xFu << 4)) | (0xAu << 4);  // PA2, PA3 alternate function
    volatile std::uint32_t& afrl = reg(board::kGpioaBase + kGpioAfrl);
    afrl = (afrl & ~(0xFFu << 8)) | (0x77u << 8);  // AF7
    reg(kBase + board::kUsartBrr) = (board::kApb1Hz + 115200u / 2) / 115200u;
    reg(kBase + board::kUsartCr1) = (1u << 13) | (1u << 3) | (1u << 2);  // UE, TE, RE
  }
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    std::size_t n = 0;
    while (n < len && (reg(kBase + board::kUsartSr) & (1u << 7)) != 0) reg(kBase + board::kUsartDr) = data[n++];  // TXE
    return n;
  }
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    std::size_t n = 0;
    while (n < max && (reg(kBase + board::kUsartSr) & (1u << 5)) != 0) {  // RXNE
      out[n++] = static_cast<std::uint8_t>(reg(kBase + board::kUsartDr) & 0xFFu);
    }
    return n;
  }
};

// Zero load, one sample a millisecond of the board clock.
class QuietFrontEnd final : public FtFrontEnd {
 public:
  explicit QuietFrontEnd(const Clock& clock) : clock_(clock) {}
  bool data_ready() const override { return clock_.now_us() >= next_us_; }
  Status read(RawGaugeSample& out) override {
    if (!data_ready()) return Status::kEmpty;
    out = RawGaugeSample{};
    out.timestamp_us = clock_.now_us();
    out.channels = 6;
    out.sequence = sequence_++;
    next_us_ = (clock_.now_us() / 1000u + 1u) * 1000u;
    return Status::kOk;
  }

 private:
  const Clock& clock_;
  std::uint64_t next_us_ = 0;
  std::uint32_t sequence_ = 0;
};

// No non-volatile memory under QEMU.
class NoStorage final : public Storage {
 public:
  std::size_t size() const override { return 0; }
  std::size_t block_size() const override { return 1; }
  std::size_t program_unit() const override { return 1; }
  Status read(std::size_t, std::uint8_t*, std::size_t) const override { return Status::kNotSupported; }
  Status erase(std::size_t) override { return Status::kNotSupported; }
  Status program(std::size_t, const std::uint8_t*, std::size_t) override { return Status::kNotSupported; }
};

Usart2 g_usart2;

#if FTSKILL_LOCKSTEP

lockstep::BoardRamFlash g_storage;
lockstep::LockstepLink g_link(g_usart2, &g_storage);  // F/f records flash it before K
slcan::SlcanBus g_can(g_link.can_port(), g_link.clock());

void start_peripherals() {
  g_usart2.start();
  (void)g_can.open(500000);  // "C", "S6", "O": the first lines the host reads
}

// Sleeps until a byte arrives on USART2 (its RXNE interrupt) or the next SysTick (1 ms), whichever
// comes first. The interrupt only wakes the core (USART2_IRQHandler disarms it; the loop reads
// the byte). No PRIMASK around the check (the textbook race-free form): under QEMU 7.2 that form
// measured 1.3-2x slower per tick here. A byte landing between the check and the WFI is therefore
// taken by the handler first, and that wait ends at the next SysTick instead: a lost wake-up
// costs at most 1 ms of link latency, never the session.
constexpr std::uint32_t kUsart2Irq = 38;
constexpr std::uint32_t kUsartRxne = 1u << 5;    // SR
constexpr std::uint32_t kUsartRxneie = 1u << 5;  // CR1
constexpr std::uint32_t kNvicIser1 = 0xE000E104u, kNvicIcer1 = 0xE000E184u, kNvicIcpr1 = 0xE000E284u;
constexpr std::uint32_t kUsart2NvicBit = 1u << (kUsart2Irq - 32);

void wait_for_link() {
  // The USART's interrupt line stays high until DR is read, so the handler leaves a pending bit
  // behind: clear it (the line is low now) before arming, or the wait would end at once.
  reg(kNvicIcpr1) = kUsart2NvicBit;
  reg(Usart2::kBase + board::kUsartCr1) |= kUsartRxneie;
  reg(kNvicIser1) = kUsart2NvicBit;
  if ((reg(Usart2::kBase + board::kUsartSr) & kUsartRxne) != 0) return;
  __asm__ volatile("dsb\n\twfi" ::: "memory");
}

#else

slcan::SlcanBus g_can(g_usart2, g_clock);
QuietFrontEnd g_front_end(g_clock);
NoStorage g_storage;

void start_peripherals() {
  g_usart2.start();
  (void)g_can.open(500000);
}

#endif  // FTSKILL_LOCKSTEP

#else  // the real board

// SPI1 master, mode 1 (CPOL 0, CPHA 1), 8-bit frames, software chip select on PA4. Polled; every
// wait is bounded (kTimeout). 10.5 MHz: a 24-byte ADS131M06 frame takes about 20 us.
class Spi1 final : public SpiBus {
 public:
  static constexpr std::uint32_t kBase = 0x40013000u;
  static constexpr std::uint32_t kCr1 = 0x00, kSr = 0x08, kDr = 0x0C;
  static constexpr std::uint32_t kPollLimit = 10000;
  void start() {
    reg(board::kRccAhb1enr) |= 1u << 0;   // GPIOA
    reg(board::kRccApb2enr) |= 1u << 12;  // SPI1
    volatile std::uint32_t& moder = reg(board::kGpioaBase + board::kGpioModer);
    moder = (moder & ~(0xFFu << 8)) | (0xA9u << 8);  // PA4 output, PA5..PA7 alternate function
    volatile std::uint32_t& afrl = reg(board::kGpioaBase + kGpioAfrl);
    afrl = (afrl & ~(0xFFFu << 20)) | (0x555u << 20);  // AF5
    deselect();
    reg(kBase + kCr1) = (1u << 9) | (1u << 8) | (2u << 3) | (1u << 2) | (1u << 0);  // SSM SSI BR=/8 MSTR CPHA
    reg(kBase + kCr1) |= 1u << 6;                                                   // SPE
  }
  Status transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) override {
    select();
    Status s = Status::kOk;
    for (std::size_t i = 0; i < len && ok(s); ++i) {
      if (!wait(1u << 1)) s = Status::kTimeout;  // TXE
      if (ok(s)) reg(kBase + kDr) = tx != nullptr ? tx[i] : 0u;
      if (ok(s) && !wait(1u << 0)) s = Status::kTimeout;  // RXNE
      if (ok(s)) {
        const auto b = static_cast<std::uint8_t>(reg(kBase + kDr) & 0xFFu);
        if (rx != nullptr) rx[i] = b;
      }
    }
    for (std::uint32_t n = 0; n < kPollLimit && (reg(kBase + kSr) & (1u << 7)) != 0; ++n) {
    }  // BSY
    deselect();
    return s;
  }

 private:
  static void select() { reg(board::kGpioaBase + kGpioOdr) &= ~(1u << 4); }
  static void deselect() { reg(board::kGpioaBase + kGpioOdr) |= 1u << 4; }
  static bool wait(std::uint32_t flag) {
    for (std::uint32_t n = 0; n < kPollLimit; ++n) {
      if ((reg(kBase + kSr) & flag) != 0) return true;
    }
    return false;
  }
};

Spi1 g_spi;
ads131m06::Ads131m06 g_front_end(g_spi, g_clock);
bxcan::BxCan g_can(*reinterpret_cast<bxcan::BxCanRegisters*>(0x40006400u), g_clock);
stm32::MmioBus g_flash_bus;
stm32::Stm32Flash<stm32::MmioBus> g_storage(g_flash_bus);

void start_peripherals() {
  // CAN1 on PB8 / PB9 (AF9).
  reg(board::kRccAhb1enr) |= 1u << 1;   // GPIOB
  reg(board::kRccApb1enr) |= 1u << 25;  // CAN1
  volatile std::uint32_t& moder = reg(kGpiobBase + board::kGpioModer);
  moder = (moder & ~(0xFu << 16)) | (0xAu << 16);
  volatile std::uint32_t& afrh = reg(kGpiobBase + board::kGpioAfrh);
  afrh = (afrh & ~0xFFu) | 0x99u;
  bxcan::BxCanConfig can{};
  can.pclk_hz = board::kApb1Hz;
  (void)g_can.init(can);  // a failure leaves the controller silent; the link then reports bus errors

  // ADS131M06 on SPI1, DRDY on PB0 -> EXTI0 falling edge.
  g_spi.start();
  reg(board::kRccApb2enr) |= 1u << 14;                                   // SYSCFG
  reg(0x40013808u) = (reg(0x40013808u) & ~0xFu) | 0x1u;                  // SYSCFG_EXTICR1: EXTI0 = port B
  reg(0x40013C00u) |= 1u;                                                // EXTI_IMR
  reg(0x40013C0Cu) |= 1u;                                                // EXTI_FTSR
  reg(0xE000E100u) = 1u << 6;                                            // NVIC ISER0: EXTI0 (IRQ 6)
  ads131m06::Config adc{};
  // One sample per acquisition period: f_DATA = 8.192 MHz / (2 OSR).
  adc.osr = Application::kFtRateHz == 8000u   ? ads131m06::Osr::k512
            : Application::kFtRateHz == 4000u ? ads131m06::Osr::k1024
            : Application::kFtRateHz == 2000u ? ads131m06::Osr::k2048
                                              : ads131m06::Osr::k4096;
  (void)g_front_end.init(adc);      // a failure shows as data-ready timeouts: a sensor fault
}

#endif

}  // namespace

// The safe-state hook (board::enter_safe_state): FT_STOP + FT_FAULT (contract violation, data =
// fault kind) straight to the bus, then 5 ms for them to leave before the reset.
void safe_state_hook(void* app, std::uint32_t fault_kind) {
  static_cast<Application*>(app)->emergency_stop(fault_kind);
  for (int i = 0; i < 50; ++i) {
#if FTSKILL_QEMU
    g_can.service();  // SLCAN: push the buffered lines to USART2
#endif
    board::busy_wait_us(100);
  }
}

#if FTSKILL_LOCKSTEP
// Wake-up only: the main loop reads the byte. Masks itself until the loop waits again.
extern "C" void USART2_IRQHandler() {
  reg(Usart2::kBase + board::kUsartCr1) &= ~kUsartRxneie;
  reg(kNvicIcer1) = kUsart2NvicBit;  // the line stays high until DR is read: keep it out until then
}
#endif

#if !FTSKILL_QEMU
extern "C" void EXTI0_IRQHandler() {
  reg(0x40013C14u) = 1u;  // EXTI_PR: clear
  g_front_end.notify_data_ready();
}
#endif

namespace {

void print_stack_use() {
  char buffer[64];
  TextWriter w(buffer, sizeof buffer);
  w.str("stack used=").u64(board::stack_size_bytes() - board::stack_unused_bytes()).str(" of ")
      .u64(board::stack_size_bytes()).ch('\n');
  print(w);
}

}  // namespace

#if FTSKILL_LOCKSTEP

namespace {

// The Application lives here once the first event has told which cell it runs in (no heap).
alignas(Application) std::uint8_t g_app_storage[sizeof(Application)];
Application* g_app = nullptr;
ApplicationConfig g_app_config;

Application& build_application(const CellParameters& cell) {
  g_app_config = cell_application_config(cell);
  g_app = new (g_app_storage) Application(g_link.clock(), g_console, nullptr, g_can, g_link.front_end(),
                                          g_storage, g_app_config);
  board::set_safe_state_hook(&safe_state_hook, g_app);
  return *g_app;
}

// Scheduler passes one tick may take: a pass runs at most one task, and at most kTaskCount tasks
// are due in a tick, so about ten suffice; the bound only guards against a scheduler that never
// idles (the host's InProcessBoard runs the same loop unbounded).
constexpr int kMaxPassesPerTick = 256;

[[noreturn]] void lockstep_end() {
  if (g_app != nullptr) g_app->write_report();
  print_stack_use();
  const lockstep::LinkCounters& c = g_link.counters();
  char buffer[160];
  TextWriter w(buffer, sizeof buffer);
  w.str("lockstep complete ticks=").u64(c.ticks).str(" samples=").u64(c.samples).str(" frame_lines=")
      .u64(c.frame_lines).str(" errors=").u64(c.errors).str(" time_us=").u64(g_link.clock().now_us())
      .str(" flash_bytes=").u64(c.flash_bytes).ch('\n');
  print(w);
  (void)g_link.answer_end();
  board::exit_run(0);
}

}  // namespace

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();  // SysTick: only the safe-state path's busy wait and the idle wake-up use it
  print_banner();
  {
    char buffer[64];
    TextWriter w(buffer, sizeof buffer);
    w.str("lockstep link=usart2 storage=ram:").u64(lockstep::BoardRamFlash::kSize).ch('\n');
    print(w);
  }
  start_peripherals();
  for (;;) {
    switch (g_link.poll()) {
      case lockstep::LockstepLink::Event::kCell: {
        CellParameters cell;
        if (g_app != nullptr || !ok(decode_cell_parameters(g_link.cell_text(), g_link.cell_length(), cell))) {
          g_link.refuse(lockstep::LockstepError::kCellTooLate);
        } else {
          (void)build_application(cell);
        }
        break;
      }
      case lockstep::LockstepLink::Event::kTick: {
        Application& app = g_app != nullptr ? *g_app : build_application(CellParameters{});
        for (int i = 0; i < kMaxPassesPerTick && app.step(); ++i) {
        }
        g_can.service();  // the CAN port writes whole lines, so this empties the SLCAN ring
        (void)g_link.answer_tick();
        break;
      }
      case lockstep::LockstepLink::Event::kEnd:
        lockstep_end();
      case lockstep::LockstepLink::Event::kNone:
        wait_for_link();
        break;
    }
  }
}

#else

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();
  print_banner();
  start_peripherals();
#if FTSKILL_QEMU
  (void)g_watchdog.start(100);  // 100 ms: ten safety periods of slack, far beyond any task budget
#else
  // A persisted save erases one 128 KiB flash sector (1-2 s typical, 4 s max per the datasheet)
  // with the CPU stalled; the watchdog must outlast it. Saves happen only while nothing moves.
  (void)g_watchdog.start(4000);
#endif

  static ApplicationConfig config;
  config.report_to_console = FTSKILL_RUN_TICKS == 0;
  static Application app(g_clock, g_console, &g_watchdog, g_can, g_front_end, g_storage, config);
  board::set_safe_state_hook(&safe_state_hook, &app);
  for (;;) {
    if (FTSKILL_RUN_TICKS > 0 && g_clock.now_us() >= static_cast<std::uint64_t>(FTSKILL_RUN_TICKS) * 1000u) break;
#ifdef FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS
    // Test image only (board.qemu.contract_violation_stops_motion): prove the safe-state path.
    FTSKILL_EXPECT(g_clock.now_us() < FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS * 1000ull);
#endif
    if (!app.step()) __asm__ volatile("wfi");
  }

  app.write_report();
  print_stack_use();
  char buffer[64];
  TextWriter w(buffer, sizeof buffer);
  w.str("run complete ticks=").u64(FTSKILL_RUN_TICKS).ch('\n');
  print(w);
  board::exit_run(0);
}

#endif  // FTSKILL_LOCKSTEP
