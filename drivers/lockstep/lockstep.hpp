// drivers/lockstep/lockstep.hpp — a board driven in lockstep by a host over one serial link.
//
// The host owns time, the raw gauge samples and the robot's CAN frames; the board runs the same
// Application as everywhere else on them and answers each tick with the frames it sent. The QEMU
// image (ports/stm32f405/lockstep_main.cpp) runs this on USART2 and the host build on an
// in-memory link (ports/linux/sim), both through the one board loop of ports/lockstep_board. Both
// then send the same frames, byte for byte, for the same session (replay equivalence,
// `ftskill sim --target qemu`, docs/board.md).
//
// Protocol: ASCII lines, each ending with '\r' (as SLCAN). Hex digits upper case when written,
// either case when read.
//
//   host -> board
//     K<cell record>   the cell (firmware/app/cell_config: "NN" + N words of 8 hex digits);
//                      at most once, before the first tick (the board builds its Application
//                      from it; without one it uses CellParameters{}).
//     t.. T.. r.. R..  SLCAN frame lines: the robot's frames, as an SLCAN adapter forwards what
//                      it received on the bus. Delivered to the board's SlcanBus at the next tick.
//     (empty) z Z BEL  SLCAN adapter replies; passed to the SlcanBus like frames (it counts them).
//     G<seq:8><status:4><n:1><n x count:8>
//                      one raw gauge sample: sequence number, device status word, channel
//                      count n (1..8), n counts in 32-bit two's complement. Available to the
//                      board's FtFrontEnd from the next tick on, stamped with that tick's time.
//     g<6 x count:4>   a short sample (24 + 1 characters instead of 63): six counts, each a
//                      24-bit two's complement value in 4 characters of 6 bits, most
//                      significant first, in the alphabet of the 64 consecutive ASCII codes '0'
//                      (0x30, value 0) .. 'o' (0x6F, value 63); its sequence number is the
//                      previous sample's + 1 (modulo 2^32), its device status 0, 6 channels.
//                      Refused (E01) before the session's first accepted G or g: the board keeps
//                      the sequence of the last sample it accepted (a refused line changes nothing).
//     @<time_us:16>    a tick: the clock moves to time_us (never backwards), the frames and
//                      samples received since the previous tick become visible, the board runs
//                      every task that is due, sends what it queued, then answers.
//     +                a tick kTickStepUs (1000 us) after the previous tick's time; otherwise as @
//                      (answered with the long @<time_us:16>). Refused (E01) before the session's
//                      first tick (the clock has no previous tick to count from) and where the
//                      time would pass 2^64 - 1.
//     X                end of the session.
//     F<offset:8><length:8><crc:8>
//                      opens a flash transfer: length bytes to program into the board's flash
//                      (the link's Storage, e.g. the lockstep board's RamFlash) from offset on, whose
//                      CRC-32 (core/crc.hpp, ISO-HDLC) is crc. This is how a host flashes a
//                      knowledge base (a provisioning image, nnc::write_kb_provisioning_image) before
//                      the board boots. Only before K and the first tick (E07 after them, and on
//                      a link without flash); one transfer at a time; length > 0, offset and
//                      length multiples of the flash's program unit, offset + length within the
//                      flash (E08 otherwise, and for an F while a transfer is open).
//     f<data: 2 x n hex digits>
//                      the next n bytes (1..kFlashChunkBytes, a multiple of the program unit) of
//                      the open transfer, programmed at once with NOR semantics (bits only
//                      clear: flash the erased flash of a fresh boot). E01 for bad hex or an odd
//                      or out-of-range digit count, E08 without an open transfer, past its length
//                      or misaligned. After the last byte the board reads the range back and
//                      checks the CRC (E09 when it differs or the flash refused a program).
//                      Any refusal of an open transfer's line (E01, E08, E09), and a transfer
//                      still open at K, the first tick or X (E09), aborts the transfer and erases
//                      every erase block its range touches: nothing half-written boots.
//   board -> host
//     C S6 O           at start: the SlcanBus opening the channel (500 kbit/s).
//     t.. T..          frames the board transmits (SLCAN transmit lines).
//     @<time_us:16>    the answer to a tick: every line before it was sent during that tick.
//     F<offset:8><length:8><crc:8>
//                      the answer to a transfer's last f: all of it is programmed and reads back
//                      with its CRC.
//     X                the answer to X, after the board wrote its report on its console; the
//                      QEMU image then exits through semihosting with status 0.
//     E<code:2>        a line the link refused (LockstepError), sent at once; the line is counted
//                      and dropped and the session goes on.
//
// A host writes the short records wherever they apply and the long ones otherwise: g when the
// sample has 6 channels, status 0, every count in [-2^23, 2^23 - 1] and the sequence number of
// the previous sample + 1 (and a G went before it); + when the tick is exactly kTickStepUs after
// the previous tick. Both forms mean the same to the board, so a session's frames do not depend on
// which the host chose. A tick with one sample is then 26 + 2 = 28 bytes instead of 63 + 18 = 81
// (QEMU's USART takes one byte at a time: the link sets the pace of a QEMU session).
//
// The host must wait for a tick's answer before it sends anything for the next tick, so the
// board never holds more than one tick's input (kFrameBytes of frame lines, kSampleQueue samples).
// It must also wait for the board's opening (C S6 O) before it sends anything at all: a UART (and
// QEMU's USART model) drops what arrives before the firmware has enabled it.
//
// Details the implementation fixes (lockstep.cpp, tests/drivers/lockstep):
//   - t/T/r/R lines are checked with slcan::parse_frame (E01 when they do not parse, or are longer
//     than an SLCAN line); z/Z must stand alone; a BEL after other characters is E01.
//   - Samples and frame bytes the board did not consume in a tick stay, ahead of the next tick's;
//     they count against kSampleQueue / kFrameBytes, which are checked as each line arrives (E05 /
//     E04 at once, the line dropped).
//   - A line of exactly kMaxLine characters (without '\r') is accepted; one more is E02, sent
//     once at the end of the overlong line. A LF right after a CR is ignored.
//   - The CAN port's write() passes straight to the link with bounded retries, so an SlcanBus
//     flush empties its ring whenever the link takes bytes, and answer_tick() follows it.
//
// Thread model: one caller (the board's main loop). No heap, fixed buffers; every call bounded.
// Memory: the object holds kFrameBytes x 2 + kSampleQueue x 2 samples + 2 lines; a flash chunk
// (kFlashChunkBytes) lives on the stack while its line is handled.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/serial_port.hpp"
#include "platform/status.hpp"
#include "platform/storage.hpp"

