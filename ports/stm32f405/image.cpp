// ports/stm32f405/image.cpp — see image.hpp.
#include "image.hpp"

#include <cstdint>

#include "board.hpp"

#ifndef FTSKILL_BOARD_NAME
#define FTSKILL_BOARD_NAME "stm32f405"
#endif
#ifndef FTSKILL_VERSION
#define FTSKILL_VERSION "0.0.0"
#endif

namespace ftskill::board {

void print(SerialPort& console, const TextWriter& w) {
  (void)console.write(reinterpret_cast<const std::uint8_t*>(w.c_str()), w.length());
}

void print_banner(SerialPort& console) {
  char buffer[128];
  TextWriter w(buffer, sizeof buffer);
  w.str("ftskill ").str(FTSKILL_VERSION).str(" board=").str(FTSKILL_BOARD_NAME)
      .str(clock_ok() ? " sysclk=168MHz" : " sysclk=16MHz-HSI(HSE failed)").ch('\n');
  print(console, w);
  FaultRecord f{};
  if (last_fault(f)) {
    w.clear();
    w.str("last fault: kind=").str(fault_kind_name(f.kind)).str(" pc=0x").hex32(f.pc)
        .str(" lr=0x").hex32(f.lr).str(" cfsr=0x").hex32(f.cfsr).str(" count=").u64(f.count).ch('\n');
    print(console, w);
    clear_fault();
  }
}

void print_stack_use(SerialPort& console) {
  char buffer[64];
  TextWriter w(buffer, sizeof buffer);
  w.str("stack used=").u64(stack_size_bytes() - stack_unused_bytes()).str(" of ").u64(stack_size_bytes()).ch('\n');
  print(console, w);
}

}  // namespace ftskill::board
