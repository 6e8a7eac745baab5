#include "board/transfer_client.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "core/crc.hpp"
#include "transfer/transfer.hpp"

namespace ftskill::board {
namespace {

using proto::FtTransfer;
using proto::FtTransferCommand;
using proto::kSegmentBytes;
using proto::RobotTransfer;
using proto::RobotTransferCommand;
using proto::TransferRefusal;

constexpr std::uint32_t kWindowBytes = transfer::kWindowSegments * kSegmentBytes;
constexpr std::uint32_t kNoOffset = std::numeric_limits<std::uint32_t>::max();

RobotTransfer make(RobotTransferCommand c, std::uint8_t kind) {
  RobotTransfer m{};
  m.command = c;
  m.kind = kind;
  return m;
}

RobotTransfer where_am_i(std::uint8_t kind, std::uint32_t offset) {
  RobotTransfer m = make(RobotTransferCommand::kWhereAmI, kind);
  m.offset = offset;
  return m;
}

std::uint32_t segment_length(std::uint32_t offset, std::uint32_t length) {
  return std::min<std::uint32_t>(static_cast<std::uint32_t>(kSegmentBytes), length - offset);
}

Outcome failed(Failure f, std::string message) {
  Outcome o;
  o.failure = f;
  o.message = std::move(message);
  return o;
}

// A refusal for `kind`: the board names kind 0 when it answers segments with no write open.
Outcome refused(const FtTransfer& a, Step step, std::uint8_t kind, std::uint32_t ours) {
  Outcome o;
  o.failure = Failure::kRefused;
  o.reason = a.reason;
  o.detail = a.detail;
  o.step = step;
  o.message = describe_refusal(a.reason, a.detail, kind, step, ours);
  return o;
}

// An answer that belongs to the transfer of `kind`: its own, or the stray-segment refusal (kind 0).
bool of_kind(const FtTransfer& a, std::uint8_t kind) {
  return a.kind == kind || (a.command == FtTransferCommand::kRefused && a.kind == 0);
}

}  // namespace

const char* to_string(Failure f) {
  switch (f) {
    case Failure::kNone: return "ok";
    case Failure::kRefused: return "refused";
    case Failure::kTimeout: return "timeout";
    case Failure::kCrcMismatch: return "CRC mismatch";
    case Failure::kProtocol: return "protocol error";
    case Failure::kTransport: return "transport error";
    case Failure::kBadRequest: return "bad request";
  }
  return "invalid";
}

TransferClient::TransferClient(TransferPort& port, const Clock& clock, const ClientSettings& settings)
    : port_(port), clock_(clock), settings_(settings) {
  if (settings_.answer_timeout_us == 0) settings_.answer_timeout_us = 1;
}

// ---- the port -----------------------------------------------------------------------------------

bool TransferClient::send(const RobotTransfer& m, Outcome& out) {
  const std::uint64_t deadline = clock_.now_us() + settings_.answer_timeout_us;
  while (!port_.send(m)) {
    if (clock_.now_us() >= deadline) {
      out = failed(Failure::kTransport, "cannot send to the board: the transmit queue stayed full for " +
                                            std::to_string(settings_.answer_timeout_us / 1000) + " ms");
      return false;
    }
    port_.wait();
  }
  ++counters_.frames_sent;
  return true;
}

bool TransferClient::ask(const RobotTransfer& m, Outcome& out) {
  if (m.command == RobotTransferCommand::kWhereAmI) ++counters_.where_am_i;
  return send(m, out);
}

// The deadline is checked first: answers that keep coming (stale ones, another tool's) do not
// stretch a wait past it.
bool TransferClient::await(FtTransfer& a, std::uint64_t deadline_us) {
  for (;;) {
    if (clock_.now_us() >= deadline_us) return false;
    if (port_.receive(a)) return true;
    port_.wait();
  }
}

void TransferClient::pause(std::uint64_t us) {
  const std::uint64_t until = clock_.now_us() + us;
  FtTransfer a{};
  while (clock_.now_us() < until) {
    while (port_.receive(a)) ++counters_.stale_answers;
    port_.wait();
  }
}

Outcome TransferClient::timeout(const char* what, std::uint8_t kind) const {
  return failed(Failure::kTimeout, std::string("timeout: the board did not answer ") + what + " of " +
                                       kind_label(kind) + " (" + std::to_string(settings_.max_retries + 1) +
                                       " tries, " + std::to_string(settings_.answer_timeout_us / 1000) +
                                       " ms each)");
}

// Begin write or begin read: sent again while unanswered; the board's begin accepted, or its refusal.
Outcome TransferClient::begin(const RobotTransfer& m, Step step, FtTransfer& accepted) {
  const char* what = step == Step::kBeginWrite ? "begin write" : "begin read";
  const std::uint32_t ours = step == Step::kBeginWrite ? m.layout : 0;
  for (std::uint32_t attempt = 0; attempt <= settings_.max_retries; ++attempt) {
    Outcome o;
    if (attempt > 0) ++counters_.retries;
    if (!send(m, o)) return o;
    const std::uint64_t deadline = clock_.now_us() + settings_.answer_timeout_us;
    FtTransfer a{};
    while (await(a, deadline)) {
      if (a.kind == m.kind && a.command == FtTransferCommand::kRefused) return refused(a, step, m.kind, ours);
      if (a.kind == m.kind && a.command == FtTransferCommand::kBeginAccepted) {
        accepted = a;
        return Outcome{};
      }
      ++counters_.stale_answers;
    }
  }
  return timeout(what, m.kind);
}

// ---- write --------------------------------------------------------------------------------------

Outcome TransferClient::write(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* image, std::size_t n) {
  if (n == 0) return failed(Failure::kBadRequest, "an empty image cannot be written (the board refuses length 0)");
  if (n > std::numeric_limits<std::uint32_t>::max() - kSegmentBytes) {
    return failed(Failure::kBadRequest, "an image above 4 GiB cannot be written");
  }
  const auto length = static_cast<std::uint32_t>(n);
  const std::uint32_t crc = crc32(image, n);

  RobotTransfer b = make(RobotTransferCommand::kBeginWrite, kind);
  b.layout = layout;
  b.length = length;
  FtTransfer accepted{};
  Outcome o = begin(b, Step::kBeginWrite, accepted);
  if (!o.ok()) return o;

  std::uint32_t acked = 0;            // the board has every byte below this
  std::uint32_t next = 0;             // the next byte to send
  std::uint32_t high = 0;             // the furthest byte sent (a resend goes below it)
  std::uint32_t rewound_at = kNoOffset;  // a gap's acknowledgement acted on (a repeat of it is not)
  std::uint32_t silent = 0;           // asks without an answer
  std::uint32_t ends = 0;             // end writes sent
  std::uint32_t busy = 0;             // end writes refused busy
  std::uint32_t short_ends = 0;       // end writes refused size (bytes missing)
  bool ending = false;                // every byte acknowledged: end write sent, its answer awaited
  // No progress for this long fails, whatever the board keeps answering.
  const std::uint64_t stall_us = static_cast<std::uint64_t>(settings_.max_retries + 2) * settings_.answer_timeout_us;
  std::uint64_t progress_us = clock_.now_us();

  for (;;) {
    if (!ending) {
      const std::uint32_t window_end = std::min<std::uint64_t>(length, static_cast<std::uint64_t>(acked) + kWindowBytes);
      while (next < window_end) {
        RobotTransfer d = make(RobotTransferCommand::kData, 0);
        d.sequence = proto::segment_sequence(next / kSegmentBytes);
        const std::uint32_t k = segment_length(next, length);
        std::memcpy(d.data, image + next, k);
        if (!send(d, o)) return o;
        ++counters_.segments_sent;
        if (next < high) ++counters_.segments_resent;
        next += k;
        high = std::max(high, next);
      }
    }
    if (clock_.now_us() - progress_us >= stall_us) {
      return timeout(ending ? "end write" : "the segments", kind);
    }

    FtTransfer a{};
    if (!await(a, clock_.now_us() + settings_.answer_timeout_us)) {
      if (++silent > settings_.max_retries) return timeout(ending ? "end write" : "where am I", kind);
      ++counters_.retries;
      if (ending) {
        RobotTransfer e = make(RobotTransferCommand::kEndWrite, kind);
        e.crc = crc;
        if (!send(e, o)) return o;
        ++ends;
      } else {
        if (!ask(where_am_i(kind, 0), o)) return o;
        rewound_at = kNoOffset;  // its answer may repeat the offset: act on it
      }
      continue;
    }
    if (!of_kind(a, kind)) {
      ++counters_.stale_answers;
      continue;
    }
    switch (a.command) {
      case FtTransferCommand::kAcknowledgement: {
        if (a.offset < acked || a.offset > high || (a.offset % kSegmentBytes != 0 && a.offset != length)) {
          ++counters_.stale_answers;  // behind what is known (a late or repeated one), or not ours
          break;
        }
        silent = 0;
        if (a.offset > acked) {
          acked = a.offset;
          progress_us = clock_.now_us();
        }
        if (acked == length) {
          if (!ending) {
            ending = true;
            RobotTransfer e = make(RobotTransferCommand::kEndWrite, kind);
            e.crc = crc;
            if (!send(e, o)) return o;
            ++ends;
          } else {
            ++counters_.stale_answers;
          }
          break;
        }
        if (next > a.offset && rewound_at != a.offset) {
          next = a.offset;  // the board found a gap there: resend from it
          rewound_at = a.offset;
        }
        break;
      }
      case FtTransferCommand::kCommitted:
        if (!ending) {
          ++counters_.stale_answers;
          break;
        }
        if (a.crc != crc) {
          return failed(Failure::kProtocol, "the board committed CRC-32 " + hex32(a.crc) + ", not the image's " + hex32(crc));
        }
        return Outcome{};
      case FtTransferCommand::kRefused: {
        if (!ending) return refused(a, Step::kSegment, kind, crc);
        silent = 0;
        if (a.reason == TransferRefusal::kBusy && ++busy <= settings_.busy_retries) {
          pause(settings_.busy_retry_us);  // the write stays open: end again once the robot is still
          RobotTransfer e = make(RobotTransferCommand::kEndWrite, kind);
          e.crc = crc;
          if (!send(e, o)) return o;
          ++ends;
          progress_us = clock_.now_us();
          break;
        }
        if (a.reason == TransferRefusal::kSize && a.detail < length && ++short_ends <= settings_.max_retries) {
          // Bytes missing: the board says how many it has; send the rest from there.
          acked = a.detail - a.detail % kSegmentBytes;
          next = acked;
          rewound_at = kNoOffset;
          ending = false;
          break;
        }
        if (a.reason == TransferRefusal::kOutOfSequence && a.detail == transfer::kNothingOpen && ends > 1 &&
            confirm_by_list(kind, length, crc)) {
          return Outcome{};  // the first end write was committed, its answer lost
        }
        return refused(a, Step::kEndWrite, kind, crc);
      }
      default: ++counters_.stale_answers; break;
    }
  }
}

bool TransferClient::confirm_by_list(std::uint8_t kind, std::uint32_t length, std::uint32_t crc) {
  std::vector<ListedImage> images;
  if (!list(images).ok()) return false;
  return std::any_of(images.begin(), images.end(), [&](const ListedImage& e) {
    return e.kind == kind && e.length == length && e.crc == crc;
  });
}

// ---- read ---------------------------------------------------------------------------------------

Outcome TransferClient::read(std::uint8_t kind, Image& out) {
  out = Image{};
  FtTransfer accepted{};
  Outcome o = begin(make(RobotTransferCommand::kBeginRead, kind), Step::kBeginRead, accepted);
  if (!o.ok()) return o;
  const std::uint32_t length = accepted.length;
  out.layout = accepted.layout;
  out.bytes.reserve(length);

  std::uint32_t offset = 0;     // the next byte expected
  std::uint32_t since_ack = 0;  // segments taken (or, in a gap, ignored) since the last acknowledgement
  std::uint32_t silent = 0;
  bool in_gap = false;          // a run of unexpected segments, acknowledged once
  const std::uint64_t stall_us = static_cast<std::uint64_t>(settings_.max_retries + 2) * settings_.answer_timeout_us;
  std::uint64_t progress_us = clock_.now_us();
  for (;;) {
    if (clock_.now_us() - progress_us >= stall_us) return timeout("the read", kind);
    FtTransfer a{};
    if (!await(a, clock_.now_us() + settings_.answer_timeout_us)) {
      if (++silent > settings_.max_retries) return timeout("the read", kind);
      ++counters_.retries;
      if (!ask(where_am_i(kind, offset), o)) return o;
      continue;
    }
    if (a.command == FtTransferCommand::kData) {
      if (offset < length && a.sequence == proto::segment_sequence(offset / kSegmentBytes)) {
        const std::uint32_t k = segment_length(offset, length);
        out.bytes.insert(out.bytes.end(), a.data, a.data + k);
        offset += k;
        ++counters_.segments_taken;
        progress_us = clock_.now_us();
        silent = 0;
        if (in_gap) since_ack = 0;
        in_gap = false;
        if (++since_ack >= transfer::kWindowSegments || offset == length) {
          since_ack = 0;
          if (!ask(where_am_i(kind, offset), o)) return o;
        }
      } else {
        // Not the one expected: say where to go on from, once, then again every window's worth
        // (as the board does for a write), so a board that keeps resending hears the robot.
        ++counters_.segments_ignored;
        if (!in_gap || ++since_ack >= transfer::kWindowSegments) {
          in_gap = true;
          since_ack = 0;
          if (!ask(where_am_i(kind, offset), o)) return o;
        }
      }
      continue;
    }
    if (!of_kind(a, kind)) {
      ++counters_.stale_answers;
      continue;
    }
    if (a.command == FtTransferCommand::kRefused) {
      const std::uint32_t mine = crc32(out.bytes.data(), out.bytes.size());
      if (offset == length && a.reason == TransferRefusal::kOutOfSequence && a.detail == transfer::kNothingOpen &&
          confirm_by_list(kind, length, mine)) {
        out.crc = mine;  // the board completed the read, its committed answer was lost
        return Outcome{};
      }
      return refused(a, Step::kRead, kind, 0);
    }
    if (a.command != FtTransferCommand::kCommitted || offset != length) {
      ++counters_.stale_answers;  // a repeated begin accepted, or a commit before the end (not the board's)
      continue;
    }
    const std::uint32_t mine = crc32(out.bytes.data(), out.bytes.size());
    out.crc = a.crc;
    if (a.crc != mine) {
      return failed(Failure::kCrcMismatch, "CRC mismatch: the board's image of " + kind_label(kind) +
                                               " has CRC-32 " + hex32(a.crc) + ", the bytes received " + hex32(mine));
    }
    return Outcome{};
  }
}

// ---- list ---------------------------------------------------------------------------------------

Outcome TransferClient::list(std::vector<ListedImage>& out) {
  for (std::uint32_t attempt = 0; attempt <= settings_.max_retries; ++attempt) {
    out.clear();
    Outcome o;
    if (attempt > 0) ++counters_.retries;
    if (!send(make(RobotTransferCommand::kList, 0), o)) return o;
    std::vector<bool> has_crc;
    FtTransfer a{};
    std::uint64_t deadline = clock_.now_us() + settings_.answer_timeout_us;  // moved on by each entry
    while (await(a, deadline)) {
      if (a.command == FtTransferCommand::kListEntry && a.kind != 0) {
        out.push_back(ListedImage{a.kind, a.layout, a.length, 0});
        has_crc.push_back(false);
        deadline = clock_.now_us() + settings_.answer_timeout_us;
      } else if (a.command == FtTransferCommand::kListEntryCrc && !out.empty() && out.back().kind == a.kind &&
                 !has_crc.back()) {
        out.back().crc = a.crc;
        has_crc.back() = true;
        deadline = clock_.now_us() + settings_.answer_timeout_us;
      } else if (a.command == FtTransferCommand::kListEntry) {
        const bool complete = std::all_of(has_crc.begin(), has_crc.end(), [](bool b) { return b; });
        if (a.length == out.size() && complete) return Outcome{};
        break;  // an entry or its CRC was lost: ask again
      } else {
        ++counters_.stale_answers;
      }
    }
  }
  out.clear();
  return failed(Failure::kTimeout, "timeout: the board did not answer list completely (" +
                                       std::to_string(settings_.max_retries + 1) + " tries, " +
                                       std::to_string(settings_.answer_timeout_us / 1000) + " ms each)");
}

}  // namespace ftskill::board
