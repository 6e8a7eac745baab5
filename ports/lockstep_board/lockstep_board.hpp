// ports/lockstep_board/lockstep_board.hpp — the board side of the lockstep protocol
// (drivers/lockstep/lockstep.hpp): the one loop that reads the host's records, feeds the
// Application the tick's inputs, steps it and writes its outputs back. The QEMU lockstep image
// (ports/stm32f405/lockstep_main.cpp) runs it on USART2; the host's in-process board
// (ports/linux/sim/lockstep_host.cpp, InProcessBoard) on an in-memory pipe. Because both run this
// class, the same session gives the same frames on both (replay equivalence, docs/board.md).
//
// Composition (every part inside the object, no heap):
//   link      LockstepLink over the SerialPort given (the host's records in, answers out);
//   CAN       slcan::SlcanBus on the link's CAN port (the robot's frames arrive as SLCAN lines);
//   F/T       the link's front end (the host's raw gauge samples, stamped with the tick's time);
//   clock     the link's clock (the time of the last tick);
//   storage   kFlashSize bytes of RAM with NOR semantics (RamFlash, platform/ram_flash.hpp), blank
//             at construction; the host may flash it (F/f records) before K;
//   watchdog  none: the host may pause between ticks as long as it likes.
// The Application is built at the first event that needs it: a K line (its cell record, through
// cell_application_config) or, without one, the first tick (CellParameters{}).
//
// Integration: construct, start() once the link's SerialPort is up (it writes the SLCAN opening
// C, S6, O), then call serve() from the main loop:
//   kNone   nothing complete arrived: wait for the link (WFI on the board), then serve() again;
//   kCell   a K line: the Application is built (or the line refused with E06: after the first
//           tick or a second K, or a record that does not decode);
//   kTick   a tick: the Application ran every task due (at most kMaxPassesPerTick scheduler
//           passes), its frames are on the link and the tick is answered;
//   kEnd    an X line: the Application (if built) wrote its report on the console. The caller
//           writes what else it reports, then answer_end().
// Thread model: one caller (the main loop); safe_state() may interrupt it (it only sends).
// Cost: serve() handles at most kMaxBytesPerPoll bytes of the link and one tick's scheduler
// passes; memory: the Application, the link's buffers and kFlashSize bytes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "app/application.hpp"
#include "app/cell_config.hpp"
#include "lockstep/lockstep.hpp"
#include "platform/ram_flash.hpp"
#include "platform/serial_port.hpp"
#include "slcan/slcan.hpp"

namespace ftskill::lockstep {

// The release grid: the lockstep board releases its tasks only at multiples of this many
// microseconds of its clock: the protocol's tick step (1 ms), or the F/T period of a build that
// samples faster (FTSKILL_FT_RATE_HZ 2000-8000, a build setting; every other task runs on whole
// milliseconds). Checked against every task period at compile time (lockstep_board.cpp). A tick
// between two grid points runs nothing, so a host may leave such ticks out and send their frames
// and samples with the next grid tick: the board's frames do not change.
constexpr std::uint64_t kReleaseGridUs =
    Application::kFtPeriodUs < kTickStepUs ? Application::kFtPeriodUs : kTickStepUs;

// The lockstep board's flash: 4 blocks of 16 KiB, programmed in 4-byte units (64 KiB).
constexpr std::size_t kFlashBlocks = 4;
constexpr std::size_t kFlashBlockSize = 16384;
constexpr std::size_t kFlashProgramUnit = 4;
constexpr std::size_t kFlashSize = kFlashBlocks * kFlashBlockSize;

// The CAN bit rate the board's SlcanBus opens the channel at ("S6").
constexpr std::uint32_t kCanBitrate = 500000;

class LockstepBoard {
 public:
  // Scheduler passes one tick may take: a pass runs at most one task, and at most kTaskCount
  // tasks are due in a tick, so about ten suffice; the bound only guards against a scheduler that
  // never idles.
  static constexpr int kMaxPassesPerTick = 256;

  // link: the serial line to the host; console: where the Application writes its report.
  LockstepBoard(SerialPort& link, SerialPort& console);
  LockstepBoard(const LockstepBoard&) = delete;
  LockstepBoard& operator=(const LockstepBoard&) = delete;

  // Opens the SLCAN channel (C, S6, O on the link: the first lines the host reads).
  void start();
  // One round of the loop (see above). Returns what happened.
  LockstepLink::Event serve();
  // The answer to X, after the report (see kEnd). kFull if the link did not take it.
  [[nodiscard]] Status answer_end() { return link_.answer_end(); }
  // The safe-state path: queues FT_STOP + FT_FAULT (contract violation, data = fault_kind) on the
  // bus; does nothing before the Application is built. The caller then pushes them to the link
  // (service_can()) for as long as it waits before the reset.
  void safe_state(std::uint32_t fault_kind);
  // Pushes what the SlcanBus holds to the link. O(bytes held).
  void service_can() { can_.service(); }

  // The Application, nullptr until K or the first tick.
  Application* application() { return app_; }
  const Application* application() const { return app_; }
  const LockstepLink& link() const { return link_; }
  const RamFlash& flash() const { return flash_; }

 private:
  void build(const CellParameters& cell);

  std::uint8_t flash_bytes_[kFlashSize];  // before flash_, which erases them
  RamFlash flash_;
  LockstepLink link_;  // after flash_, which it programs (F/f) until K
  slcan::SlcanBus can_;
  SerialPort& console_;
  ApplicationConfig config_;
  alignas(Application) std::uint8_t app_storage_[sizeof(Application)];
  Application* app_ = nullptr;
};

}  // namespace ftskill::lockstep
