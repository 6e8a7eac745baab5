// ports/stm32f405/board_main.cpp — composition root of the board image (ftskill-stm32f405.elf).
//
// The only place that knows every concrete type of this image: it builds the static driver
// instances and hands them to the firmware core (ftskill::Application) by reference. The same
// Application runs on the host (ports/linux/commands/run.cpp, the simulation) and in the QEMU
// images (qemu_smoke_main.cpp, lockstep_main.cpp).
//   CAN      bxCAN1 on PB8 (RX) / PB9 (TX), AF9, 500 kbit/s from APB1 = 42 MHz, automatic bus-off
//            recovery (drivers/bxcan); serviced from the safety task through CanBus::receive/send.
//   F/T      TI ADS131M06 (drivers/ads131m06) on SPI1 (drivers/stm32_spi1: PA5 SCK, PA6 MISO,
//            PA7 MOSI, PA4 chip select), DRDY on PB0 (EXTI0, falling edge, active low);
//            OSR 4096 -> 1 kSPS at 8.192 MHz CLKIN (the OSR follows Application::kFtRateHz).
//   storage  flash sectors 10 and 11 (drivers/stm32_flash): the record store (docs/flash-store.md) with
//            the configuration record the board boots from, and the knowledge base and weights.
//   watchdog IWDG at 4 s: a persisted save erases one 128 KiB sector with the CPU stalled.
// Register addresses: drivers/stm32f405_map.
#include <cstdint>

#include "ads131m06/ads131m06.hpp"
#include "app/application.hpp"
#include "app/stored_configuration.hpp"
#include "board.hpp"
#include "bxcan/bxcan.hpp"
#include "image.hpp"
#include "stm32_flash/stm32_flash.hpp"
#include "stm32_spi1/stm32_spi1.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

namespace {

using namespace ftskill;
using namespace ftskill::stm32f405;

board::SysTickClock g_clock;
board::ConsoleUsart g_console;
board::Iwdg g_watchdog;
stm32::Spi1 g_spi;
ads131m06::Ads131m06 g_front_end(g_spi, g_clock);
bxcan::BxCan g_can(*reinterpret_cast<bxcan::BxCanRegisters*>(kCan1Base), g_clock);
stm32::MmioBus g_flash_bus;
stm32::Stm32Flash<stm32::MmioBus> g_storage(g_flash_bus);

// CAN1 on PB8 / PB9 (AF9), then the controller.
void start_can(std::uint32_t bitrate) {
  reg(kRccAhb1enr) |= 1u << 1;   // GPIOB
  reg(kRccApb1enr) |= 1u << 25;  // CAN1
  volatile std::uint32_t& moder = reg(kGpiobBase + kGpioModer);
  moder = (moder & ~(0xFu << 16)) | (0xAu << 16);
  volatile std::uint32_t& afrh = reg(kGpiobBase + kGpioAfrh);
  afrh = (afrh & ~0xFFu) | 0x99u;
  bxcan::BxCanConfig can{};
  can.pclk_hz = board::kApb1Hz;
  can.bitrate = bitrate;
  (void)g_can.init(can);  // a failure leaves the controller silent; the link then reports bus errors
}

// The ADS131M06 on SPI1, its DRDY on PB0 -> EXTI0 falling edge.
void start_front_end() {
  g_spi.start();
  reg(kRccApb2enr) |= 1u << 14;                            // SYSCFG
  reg(kSyscfgExticr1) = (reg(kSyscfgExticr1) & ~0xFu) | 0x1u;  // EXTI0 = port B
  reg(kExtiImr) |= 1u;
  reg(kExtiFtsr) |= 1u;
  reg(kNvicIser0) = 1u << kIrqExti0;
  ads131m06::Config adc{};
  // One sample per acquisition period: f_DATA = 8.192 MHz / (2 OSR).
  adc.osr = Application::kFtRateHz == 8000u   ? ads131m06::Osr::k512
            : Application::kFtRateHz == 4000u ? ads131m06::Osr::k1024
            : Application::kFtRateHz == 2000u ? ads131m06::Osr::k2048
                                              : ads131m06::Osr::k4096;
  (void)g_front_end.init(adc);  // a failure shows as data-ready timeouts: a sensor fault
}

// The safe-state hook (board::enter_safe_state): FT_STOP + FT_FAULT (contract violation, data =
// fault kind) straight to the bus, then 5 ms for them to leave before the reset.
void safe_state_hook(void* app, std::uint32_t fault_kind) {
  static_cast<Application*>(app)->emergency_stop(fault_kind);
  for (int i = 0; i < 50; ++i) board::busy_wait_us(100);
}

}  // namespace

extern "C" void EXTI0_IRQHandler() {
  reg(kExtiPr) = 1u;  // clear
  g_front_end.notify_data_ready();
}

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();
  board::print_banner(g_console);
  // The cell's configuration record from flash (docs/config.md); the development defaults only
  // when none is stored, which FT_HEARTBEAT and FT_STATUS then say.
  static ApplicationConfig config;
  static ConfigurationBoot configuration;
  configuration = load_stored_configuration(g_storage, config);
  start_can(configuration.record.can.bitrate);
  start_front_end();
  // A persisted save erases one 128 KiB flash sector (1-2 s typical, 4 s max per the datasheet)
  // with the CPU stalled; the watchdog must outlast it. Saves happen only while nothing moves.
  (void)g_watchdog.start(4000);

  static Application app(g_clock, g_console, &g_watchdog, g_can, g_front_end, g_storage, config);
  board::set_safe_state_hook(&safe_state_hook, &app);
  for (;;) {
    if (!app.step()) __asm__ volatile("wfi");
  }
}