namespace ftskill::lockstep {

constexpr std::size_t kMaxLine = 96;          // longest line either side writes or accepts
constexpr std::size_t kFrameBytes = 1024;     // SLCAN bytes held for the next tick
constexpr std::size_t kSampleQueue = 8;       // gauge samples held for the next tick
constexpr std::size_t kMaxBytesPerPoll = 512;

enum class LockstepError : std::uint8_t {
  kMalformed = 1,       // unknown record, bad hex, wrong length
  kOverlong = 2,        // a line longer than kMaxLine
  kClockBackwards = 3,  // a tick earlier than the clock
  kFramesFull = 4,      // more frame bytes in one tick than kFrameBytes
  kSamplesFull = 5,     // more samples in one tick than kSampleQueue
  kCellTooLate = 6,     // K after the first tick, or a K the application refused
  kFlashTooLate = 7,    // F or f after K or the first tick, or on a link without flash
  kFlashRange = 8,      // a transfer or chunk outside the flash, misaligned, past its length, or unopened
  kFlashCheck = 9,      // the programmed bytes fail the transfer's CRC, or the transfer was left open
};

constexpr std::size_t kFlashChunkBytes = 32;  // data bytes of one f line (64 hex digits)
constexpr std::size_t kFlashHeaderLine = 1 + 3 * 8 + 1;  // "F" + offset, length, crc + '\r'

constexpr std::uint64_t kTickStepUs = 1000;        // the time step of a '+' tick
constexpr std::size_t kShortSampleChannels = 6;      // the channel count of a 'g' sample
constexpr std::int32_t kShortCountMin = -(1 << 23);  // the range of a 'g' sample's counts
constexpr std::int32_t kShortCountMax = (1 << 23) - 1;
constexpr std::size_t kShortSampleLine = 1 + 4 * kShortSampleChannels + 1;  // "g" + counts + '\r'

// Encoders, for both ends. Each writes a whole line including its '\r' and returns its length,
// or 0 when cap is too small (nothing useful written).
std::size_t encode_tick(std::uint64_t time_us, char* out, std::size_t cap);
std::size_t encode_sample(const RawGaugeSample& sample, char* out, std::size_t cap);
std::size_t encode_cell(const char* cell_text, std::size_t len, char* out, std::size_t cap);  // "K" + text
std::size_t encode_end(char* out, std::size_t cap);
std::size_t encode_error(LockstepError e, char* out, std::size_t cap);
// The flash records: the F header (also the board's answer to a completed transfer) and one f
// chunk of len bytes (1..kFlashChunkBytes; 0 returned for more, or a small cap). O(len).
std::size_t encode_flash_header(std::uint32_t offset, std::uint32_t length, std::uint32_t crc, char* out,
                                std::size_t cap);
std::size_t encode_flash_chunk(const std::uint8_t* data, std::size_t len, char* out, std::size_t cap);

// The short records. encode_short_sample writes the 26-byte g line when the sample may go short
// after a sample with sequence number previous_sequence (6 channels, device status 0, every count
// in [kShortCountMin, kShortCountMax], sequence == previous_sequence + 1 modulo 2^32), and returns
// 0 otherwise (write the long G then) or when cap < kShortSampleLine. encode_next_tick writes "+"
// (the tick kTickStepUs after the previous one); 0 when cap < 2. O(1), no allocation.
std::size_t encode_short_sample(const RawGaugeSample& sample, std::uint32_t previous_sequence, char* out,
                                std::size_t cap);
std::size_t encode_next_tick(char* out, std::size_t cap);

// Decoders of one line without its '\r'. false when the line is not that record or is malformed
// (then the output is unchanged).
bool decode_tick(const char* line, std::size_t len, std::uint64_t& time_us);
bool decode_sample(const char* line, std::size_t len, RawGaugeSample& sample);  // timestamp_us = 0
// A g line after a sample with sequence number previous_sequence: 6 channels, sequence
// previous_sequence + 1 (modulo 2^32), device status 0, timestamp_us 0, counts 6..7 zero. false
// unless the line is 'g' and exactly 24 characters of the alphabet '0'..'o'.
bool decode_short_sample(const char* line, std::size_t len, std::uint32_t previous_sequence, RawGaugeSample& sample);
bool decode_next_tick(const char* line, std::size_t len);  // the line is exactly "+"
// An F line: exactly 25 characters. A f line: 'f' and 2..2 x kFlashChunkBytes hex digits, an even
// count; writes the bytes to out (room for kFlashChunkBytes) and their count to len_out.
bool decode_flash_header(const char* line, std::size_t len, std::uint32_t& offset, std::uint32_t& length,
                         std::uint32_t& crc);
bool decode_flash_chunk(const char* line, std::size_t len, std::uint8_t* out, std::size_t& len_out);

struct LockstepCounters {
  std::uint32_t ticks = 0;
  std::uint32_t samples = 0;            // samples accepted
  std::uint32_t frame_lines = 0;        // SLCAN lines forwarded to the SlcanBus
  std::uint32_t errors = 0;             // E lines sent (each also counted below)
  std::uint32_t malformed = 0;
  std::uint32_t overlong = 0;
  std::uint32_t clock_backwards = 0;
  std::uint32_t frames_full = 0;
  std::uint32_t samples_full = 0;
  std::uint32_t flash_transfers = 0;    // transfers programmed and verified (answered with F)
  std::uint32_t flash_bytes = 0;        // bytes of those transfers
  std::uint32_t flash_refused = 0;      // E07 / E08 / E09 lines (a bad f line is E01, malformed)
};

class LockstepLink;

// The board's clock: the time of the last tick.
class LockstepClock final : public Clock {
 public:
  std::uint64_t now_us() const override { return now_us_; }

