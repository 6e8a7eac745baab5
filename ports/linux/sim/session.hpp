// ports/linux/sim/session.hpp — a board's session: everything the board took in from the simulated
// cell (robot frames, raw gauge samples) with the board time it took them, and what it sent; to
// be played into another board (the QEMU image, the host build) by `ftskill replay-session`.
//
// File (text, one record a line, '\n' separated): exactly the lines a LockstepHost would send
// (drivers/lockstep/lockstep.hpp, without their '\r'), plus the frames the recording board sent:
//   # ...                 comment (the first line says what wrote it)
//   F.. f..               the board's flash before it booted (a flashed KB: `ftskill sim --kb FILE`):
//                         F/f transfers as LockstepHost::flash sends them; optional, before K
//   K<cell record>        once, first after the flash
//   t.. T.. r.. R..       a robot frame the board received in the next tick (SLCAN line)
//   G<..> or g<..>        a raw gauge sample the board read in the next tick (g: the short form,
//                         its sequence the previous sample's + 1; the first sample is always G)
//   @<time_us:16> or +    the tick: the board ran at time_us (+: 1000 us after the tick above;
//                         the first tick is always @)
//   = TIME_US ID#DATA     a frame the board sent in the tick just above (format_board_frame)
//   X                     end of the session
// A frame or sample is recorded in the tick in which the board READ it (so a replay board sees
// it exactly when the recording board did), not when the robot sent it. A tick in which the board
// ran no task, took nothing in and sent nothing (the half-millisecond ticks of the 0.5 ms physics
// step) is left out: its scheduler releases are all later, so it changes nothing that the board
// sends, and QEMU's one-byte USART makes every line of the link count (docs/experiments.md).
//
// SessionRecorder writes a file as the simulation runs; RecordingFrontEnd and RecordingCanBus
// are the seams (they wrap the board's FtFrontEnd and CanBus and tell the recorder what passed).
// read_session() parses a file back, the long-only files written before g and + existed as well.
// The recorder writes the short forms wherever a LockstepHost would (drivers/lockstep/lockstep.hpp).
// Host only; errors are std::runtime_error naming the file.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "app/cell_config.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "sim/lockstep_host.hpp"

namespace ftskill::sim {

class SessionRecorder {
 public:
  // Creates (truncates) path and writes the header, the flash the board boots from (the storage's
  // whole contents, 0xFF = erased: F/f lines of its programmed runs; nothing for an erased or
  // empty one) and the K line. Throws when it cannot write.
  SessionRecorder(const std::string& path, const CellParameters& cell, const std::string& comment,
                  const std::vector<std::uint8_t>& flash = {});
  ~SessionRecorder();
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  void frame_in(const CanFrame& frame);         // the board received it in the current tick
  void sample_in(const RawGaugeSample& sample);  // the board read it in the current tick
  void frame_out(const CanFrame& frame);        // the board sent it in the current tick
  // The board ran its tasks at time_us: writes the tick's inputs, "@", its outputs. idle: no task
  // ran; then a tick without inputs and outputs is left out (counted in idle_ticks()).
  void end_tick(std::uint64_t time_us, bool idle = false);
  // Writes X and closes (also done by the destructor). Throws when the file could not be written.
  void finish();

  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t idle_ticks() const { return idle_ticks_; }

 private:
  std::ofstream out_;
  std::string path_;
  std::string inputs_;
  std::vector<CanFrame> outputs_;
  std::uint64_t ticks_ = 0;
  std::uint64_t idle_ticks_ = 0;
  bool finished_ = false;
  bool sampled_ = false;              // a sample was written (g may follow)
  std::uint32_t last_sequence_ = 0;
  std::uint64_t last_tick_us_ = 0;    // of the last tick written (+ may follow from the second on)
};

class RecordingFrontEnd final : public FtFrontEnd {
 public:
  RecordingFrontEnd(FtFrontEnd& inner, SessionRecorder& recorder) : inner_(inner), recorder_(recorder) {}
  bool data_ready() const override { return inner_.data_ready(); }
  Status read(RawGaugeSample& out) override;

 private:
  FtFrontEnd& inner_;
  SessionRecorder& recorder_;
};

class RecordingCanBus final : public CanBus {
 public:
  RecordingCanBus(CanBus& inner, SessionRecorder& recorder) : inner_(inner), recorder_(recorder) {}
  CanSendResult send(const CanFrame& frame) override;
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return inner_.counters(); }
  bool bus_off() const override { return inner_.bus_off(); }

 private:
  CanBus& inner_;
  SessionRecorder& recorder_;
};

// One parsed session.
struct SessionTick {
  std::uint64_t time_us = 0;          // a + tick's time is worked out here
  std::vector<std::string> lines;    // K (first tick only), frame, G and g lines, without '\r'
  std::vector<CanFrame> recorded;    // '=' records: what the recording board sent
};
struct Session {
  std::vector<FlashRun> flash;       // F/f transfers (length and CRC-32 checked) to flash before K
  std::vector<SessionTick> ticks;
  bool ended = false;                // an X line closed it
};
// Throws std::runtime_error "FILE:LINE: ..." for a malformed file.
Session read_session(const std::string& path);

}  // namespace ftskill::sim
