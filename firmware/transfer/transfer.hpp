// firmware/transfer/transfer.hpp — the board's side of an image transfer over CAN: a bounded state
// machine that takes the robot's ROBOT_TRANSFER messages and answers with FT_TRANSFER messages
// (docs/can-protocol.md, "Images over CAN (v2)", is the protocol this implements). It knows no CAN
// identifier and no frame: the caller decodes and encodes (firmware/proto/messages.hpp).
//
// INTEGRATION (one owner, the cooperative scheduler; nothing here is re-entrant)
//
//   transfer::ImageTransfer images(sink, source, busy, transfer::TransferSettings{});
//   on every decoded ROBOT_TRANSFER:  images.on_robot(message, now_us);
//   every 1 ms:                       images.poll(now_us);
//                                     proto::FtTransfer a; while (images.take_answer(a)) { encode, send }
//
//   sink   (ImageSink): where a written image goes, byte by byte, and whether it may be applied
//          (the kind's owner: the record store, a RAM staging buffer, the configuration module).
//   source (ImageSource): what a read and the list see (the record store's images).
//   busy   (BusyPredicate): true while a strategy moves the robot; begin write and end write are
//          refused (reason busy) then, so nothing is ever applied during a motion.
//   An answer the caller cannot send is lost; the protocol recovers from a lost frame (the robot
//   asks "where am I", a read goes back to its last acknowledged offset), so take_answer() pops.
//
// WHAT IT DOES (W = write, R = read; "refused" is FT_TRANSFER refused with a reason and a detail)
//   - One transfer at a time. A begin write, begin read or list ends whatever was open (a write
//     without commit: sink.abort_image()), counted as `replaced`: a robot that restarted begins again.
//   - W begin: busy -> refused busy; sink.image_capacity(kind) == 0 -> unknown kind (detail: bit k set
//     for every kind k < 32 the sink takes); length 0 or above the capacity -> size (detail: the
//     capacity); then sink.begin_image() (its refusal: layout version, configuration, store full, not
//     authenticated) -> begin accepted (length field: the capacity).
//   - W segments: only the one that follows is taken (sequence = its number mod 128), written to
//     the sink and added to the CRC-32. Any other is dropped (counted) and the board acknowledges
//     the offset it expects: once when the gap is found, then again every 16 dropped segments,
//     until the robot resends from there (the transfer resumes, it does not restart). The board
//     acknowledges every 16 segments taken, when the last byte arrives and on "where am I". A
//     segment past the announced length -> refused size (detail: the length), write dropped.
//   - W end: busy -> refused busy, or fewer bytes than announced -> refused size (detail: bytes
//     received); both leave the write open (send the rest, or end again when still). A CRC-32
//     that differs from the board's -> refused CRC (detail: the board's CRC), write dropped;
//     otherwise sink.commit_image(crc) -> committed, or its refusal. Nothing is committed before the
//     length and the CRC are checked. After an accepted sink.begin_image(), exactly one of an accepted
//     sink.commit_image() or sink.abort_image() ends the write.
//   - R begin: source.open_image(kind) (its refusal: unknown kind, a kind never read back such as a key,
//     size 0 for no image) -> begin accepted (layout, length of the image), then poll() streams
//     data segments, at most 16 past the offset the robot acknowledged last. The robot
//     acknowledges with "where am I" carrying the next offset it expects: the window moves on and
//     sending goes on from that offset (a lost segment is sent again). An offset beyond the
//     furthest sent, or not on a segment boundary -> refused out of sequence (detail: the
//     furthest offset sent), read dropped; one behind the last acknowledged is ignored (counted). No acknowledgement for read_retry_us after the window was sent (or the
//     whole image): sending goes back to the offset acknowledged last (a lost acknowledgement or
//     a lost last segment costs one window). The robot acknowledging the whole image -> committed
//     (the image's CRC-32): the read is complete.
//   - List: for every image source.list_image(i) gives, a list entry (kind, layout, length) and a list
//     entry CRC, streamed by poll(), then a list entry of kind 0 whose length is the number listed.
//   - Where am I, end write or a segment with no transfer of that kind open -> refused out of
//     sequence, detail 0xFFFFFFFF (kNothingOpen); for segments only the first of a run is
//     answered, the rest are counted. Abort drops the transfer of that kind (no answer).
//   - Timeout: no frame from the robot for timeout_us while a transfer is open -> the transfer is
//     dropped and refused out of sequence, detail kNothingOpen (the robot begins again).
//
// WHY THE SINK AND THE SOURCE ANSWER A Verdict AND NOT A Status: a refusal goes to the robot with
// one of nine reasons and a detail word (the layout version the board takes, the bytes the store
// has left, ...), and only the kind's owner knows them. A Status has no words for "layout version"
// or "not authenticated", so a mapping would lose what the robot must be told.
//
// INVALID INPUTS: settings with timeout_us or read_retry_us 0 are a contract violation
// (FTSKILL_EXPECT). Every robot message is valid input (the decoder refused what is malformed);
// what does not fit the state is refused as above and counted (TransferCounters).
//
// COST (bounded per call; no heap, no recursion)
//   on_robot: O(1), at most two sink or source calls, a CRC-32 over at most 7 bytes; an unknown kind
//             asks sink.image_capacity() 32 times for the detail.
//   poll:     at most kOutboxCapacity - kReservedAnswers source.read_image() calls of 7 bytes (a read) or
//             source.list_image() calls (a list); O(1) otherwise.
//   Memory:   sizeof(ImageTransfer) = 424 B on the Cortex-M4: the outbox (kOutboxCapacity answers
//             of 32 B), the counters (84 B) and the state. Stack: at most 104 B of its own (begin
//             write; -fstack-usage, -Os) plus the sink's or the source's.
//   Code:     2.4 KiB at -Os (arm-none-eabi-g++ 12, -mcpu=cortex-m4 -mthumb), plus core's CRC-32
//             (its 1 KiB table is shared) and the two codecs in proto (1.5 KiB).
//   The sink's and the source's own costs are theirs: a sink that saves to flash in commit_image() can
//   take a sector erase (up to 2 s on the STM32F405); run it where that is allowed (the persist
//   task) or stage the image in RAM and save it from there.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/ring.hpp"
#include "proto/messages.hpp"

