#include "transfer/transfer.hpp"

#include "core/contract.hpp"
#include "core/crc.hpp"

namespace ftskill::transfer {
namespace {

using proto::FtTransfer;
using proto::FtTransferCommand;
using proto::kSegmentBytes;
using proto::RobotTransfer;
using proto::RobotTransferCommand;

constexpr std::uint32_t kCrcInit = 0xFFFFFFFFu;  // CRC-32/ISO-HDLC register start and final XOR
constexpr std::uint8_t kKindsInDetail = 32;      // kinds an unknown-kind detail can name

FtTransfer make(FtTransferCommand command, std::uint8_t kind) {
  FtTransfer a{};
  a.command = command;
  a.kind = kind;
  return a;
}

std::uint32_t segment_bytes(std::uint32_t offset, std::uint32_t length) {
  const std::uint32_t left = length - offset;
  return left < kSegmentBytes ? left : static_cast<std::uint32_t>(kSegmentBytes);
}

bool elapsed(std::uint64_t now_us, std::uint64_t since_us, std::uint32_t period_us) {
  return now_us >= since_us && now_us - since_us >= period_us;
}

}  // namespace

ImageTransfer::ImageTransfer(ImageSink& sink, ImageSource& source, const BusyPredicate& busy,
                             const TransferSettings& settings)
    : sink_(sink), source_(source), busy_(busy), settings_(settings) {
  FTSKILL_EXPECT(settings.timeout_us > 0 && settings.read_retry_us > 0);
}

void ImageTransfer::on_robot(const RobotTransfer& m, std::uint64_t now_us) {
  if (m.command != RobotTransferCommand::kData) stray_answered_ = false;
  switch (m.command) {
    case RobotTransferCommand::kBeginWrite: begin_write(m, now_us); break;
    case RobotTransferCommand::kEndWrite: end_write(m, now_us); break;
    case RobotTransferCommand::kAbort: abort(m); break;
    case RobotTransferCommand::kBeginRead: begin_read(m, now_us); break;
    case RobotTransferCommand::kList:
      if (state_ != TransferState::kIdle) ++counters_.replaced;
      close();
      state_ = TransferState::kListing;
      listed_ = 0;
      ++counters_.lists;
      break;
    case RobotTransferCommand::kWhereAmI: where_am_i(m, now_us); break;
    case RobotTransferCommand::kData: segment(m, now_us); break;
  }
}

void ImageTransfer::poll(std::uint64_t now_us) {
  const bool waiting = state_ == TransferState::kWriting || state_ == TransferState::kReading;
  if (waiting && elapsed(now_us, heard_us_, settings_.timeout_us)) {
    ++counters_.timeouts;
    drop(refuse(TransferRefusal::kOutOfSequence, kNothingOpen));
    return;
  }
  if (state_ == TransferState::kReading) stream_read(now_us);
  if (state_ == TransferState::kListing) stream_list();
}

// ---- write --------------------------------------------------------------------------------------

void ImageTransfer::begin_write(const RobotTransfer& m, std::uint64_t now_us) {
  if (state_ != TransferState::kIdle) ++counters_.replaced;
  close();
  if (busy_.robot_moving()) return answer_refused(m.kind, refuse(TransferRefusal::kBusy));
  const std::uint32_t capacity = sink_.image_capacity(m.kind);
  if (capacity == 0) return answer_refused(m.kind, refuse(TransferRefusal::kUnknownKind, kinds_taken()));
  if (m.length == 0 || m.length > capacity) return answer_refused(m.kind, refuse(TransferRefusal::kSize, capacity));
  const Verdict v = sink_.begin_image(m.kind, m.layout, m.length);
  if (!v.accepted) return answer_refused(m.kind, v);
  state_ = TransferState::kWriting;
  kind_ = m.kind;
  layout_ = m.layout;
  length_ = m.length;
  offset_ = 0;
  crc_ = kCrcInit;
  since_ack_ = 0;
  in_gap_ = false;
  heard_us_ = now_us;
  FtTransfer a = make(FtTransferCommand::kBeginAccepted, kind_);
  a.length = capacity;
  answer(a);
}

void ImageTransfer::segment(const RobotTransfer& m, std::uint64_t now_us) {
  if (state_ != TransferState::kWriting) {
    ++counters_.stray_segments;
    if (!stray_answered_) answer_refused(0, refuse(TransferRefusal::kOutOfSequence, kNothingOpen));
    stray_answered_ = true;
    return;
  }
  heard_us_ = now_us;
  // The next segment's number: offset_ is a multiple of 7 but after a short last segment, whose
  // resend (its acknowledgement lost) must count as a repeat, not as a segment past the end.
  const std::uint32_t next = (offset_ + kSegmentBytes - 1) / kSegmentBytes;
  if (m.sequence != proto::segment_sequence(next)) {
    // A gap (or a repeat): not stored. Say where to resume, once, then every window's worth.
    ++counters_.segments_dropped;
    if (!in_gap_ || ++since_ack_ >= kWindowSegments) acknowledge();
    in_gap_ = true;
    return;
  }
  if (in_gap_) since_ack_ = 0;  // the robot resends a window from the acknowledged offset
  in_gap_ = false;
  if (offset_ == length_) return drop(refuse(TransferRefusal::kSize, length_));
  const std::uint32_t n = segment_bytes(offset_, length_);
  const Verdict v = sink_.write_image(offset_, m.data, n);
  if (!v.accepted) return drop(v);
  crc_ = crc32_update(crc_, m.data, n);
  offset_ += n;
  if (++since_ack_ >= kWindowSegments || offset_ == length_) acknowledge();
}

void ImageTransfer::end_write(const RobotTransfer& m, std::uint64_t now_us) {
  if (!open(m.kind, TransferState::kWriting)) {
    return answer_refused(m.kind, refuse(TransferRefusal::kOutOfSequence, kNothingOpen));
  }
  heard_us_ = now_us;
  // Both leave the write open: the robot sends what is missing, or ends again once still.
  if (busy_.robot_moving()) return answer_refused(kind_, refuse(TransferRefusal::kBusy));
  if (offset_ != length_) return answer_refused(kind_, refuse(TransferRefusal::kSize, offset_));
  const std::uint32_t crc = crc_ ^ kCrcInit;
  if (crc != m.crc) return drop(refuse(TransferRefusal::kCrc, crc));
  const Verdict v = sink_.commit_image(crc);
  if (!v.accepted) return drop(v);
  state_ = TransferState::kIdle;  // committed: no abort
  ++counters_.writes_committed;
  FtTransfer a = make(FtTransferCommand::kCommitted, kind_);
  a.crc = crc;
  answer(a);
}

std::uint32_t ImageTransfer::kinds_taken() const {
  std::uint32_t mask = 0;
  for (std::uint8_t k = 0; k < kKindsInDetail; ++k) {
    if (sink_.image_capacity(k) > 0) mask |= 1u << k;
  }
  return mask;
}

void ImageTransfer::acknowledge() {
  since_ack_ = 0;
  FtTransfer a = make(FtTransferCommand::kAcknowledgement, kind_);
  a.offset = offset_;
  answer(a);
}

// ---- read ---------------------------------------------------------------------------------------

void ImageTransfer::begin_read(const RobotTransfer& m, std::uint64_t now_us) {
  if (state_ != TransferState::kIdle) ++counters_.replaced;
  close();
  ImageEntry entry{};
  const Verdict v = source_.open_image(m.kind, entry);
  if (!v.accepted) return answer_refused(m.kind, v);
  state_ = TransferState::kReading;
  kind_ = m.kind;
  layout_ = entry.layout;
  length_ = entry.length;
  crc_ = entry.crc;
  offset_ = 0;
  sent_ = 0;
  high_ = 0;
  heard_us_ = now_us;
  sent_us_ = now_us;
  FtTransfer a = make(FtTransferCommand::kBeginAccepted, kind_);
  a.layout = layout_;
  a.length = length_;
  answer(a);
  if (length_ == 0) read_acknowledged(0, now_us);  // nothing to send: complete at once
}

std::uint32_t ImageTransfer::window_end() const {
  const std::uint64_t end = static_cast<std::uint64_t>(offset_) + kWindowSegments * kSegmentBytes;
  return end < length_ ? static_cast<std::uint32_t>(end) : length_;
}

void ImageTransfer::stream_read(std::uint64_t now_us) {
  if (sent_ == window_end() && elapsed(now_us, sent_us_, settings_.read_retry_us)) {
    // Nothing acknowledged since the window went out: the acknowledgement or the last segment was
    // lost. Send again from what the robot has confirmed.
    sent_ = offset_;
    ++counters_.read_resends;
  }
  while (sent_ < window_end() && outbox_.size() < kOutboxCapacity - kReservedAnswers) {
    FtTransfer a = make(FtTransferCommand::kData, 0);
    a.sequence = proto::segment_sequence(sent_ / kSegmentBytes);
    const std::uint32_t n = segment_bytes(sent_, length_);
    const Verdict v = source_.read_image(sent_, a.data, n);
    if (!v.accepted) return drop(v);
    answer(a);
    sent_ += n;
    if (sent_ > high_) high_ = sent_;
    sent_us_ = now_us;
  }
}

void ImageTransfer::read_acknowledged(std::uint32_t offset, std::uint64_t now_us) {
  heard_us_ = now_us;
  if (offset > high_ || (offset % kSegmentBytes != 0 && offset != length_)) {
    return drop(refuse(TransferRefusal::kOutOfSequence, high_));
  }
  if (offset < offset_) {
    ++counters_.stale_acks;
    return;
  }
  // Short of what was sent: the robot reports a gap, sending goes on from there. At or past the
  // point a go-back had reached: the robot had it all, sending jumps ahead again.
  if (offset < high_) ++counters_.read_resends;
  offset_ = offset;
  sent_ = offset;
  sent_us_ = now_us;
  if (offset_ < length_) return;
  state_ = TransferState::kIdle;
  ++counters_.reads_completed;
  FtTransfer a = make(FtTransferCommand::kCommitted, kind_);
  a.crc = crc_;
  answer(a);
}

// ---- list, where am I, abort ---------------------------------------------------------------------

void ImageTransfer::stream_list() {
  // Two frames an image; the kinds are one byte, so at most 256 images and a terminator.
  while (outbox_.size() + 2 <= kOutboxCapacity - kReservedAnswers) {
    ImageEntry e{};
    if (listed_ > 0xFF || !source_.list_image(listed_, e)) {
      FtTransfer end = make(FtTransferCommand::kListEntry, 0);
      end.length = listed_;
      answer(end);
      state_ = TransferState::kIdle;
      return;
    }
    FtTransfer a = make(FtTransferCommand::kListEntry, e.kind);
    a.layout = e.layout;
    a.length = e.length;
    answer(a);
    FtTransfer c = make(FtTransferCommand::kListEntryCrc, e.kind);
    c.crc = e.crc;
    answer(c);
    ++listed_;
  }
}

void ImageTransfer::where_am_i(const RobotTransfer& m, std::uint64_t now_us) {
  if (open(m.kind, TransferState::kWriting)) {
    heard_us_ = now_us;
    return acknowledge();
  }
  if (open(m.kind, TransferState::kReading)) return read_acknowledged(m.offset, now_us);
  answer_refused(m.kind, refuse(TransferRefusal::kOutOfSequence, kNothingOpen));
}

void ImageTransfer::abort(const RobotTransfer& m) {
  ++counters_.aborts;
  if (open(m.kind, TransferState::kWriting) || open(m.kind, TransferState::kReading)) close();
}

// ---- answers ------------------------------------------------------------------------------------

void ImageTransfer::close() {
  if (state_ == TransferState::kWriting) sink_.abort_image();
  state_ = TransferState::kIdle;
}

void ImageTransfer::drop(Verdict why) {
  const std::uint8_t kind = kind_;
  close();
  answer_refused(kind, why);
}

void ImageTransfer::answer_refused(std::uint8_t kind, Verdict why) {
  const auto reason = static_cast<std::uint8_t>(why.reason);
  FTSKILL_EXPECT(!why.accepted && proto::is_valid_refusal(reason));
  ++counters_.refused[reason];
  FtTransfer a = make(FtTransferCommand::kRefused, kind);
  a.reason = why.reason;
  a.detail = why.detail;
  answer(a);
}

void ImageTransfer::answer(const FtTransfer& a) {
  if (!outbox_.push(a)) ++counters_.answers_dropped;
}

}  // namespace ftskill::transfer