 private:
  friend class LockstepLink;
  std::uint64_t now_us_ = 0;
};

// The board's F/T front end: the samples of the current tick, oldest first, stamped with the
// tick's time. data_ready() while one is held.
class LockstepFrontEnd final : public FtFrontEnd {
 public:
  bool data_ready() const override;
  Status read(RawGaugeSample& out) override;  // kEmpty when none

 private:
  friend class LockstepLink;
  RawGaugeSample queue_[kSampleQueue] = {};
  std::size_t head_ = 0, size_ = 0;       // visible to read()
};

// The SerialPort the board's SlcanBus uses: reads return the frame lines of the current tick,
// writes go straight to the link (so frame lines and tick answers stay in order).
class LockstepCanPort final : public SerialPort {
 public:
  std::size_t write(const std::uint8_t* data, std::size_t len) override;
  std::size_t read(std::uint8_t* out, std::size_t max) override;

 private:
  friend class LockstepLink;
  LockstepLink* link_ = nullptr;
  std::uint8_t bytes_[kFrameBytes] = {};
  std::size_t head_ = 0, size_ = 0;       // visible to read()
};

class LockstepLink {
 public:
  enum class Event : std::uint8_t { kNone, kCell, kTick, kEnd };

  // flash: the Storage F/f records program (nullptr: they are refused with E07). Not used by the
  // link after the Application is built (K or the first tick); the Application then owns it.
  explicit LockstepLink(SerialPort& link, Storage* flash = nullptr);
  LockstepLink(const LockstepLink&) = delete;
  LockstepLink& operator=(const LockstepLink&) = delete;