namespace ftskill::transfer {

using proto::TransferRefusal;

// The detail of an out-of-sequence refusal when no transfer of that kind is open (any more).
constexpr std::uint32_t kNothingOpen = 0xFFFFFFFFu;
// Segments the robot may send (a write) or the board sends (a read) past the last acknowledgement.
constexpr std::uint32_t kWindowSegments = 16;

// What a sink or a source answers: accepted, or refused with the reason (1..9; another value is a
// contract violation) and the detail the robot is told (docs/can-protocol.md lists what the detail
// holds for each reason).
struct [[nodiscard]] Verdict {
  bool accepted = true;
  TransferRefusal reason = TransferRefusal::kUnknownKind;  // when refused
  std::uint32_t detail = 0;
};
constexpr Verdict accept() { return Verdict{}; }
constexpr Verdict refuse(TransferRefusal reason, std::uint32_t detail = 0) { return Verdict{false, reason, detail}; }

// Where a written image goes. After an accepted begin_image() the engine calls write_image() for
// every byte in order, each once, then exactly one of commit_image() (length and CRC-32 checked) or
// abort_image(). (The methods' names are their own: the board's stack analysis resolves a virtual
// call by its method name, so a plain "write" would be charged as every other write of the image.)
class ImageSink {
 public:
  // The largest image of `kind` the board takes now (begin accepted announces it); 0 for a kind it
  // does not take. Called for every begin write; must not change state.
  virtual std::uint32_t image_capacity(std::uint8_t kind) const = 0;
  // A write of `length` bytes (1..image_capacity(kind)) of layout version `layout` begins. Refuse with
  // layout version (detail: the layout taken), configuration mismatch, store full (detail: bytes
  // the store takes) or not authenticated.
  virtual Verdict begin_image(std::uint8_t kind, std::uint16_t layout, std::uint32_t length) = 0;
  // n (1..7) bytes at offset. A refusal drops the write (the engine calls abort_image()).
  virtual Verdict write_image(std::uint32_t offset, const std::uint8_t* bytes, std::size_t n) = 0;
  // Every byte arrived and the CRC-32 over them is `crc`: the kind's own check (configuration
  // mismatch, ...), then apply and store. A refusal: nothing applied (the engine calls abort_image()).
  virtual Verdict commit_image(std::uint32_t crc) = 0;
  // The write ends without a commit: drop what arrived; the previous image stays.
  virtual void abort_image() = 0;

 protected:
  ~ImageSink() = default;
};

// One image the board holds, as the list and a read announce it.
struct ImageEntry {
  std::uint8_t kind = 0;
  std::uint16_t layout = 0;
  std::uint32_t length = 0;
  std::uint32_t crc = 0;  // CRC-32 (ISO-HDLC) of the image
};

// What a read and the list see.
class ImageSource {
 public:
  // The image of `kind`, for a read: accepted with its entry, or refused: unknown kind (detail: bit
  // k set for every kind k < 32 read back), also for a kind never read back such as a key; size,
  // detail 0, when the board holds none.
  virtual Verdict open_image(std::uint8_t kind, ImageEntry& entry) = 0;
  // n (1..7) bytes of the image opened last, at offset (< its length). A refusal drops the read.
  virtual Verdict read_image(std::uint32_t offset, std::uint8_t* out, std::size_t n) = 0;
  // The index-th image held (index 0, 1, ...), for the list; false past the last.
  virtual bool list_image(std::size_t index, ImageEntry& out) const = 0;

