// ports/stm32f405/image.hpp — what every image of this port prints on its console (USART1): the
// boot banner and the stack high-water line. Each image's root (board_main.cpp,
// qemu_smoke_main.cpp, lockstep_main.cpp) calls them; FTSKILL_VERSION and FTSKILL_BOARD_NAME come
// from the build.
#pragma once

#include "core/text_writer.hpp"
#include "platform/serial_port.hpp"

namespace ftskill::board {

// Writes the text of w (polled; see ConsoleUsart::write for its cost).
void print(SerialPort& console, const TextWriter& w);
// "ftskill VERSION board=NAME sysclk=..." and, when the previous run ended in a fault, the fault
// record ("last fault: kind=... pc=... lr=... cfsr=... count=N"), which it then clears.
void print_banner(SerialPort& console);
// "stack used=N of M": the main stack's high-water mark since reset (board::stack_unused_bytes).
void print_stack_use(SerialPort& console);

}  // namespace ftskill::board