  // Reads at most kMaxBytesPerPoll bytes from the link and handles the complete lines among them,
  // stopping after the first K, @ or X line (the rest stays unread in the link). Returns that
  // event, or kNone. On kTick the clock has moved and this tick's frames and samples are visible.
  Event poll();
  // The payload of the last K line (the cell record text) and its length.
  const char* cell_text() const { return cell_; }
  std::size_t cell_length() const { return cell_len_; }
  // After the board ran every task that is due: writes the tick's answer (after everything the
  // SlcanBus wrote; call SlcanBus::service() first so its ring is empty). kFull if the link did
  // not take the whole line within its bounded retries.
  [[nodiscard]] Status answer_tick();
  [[nodiscard]] Status answer_end();
  // Reports a refused line (also counts it).
  void refuse(LockstepError e);

  const Clock& clock() const { return clock_; }
  FtFrontEnd& front_end() { return front_end_; }
  SerialPort& can_port() { return can_port_; }
  const LockstepCounters& counters() const { return counters_; }

 private:
  friend class LockstepCanPort;
  // Writes len bytes, retrying a link that takes nothing up to a fixed bound; returns bytes taken.
  std::size_t write_line(const char* line, std::size_t len);
  // One complete line (in line_, without its terminator; bel: it ended with BEL, not CR).
  Event handle_line(std::size_t len, bool bel);
  // Queues SLCAN bytes for the next tick, or refuses them (kFramesFull) when the CAN port's unread
  // bytes and the queued ones would exceed kFrameBytes.
  void hold_frame_line(const char* bytes, std::size_t n);
  // Holds a decoded sample for the next tick, or refuses it (kSamplesFull) when the queue is full.
  void hold_sample(const RawGaugeSample& s);
  // Moves the clock to time_us, then makes the queued samples and frame bytes visible.
  void tick(std::uint64_t time_us);
  // The F and f records (see the protocol above). O(chunk) each; the last chunk reads the whole
  // transfer back (O(length)).
  void open_flash(const char* line, std::size_t len);
  void program_flash(const char* line, std::size_t len);
  // Refuses with e and, when a transfer is open, erases every block its range touches.
  void abort_flash(LockstepError e);
  // K, the first tick or X: the flash is the Application's from now on; an open transfer is aborted.
  void close_flash();

  SerialPort& link_;
  Storage* flash_;
  bool flash_open_ = false;               // a transfer is open
  bool flash_closed_ = false;             // K, a tick or X came: F/f are refused from now on
  std::uint32_t flash_offset_ = 0, flash_length_ = 0, flash_crc_ = 0;
  std::uint32_t flash_done_ = 0;          // bytes of the open transfer programmed so far
  LockstepClock clock_;
  LockstepFrontEnd front_end_;
  LockstepCanPort can_port_;
  LockstepCounters counters_;
  char line_[kMaxLine] = {};
  std::size_t line_len_ = 0;
  bool discarding_ = false;               // inside an overlong line
  bool ticked_ = false;                   // a tick has happened (K is then refused, + allowed)
  bool sampled_ = false;                  // a sample was accepted (g is then allowed)
  std::uint32_t last_sequence_ = 0;       // the sequence number of the last accepted sample
  char cell_[kMaxLine] = {};
  std::size_t cell_len_ = 0;
  // Input of the next tick, held until its '@' (moved into the front end and the CAN port then).
  RawGaugeSample pending_samples_[kSampleQueue] = {};
  std::size_t pending_samples_size_ = 0;
  std::uint8_t pending_bytes_[kFrameBytes] = {};
  std::size_t pending_bytes_size_ = 0;
};

}  // namespace ftskill::lockstep