 protected:
  ~ImageSource() = default;
};

// True while a strategy moves the robot (the application knows; docs/architecture.md).
class BusyPredicate {
 public:
  virtual bool robot_moving() const = 0;

 protected:
  ~BusyPredicate() = default;
};

struct TransferSettings {
  std::uint32_t timeout_us = 1000000;    // an open transfer that hears nothing this long is dropped
  std::uint32_t read_retry_us = 100000;  // a read's window unacknowledged this long is sent again
};

struct TransferCounters {
  std::uint32_t writes_committed = 0;
  std::uint32_t reads_completed = 0;
  std::uint32_t lists = 0;
  std::uint32_t refused[proto::kTransferRefusalCount + 1] = {};  // per reason (index = code)
  std::uint32_t segments_dropped = 0;  // write segments out of order (a gap or a repeat)
  std::uint32_t stray_segments = 0;    // segments with no write open
  std::uint32_t stale_acks = 0;        // read acknowledgements behind the last one
  std::uint32_t read_resends = 0;      // a read went back to an earlier offset
  std::uint32_t timeouts = 0;
  std::uint32_t aborts = 0;            // the robot's abort (of an open transfer or of nothing)
  std::uint32_t replaced = 0;          // an open transfer ended by a new begin or list
  std::uint32_t answers_dropped = 0;   // the outbox was full
};

enum class TransferState : std::uint8_t { kIdle, kWriting, kReading, kListing };

class ImageTransfer {
 public:
  static constexpr std::size_t kOutboxCapacity = 8;
  static constexpr std::size_t kReservedAnswers = 2;  // a read or a list leaves these for answers

  ImageTransfer(ImageSink& sink, ImageSource& source, const BusyPredicate& busy, const TransferSettings& settings = {});
  ImageTransfer(const ImageTransfer&) = delete;
  ImageTransfer& operator=(const ImageTransfer&) = delete;

  // One message from the robot, at now_us (a monotonic clock, as BoardLink's). Its answer, if
  // any, is queued.
  void on_robot(const proto::RobotTransfer& m, std::uint64_t now_us);
  // Timeouts, and the segments of a read or the entries of a list as the outbox has room.
  void poll(std::uint64_t now_us);
  // The oldest queued answer; false when there is none.
  [[nodiscard]] bool take_answer(proto::FtTransfer& out) { return outbox_.pop(out); }

  TransferState state() const { return state_; }
  std::uint8_t kind() const { return kind_; }      // of the open transfer
  std::uint32_t offset() const { return offset_; }  // write: bytes taken; read: acknowledged
  const TransferCounters& counters() const { return counters_; }

 private:
  void begin_write(const proto::RobotTransfer& m, std::uint64_t now_us);
  void end_write(const proto::RobotTransfer& m, std::uint64_t now_us);
  void segment(const proto::RobotTransfer& m, std::uint64_t now_us);
  void begin_read(const proto::RobotTransfer& m, std::uint64_t now_us);
  void read_acknowledged(std::uint32_t offset, std::uint64_t now_us);
  void where_am_i(const proto::RobotTransfer& m, std::uint64_t now_us);
  void abort(const proto::RobotTransfer& m);
  void stream_read(std::uint64_t now_us);
  void stream_list();
  bool open(std::uint8_t kind, TransferState s) const { return state_ == s && kind_ == kind; }
  std::uint32_t kinds_taken() const;
  std::uint32_t window_end() const;

  void close();            // back to idle; a write without commit aborts the sink
  void drop(Verdict why);  // refuse for the open transfer's kind, then close
  void acknowledge();
  void answer(const proto::FtTransfer& a);
  void answer_refused(std::uint8_t kind, Verdict why);

  ImageSink& sink_;
  ImageSource& source_;
  const BusyPredicate& busy_;
  TransferSettings settings_;
  Ring<proto::FtTransfer, kOutboxCapacity> outbox_;
  TransferCounters counters_{};

  TransferState state_ = TransferState::kIdle;
  std::uint8_t kind_ = 0;
  bool stray_answered_ = false;  // a run of stray segments is answered once
  bool in_gap_ = false;          // write: dropping segments until the expected one comes
  std::uint16_t layout_ = 0;
  std::uint32_t length_ = 0;
  std::uint32_t offset_ = 0;     // write: next byte expected; read: acknowledged by the robot
  std::uint32_t sent_ = 0;       // read: next byte to send
  std::uint32_t high_ = 0;       // read: the furthest byte sent so far (a go-back sends below it)
  std::uint32_t crc_ = 0;        // write: running CRC-32 register; read: the image's CRC-32
  std::uint32_t since_ack_ = 0;  // write: segments taken (or dropped in a gap) since the last ack
  std::uint32_t listed_ = 0;     // list: entries sent
  std::uint64_t heard_us_ = 0;   // the robot's last frame for the open transfer
  std::uint64_t sent_us_ = 0;    // read: the last segment sent or acknowledgement heard
};

}  // namespace ftskill::transfer
