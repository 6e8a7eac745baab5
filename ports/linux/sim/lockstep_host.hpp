// ports/linux/sim/lockstep_host.hpp — the host end of the lockstep link (drivers/lockstep): drives
// a board that runs the firmware core on the host's time, samples and robot frames, and takes
// back the CAN frames it sends. Host only (std::string, exceptions, processes).
//
//   LockstepHost      the protocol driver over any BoardStream: waits for the board's SLCAN opening
//                     (C, S6, O: its link is up), then K once, then per tick the robot's
//                     frames (SLCAN lines) and the raw gauge samples, then the tick; reads back
//                     until the board's "@" answer and returns the t/T lines of that tick as
//                     frames. "E" lines (a line the board refused) make the tick throw. It writes
//                     the short records where they apply (a sample as "g" when it has 6 channels,
//                     status 0, 24-bit counts and the previous sample's sequence + 1; a tick as "+"
//                     when it is 1000 us after the previous one), the long G and @ otherwise.
//                     flash_image() flashes the board's storage before K (F/f records): a KB
//                     provisioning image from kb_provisioning_flash(), as a production tool would.
//   InProcessBoard    the board as the host build: lockstep::LockstepBoard (ports/lockstep_board,
//                     the loop the QEMU lockstep image runs) over an in-memory byte pipe; runs
//                     when the host reads.
//   QemuBoard         qemu-system-arm -M netduinoplus2 running the lockstep image: USART1 (the
//                     console) to a file, USART2 (the link) on a unix socket this class connects to,
//                     -icount shift=0. Destroying it ends QEMU (X first when the session is open).
//                     Its files (link.sock, console.txt, qemu.log) are in a /tmp/ftskill-qemu-*
//                     directory, removed at the end unless $FTSKILL_KEEP_QEMU_DIR is set.
//
//   make_board("host" | "qemu" | "qemu:IMAGE") builds one; default_qemu_image() says where the
//   image is looked for: $FTSKILL_QEMU_IMAGE, then build/qemu/bin/ next to this program's
//   build/host/bin/, then this program's own directory.
//
// Thread model: one caller. Errors: std::runtime_error with a message naming the board.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/cell_config.hpp"
#include "kb/kb.hpp"
#include "platform/can_frame.hpp"
#include "platform/ft_front_end.hpp"

namespace ftskill::sim {

// One frame the board sent, with the board time of the tick it was sent in.
struct BoardFrame {
  std::uint64_t time_us = 0;
  CanFrame frame;
};
// "TIME_US ID#DATA" (candump-style id and data, upper-case hex): the line format of
// `ftskill replay-session --frames` and of the '=' records of a session file.
std::string format_board_frame(std::uint64_t time_us, const CanFrame& frame);

// A byte stream to a board.
class BoardStream {
 public:
  virtual ~BoardStream() = default;
  virtual void write(const std::string& bytes) = 0;
  // Appends what the board sent, waiting at most timeout_ms for the first byte. False on timeout.
  // Throws std::runtime_error when the board is gone (process exited, socket closed).
  virtual bool read_some(std::string& into, int timeout_ms) = 0;
  virtual std::string name() const = 0;
  // What the board wrote on its console so far ("" when it has none).
  virtual std::string console() const { return ""; }
};

struct LockstepHostCounters {
  std::uint64_t ticks = 0;
  std::uint64_t frames_in = 0;    // robot frames sent to the board
  std::uint64_t samples_in = 0;
  std::uint64_t frames_out = 0;   // frames the board sent
  std::uint64_t other_lines = 0;  // C, S6, O and anything else the board wrote
  std::uint64_t bytes_to_board = 0;
  std::uint64_t short_samples = 0;  // samples sent as g (of samples_in)
  std::uint64_t short_ticks = 0;    // ticks sent as + (of ticks)
  std::uint64_t flash_transfers = 0;  // F/f transfers the board answered (programmed and verified)
  std::uint64_t flash_bytes = 0;
};

class LockstepHost {
 public:
  explicit LockstepHost(BoardStream& board, int answer_timeout_ms = 20000);

  // Programs the board's erased flash with image (its whole contents, 0xFF = erased; at most the
  // board's flash size): each run of non-erased bytes goes as one F/f transfer, and each must be
  // answered with its F (programmed, read back, CRC right) before the next. Only before
  // send_cell() and the first tick. Throws std::runtime_error naming the E code the board sent.
  void flash_image(const std::vector<std::uint8_t>& image);
  // One transfer of len bytes to offset (offset and len multiples of 4, the board's program unit).
  void flash(std::uint32_t offset, const std::uint8_t* data, std::size_t len);
  void send_cell(const CellParameters& cell);
  // A raw line of a session (K, t/T/r/R, G, g), without its '\r'. A G or g line that decodes
  // goes as queue_sample() would write it (a g after the sample this host sent last); other
  // lines, and those that do not decode, go as they are.
  void send_line(const std::string& line);
  void queue_frame(const CanFrame& frame);
  void queue_sample(const RawGaugeSample& sample);
  // Sends "@time_us" after the queued lines, waits for the answer, returns the board's frames of
  // this tick in send order. Throws std::runtime_error on an E line, a wrong answer or a timeout.
  const std::vector<CanFrame>& tick(std::uint64_t time_us);
  // Sends X and waits for the X answer.
  void end();
  bool ended() const { return ended_; }

  const LockstepHostCounters& counters() const { return counters_; }
  BoardStream& board() { return board_; }

 private:
  // The next complete line the board sent (without '\r'); waits up to the answer timeout.
  std::string next_line();
  void wait_open();

  BoardStream& board_;
  int timeout_ms_;
  std::string out_;     // lines queued for the next tick
  std::string in_;      // bytes received, not yet split into lines
  std::vector<CanFrame> tick_frames_;
  LockstepHostCounters counters_;
  bool ended_ = false;
  bool opened_ = false;  // the board's "O" (SLCAN channel open) was read
  // What the board knows of the previous sample and tick (the short records count from them).
  bool sample_sent_ = false;
  std::uint32_t last_sequence_ = 0;
  bool tick_sent_ = false;
  std::uint64_t last_tick_us_ = 0;
};

// One F/f transfer's worth of a flash image: bytes to program at offset (both multiples of 4).
struct FlashRun {
  std::uint32_t offset = 0;
  std::vector<std::uint8_t> bytes;
};
// The transfers that program image (a flash's whole contents, 0xFF = erased) into an erased flash:
// each run of program units holding a programmed bit; erased gaps of a few chunks go along, so a
// header's reserved words do not split a transfer. What flash_image() sends, and what a session
// file records (sim/session.hpp). O(image size).
std::vector<FlashRun> flash_runs(const std::vector<std::uint8_t>& image);

// The lockstep board's flash (lockstep::kFlashSize, 64 KiB) with base written as a provisioning image
// (nnc::write_kb_provisioning_image, firmware/nnc): what flash_image() sends so that the board boots
// from base (nnc::NncBoot::provisioned). Throws std::runtime_error when it does not fit.
std::vector<std::uint8_t> kb_provisioning_flash(const kb::KnowledgeBase& base);

std::string default_qemu_image();
// "host", "qemu" or "qemu:IMAGE". Throws std::invalid_argument for another target and
// std::runtime_error when the board cannot start (QEMU or the image missing).
std::unique_ptr<BoardStream> make_board(const std::string& target);

}  // namespace ftskill::sim
