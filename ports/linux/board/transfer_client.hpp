// ports/linux/board/transfer_client.hpp — the robot's side of an image transfer over CAN
// (docs/can-protocol.md, "Images over CAN (v2)"; the board's side is firmware/transfer). Host only.
// docs/board-tool.md describes what it does on the bus; `ftskill board` is its user.
//
//   board::CanTransferPort port(can->bus(), node_id, [&] { can->service(); });
//   board::TransferClient client(port, clock, board::ClientSettings{});
//   board::Outcome r = client.write(kind, layout, bytes.data(), bytes.size());
//   if (!r.ok()) print r.message;   // "refused: size — the board takes at most 4096 bytes of kind 1 (kb)"
//   r = client.read(kind, image);    // image.bytes, image.layout; the board's CRC-32 checked
//   r = client.list(entries);
//
// WRITE: begin write; the board's begin accepted (or refusal). Segments of 7 bytes in order, at
//   most 16 (transfer::kWindowSegments) past the last acknowledged offset, then it waits for the
//   next acknowledgement. An acknowledgement short of what was sent (the board found a gap) makes
//   it resend from that offset; no acknowledgement for answer_timeout_us makes it send "where am
//   I" (the board answers with the offset it expects). When the board acknowledges the whole
//   length: end write with the CRC-32 (ISO-HDLC) of the image, then committed (or refusal). An end
//   write refused busy is sent again every busy_retry_us (at most busy_retries times); refused
//   size (bytes missing) resends from the board's count. An end write whose answer was lost is
//   sent again; if the board says nothing is open any more, the list tells whether the image
//   arrived (the kind's entry with this length and CRC): then the write is committed.
// READ: begin read; begin accepted gives the length and layout. Every segment in order is kept;
//   the client acknowledges with "where am I" (the next offset it expects) every 16 segments it
//   took, at the last byte, and once for a run of segments that are not the expected one (a gap, or
//   the board's resend of a window it already has), then again every 16 of the run. No segment for answer_timeout_us: the
//   acknowledgement is sent again. The board's committed CRC-32 is compared with the client's own
//   over the bytes it got; when that answer was lost (the board then says no read is open), the
//   list's entry of the kind stands in for it.
// LIST: list; entries and their CRCs until the terminator, whose count must match.
// BOUNDS: every wait for the board is answer_timeout_us; a step that heard nothing after
//   max_retries asks (begin, where am I, end, list) fails with Failure::kTimeout, and so does a
//   write or a read that made no progress for (max_retries + 2) x answer_timeout_us whatever the
//   board keeps sending (stale answers, segments it never gets right). A transfer never hangs.
// Every refusal reaches the caller with its reason and detail, and a message made by
//   describe_refusal() (board/image_kinds.hpp).
// Cost: a transfer of n bytes sends about n/7 frames plus one per 16; memory is the image itself.
// Not thread-safe: one caller. The port decides how time passes (TransferPort::wait).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "board/image_kinds.hpp"
#include "platform/clock.hpp"
#include "proto/messages.hpp"

namespace ftskill::board {

// How the client reaches the board: one robot message out, one board message in, and a way to
// let time pass when it has nothing to do. The CAN adapter is CanTransferPort; the tests put the
// board's engine itself behind one.
class TransferPort {
 public:
  virtual ~TransferPort() = default;
  // Queue one message; false when it cannot be sent now (a full transmit queue): try again later.
  virtual bool send(const proto::RobotTransfer& m) = 0;
  // The oldest FT_TRANSFER message received for this board, if any. Never blocks.
  virtual bool receive(proto::FtTransfer& out) = 0;
  // Nothing to do until the board answers: let a little time pass (a real port sleeps a fraction
  // of a millisecond and services its transport).
  virtual void wait() = 0;
};

struct ClientSettings {
  std::uint32_t answer_timeout_us = 200000;  // wait this long for an answer before asking again
  std::uint32_t max_retries = 5;             // asks without an answer before giving up (timeout)
  std::uint32_t busy_retry_us = 250000;      // an end write refused busy is sent again after this
  std::uint32_t busy_retries = 40;           // ... at most this often (10 s by default)
};

enum class Failure : std::uint8_t {
  kNone,
  kRefused,      // the board refused: reason and detail say why
  kTimeout,      // the board did not answer (max_retries asks)
  kCrcMismatch,  // read: the board's CRC-32 differs from the bytes received
  kProtocol,     // the board answered what the protocol does not allow (a list whose count is wrong, ...)
  kTransport,    // a message could not be sent for answer_timeout_us
  kBadRequest,   // the caller's request cannot be sent (an empty image, one above 4 GiB)
};
const char* to_string(Failure f);

struct Outcome {
  Failure failure = Failure::kNone;
  proto::TransferRefusal reason = proto::TransferRefusal::kUnknownKind;  // kRefused
  std::uint32_t detail = 0;                                             // kRefused
  Step step = Step::kBeginWrite;                                        // kRefused: what it answered
  std::string message;  // one line for the user ("refused: size — ..."); empty when ok
  bool ok() const { return failure == Failure::kNone; }
};

struct Image {
  std::uint16_t layout = 0;
  std::uint32_t crc = 0;  // the board's CRC-32, equal to the client's over bytes
  std::vector<std::uint8_t> bytes;
};

struct ListedImage {
  std::uint8_t kind = 0;
  std::uint16_t layout = 0;
  std::uint32_t length = 0;
  std::uint32_t crc = 0;
};

// What the client did, for a log line and for tests.
struct ClientCounters {
  std::uint32_t frames_sent = 0;
  std::uint32_t segments_sent = 0;    // write: data segments, resends included
  std::uint32_t segments_resent = 0;  // write: segments sent again (from an acknowledged offset)
  std::uint32_t segments_taken = 0;   // read: segments kept
  std::uint32_t segments_ignored = 0; // read: segments not the expected one (a gap or a repeat)
  std::uint32_t where_am_i = 0;       // sent: write questions and read acknowledgements
  std::uint32_t retries = 0;          // asks sent again after answer_timeout_us
  std::uint32_t stale_answers = 0;    // answers of another kind, a repeat, or behind what is known
};

class TransferClient {
 public:
  TransferClient(TransferPort& port, const Clock& clock, const ClientSettings& settings = {});

  // Writes image[0 .. n) as `kind`, layout version `layout`; ok() once the board committed it.
  Outcome write(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* image, std::size_t n);
  // Reads the board's image of `kind` into out (cleared first); ok() when every byte arrived and
  // the board's CRC-32 matches.
  Outcome read(std::uint8_t kind, Image& out);
  // The images the board holds (out cleared first).
  Outcome list(std::vector<ListedImage>& out);

  const ClientCounters& counters() const { return counters_; }

 private:
  bool send(const proto::RobotTransfer& m, Outcome& failed);
  bool ask(const proto::RobotTransfer& m, Outcome& failed);  // send, counted as a where am I / retry
  bool await(proto::FtTransfer& a, std::uint64_t deadline_us);
  void pause(std::uint64_t us);  // wait() for us, answers dropped
  Outcome begin(const proto::RobotTransfer& m, Step step, proto::FtTransfer& accepted);
  Outcome timeout(const char* what, std::uint8_t kind) const;
  bool confirm_by_list(std::uint8_t kind, std::uint32_t length, std::uint32_t crc);

  TransferPort& port_;
  const Clock& clock_;
  ClientSettings settings_;
  ClientCounters counters_{};
};

}  // namespace ftskill::board
