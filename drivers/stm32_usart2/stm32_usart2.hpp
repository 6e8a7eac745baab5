// drivers/stm32_usart2/stm32_usart2.hpp — USART2 of the STM32F405 (PA2 TX, PA3 RX, AF7) as a
// platform SerialPort, 115200 8N1, polled and non-blocking both ways. The QEMU images carry their
// CAN traffic (SLCAN, drivers/slcan) or the lockstep link (drivers/lockstep) on it: QEMU's
// netduinoplus2 connects it to the host with a second -serial.
//
// Integration: one instance; start() once at boot, before any read or write. For a main loop that
// sleeps until a byte arrives, arm_receive_wakeup() before the WFI and on_interrupt() from the
// CMSIS-named USART2_IRQHandler (ports/stm32f405/startup.cpp has it weak).
// Thread model: write(), read() and arm_receive_wakeup() from the main loop only; on_interrupt()
// from the interrupt only (it touches CR1 and the NVIC enable bit, nothing the main loop holds).
// Cost: write() and read() O(len), one status poll a byte, never wait; the others O(1).
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/serial_port.hpp"

namespace ftskill::stm32 {

class Usart2 final : public SerialPort {
 public:
  static constexpr std::uint32_t kBaud = 115200u;

  // Clocks GPIOA and USART2, routes PA2 and PA3 to AF7 and enables transmitter and receiver at
  // kBaud from pclk_hz (the APB1 clock; BRR = pclk_hz / kBaud rounded). No error case.
  void start(std::uint32_t pclk_hz);

  // Writes bytes while the transmit register is empty: returns how many it took (0..len; fewer
  // than len when the USART is still sending, never waits).
  std::size_t write(const std::uint8_t* data, std::size_t len) override;
  // Reads what has arrived, at most max bytes (0 when nothing has). An overrun (a byte lost
  // because the last one was not read in time) is not reported: the SLCAN and lockstep lines it
  // carries detect it as a malformed line.
  std::size_t read(std::uint8_t* out, std::size_t max) override;

  // Arms the receive interrupt so that a WFI ends when a byte arrives: clears the interrupt's
  // stale pending bit (the line stays high until DR is read, so the last interrupt left one),
  // enables RXNEIE and the NVIC line. Returns true when a byte is already waiting (then do not
  // sleep). Without a PRIMASK guard a byte landing between this and the WFI is taken by the
  // interrupt first, and the sleep then ends at the next other interrupt (the SysTick, 1 ms): a
  // lost wake-up costs latency, never data (the byte stays in DR).
  bool arm_receive_wakeup();
  // From USART2_IRQHandler: masks the receive interrupt (RXNEIE and the NVIC line) until the next
  // arm_receive_wakeup(). Reads nothing: the main loop reads the byte.
  void on_interrupt();
};

}  // namespace ftskill::stm32
