// The board's side of an image transfer (firmware/transfer/transfer.hpp) driven message by message
// as a robot would, against a fake sink and source that record what the engine did. The CRC-32
// oracle is zlib's crc32() (or, without zlib, a bitwise one written here), never core's.
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <map>
#include <random>
#include <vector>

#include "transfer/transfer.hpp"

#if FTSKILL_HAVE_ZLIB
#include <zlib.h>
#endif

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::transfer;
using proto::FtTransfer;
using proto::FtTransferCommand;
using proto::RobotTransfer;
using proto::RobotTransferCommand;
using proto::kSegmentBytes;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint32_t oracle_crc32(const Bytes& b) {
#if FTSKILL_HAVE_ZLIB
  return static_cast<std::uint32_t>(::crc32(0L, b.data(), static_cast<uInt>(b.size())));
#else
  std::uint32_t crc = 0xFFFFFFFFu;  // CRC-32/ISO-HDLC, bit by bit, reflected poly 0xEDB88320
  for (std::uint8_t byte : b) {
    crc ^= byte;
    for (int i = 0; i < 8; ++i) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
#endif
}

Bytes random_image(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  Bytes b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

constexpr std::uint8_t kKb = 1;
constexpr std::uint8_t kConfiguration = 3;
constexpr std::uint8_t kKey = 8;

// Records every call; answers what the test sets.
class FakeSink final : public ImageSink {
 public:
  std::map<std::uint8_t, std::uint32_t> capacities{{kKb, 4096}, {kConfiguration, 512}, {kKey, 64}};
  Verdict begin_answer = accept();
  Verdict commit_answer = accept();
  std::uint32_t refuse_write_at = 0xFFFFFFFFu;  // a write at this offset is refused
  Bytes bytes;
  std::uint8_t kind = 0;
  std::uint16_t layout = 0;
  std::uint32_t length = 0;
  int begins = 0, writes = 0, commits = 0, aborts = 0;
  std::uint32_t committed_crc = 0;
  Bytes committed;

  std::uint32_t image_capacity(std::uint8_t k) const override {
    const auto it = capacities.find(k);
    return it == capacities.end() ? 0 : it->second;
  }
  Verdict begin_image(std::uint8_t k, std::uint16_t l, std::uint32_t n) override {
    ++begins;
    if (!begin_answer.accepted) return begin_answer;
    kind = k;
    layout = l;
    length = n;
    bytes.clear();
    return accept();
  }
  Verdict write_image(std::uint32_t offset, const std::uint8_t* b, std::size_t n) override {
    ++writes;
    CHECK_EQUAL(bytes.size(), offset);  // in order, each byte once
    CHECK_TRUE(n >= 1 && n <= kSegmentBytes);
    if (offset == refuse_write_at) return refuse(TransferRefusal::kStoreFull, 0);
    bytes.insert(bytes.end(), b, b + n);
    return accept();
  }
  Verdict commit_image(std::uint32_t crc) override {
    ++commits;
    if (!commit_answer.accepted) return commit_answer;
    committed_crc = crc;
    committed = bytes;
    return accept();
  }
  void abort_image() override {
    ++aborts;
    bytes.clear();
  }
};

class FakeSource final : public ImageSource {
 public:
  struct Image {
    std::uint16_t layout;
    Bytes bytes;
  };
  std::map<std::uint8_t, Image> images;
  std::uint8_t opened = 0;
  int reads = 0;

  Verdict open_image(std::uint8_t k, ImageEntry& e) override {
    if (k == kKey || k == 0 || k > 8) return refuse(TransferRefusal::kUnknownKind, 0x0FE);
    const auto it = images.find(k);
    if (it == images.end()) return refuse(TransferRefusal::kSize, 0);
    opened = k;
    e = entry_of(k, it->second);
    return accept();
  }
  Verdict read_image(std::uint32_t offset, std::uint8_t* out, std::size_t n) override {
    ++reads;
    const Bytes& b = images.at(opened).bytes;
    CHECK_TRUE(offset + n <= b.size());
    for (std::size_t i = 0; i < n; ++i) out[i] = b[offset + i];
    return accept();
  }
  bool list_image(std::size_t index, ImageEntry& out) const override {
    if (index >= images.size()) return false;
    auto it = images.begin();
    std::advance(it, static_cast<long>(index));
    out = entry_of(it->first, it->second);
    return true;
  }

 private:
  static ImageEntry entry_of(std::uint8_t k, const Image& i) {
    return ImageEntry{k, i.layout, static_cast<std::uint32_t>(i.bytes.size()), oracle_crc32(i.bytes)};
  }
};

class FakeBusy final : public BusyPredicate {
 public:
  bool moving = false;
  bool robot_moving() const override { return moving; }
};

// ---- what the robot sends -----------------------------------------------------------------------

RobotTransfer command(RobotTransferCommand c, std::uint8_t kind = 0) {
  RobotTransfer m{};
  m.command = c;
  m.kind = kind;
  return m;
}
RobotTransfer begin_write(std::uint8_t kind, std::uint16_t layout, std::uint32_t length) {
  RobotTransfer m = command(RobotTransferCommand::kBeginWrite, kind);
  m.layout = layout;
  m.length = length;
  return m;
}
RobotTransfer end_write(std::uint8_t kind, std::uint32_t crc) {
  RobotTransfer m = command(RobotTransferCommand::kEndWrite, kind);
  m.crc = crc;
  return m;
}
RobotTransfer where_am_i(std::uint8_t kind, std::uint32_t offset = 0) {
  RobotTransfer m = command(RobotTransferCommand::kWhereAmI, kind);
  m.offset = offset;
  return m;
}
// Segment number `index` of the image: its sequence and up to 7 bytes (zeros past the end).
RobotTransfer segment(const Bytes& image, std::uint32_t index) {
  RobotTransfer m = command(RobotTransferCommand::kData);
  m.sequence = proto::segment_sequence(index);
  for (std::size_t i = 0; i < kSegmentBytes; ++i) {
    const std::size_t at = index * kSegmentBytes + i;
    m.data[i] = at < image.size() ? image[at] : 0;
  }
  return m;
}
std::uint32_t segments_of(const Bytes& image) {
  return static_cast<std::uint32_t>((image.size() + kSegmentBytes - 1) / kSegmentBytes);
}

}  // namespace

TEST_GROUP(Transfer) {
  FakeSink sink;
  FakeSource source;
  FakeBusy busy;
  TransferSettings settings{};
  ImageTransfer* engine = nullptr;
  std::uint64_t now = 1000;

  void setup() override { engine = new ImageTransfer(sink, source, busy, settings); }
  void teardown() override { delete engine; }

  void send(const RobotTransfer& m) { engine->on_robot(m, now); }
  std::vector<FtTransfer> answers() {
    std::vector<FtTransfer> out;
    FtTransfer a;
    while (engine->take_answer(a)) out.push_back(a);
    return out;
  }
  FtTransfer only_answer() {
    const std::vector<FtTransfer> a = answers();
    CHECK_EQUAL(1u, a.size());
    return a.front();
  }
  void check_refused(const FtTransfer& a, TransferRefusal reason, std::uint32_t detail) {
    CHECK_TRUE(a.command == FtTransferCommand::kRefused);
    STRCMP_EQUAL(proto::to_string(reason), proto::to_string(a.reason));
    CHECK_EQUAL(detail, a.detail);
  }
  void check_ack(const FtTransfer& a, std::uint32_t offset) {
    CHECK_TRUE(a.command == FtTransferCommand::kAcknowledgement);
    CHECK_EQUAL(offset, a.offset);
  }
  // Begin a write of `image` (kind kKb) and send segments [from, to); returns the answers.
  std::vector<FtTransfer> send_segments(const Bytes& image, std::uint32_t from, std::uint32_t to) {
    std::vector<FtTransfer> out;
    for (std::uint32_t i = from; i < to; ++i) {
      send(segment(image, i));
      for (const FtTransfer& a : answers()) out.push_back(a);
    }
    return out;
  }
  // `polls` polls at the same time, draining the outbox after each, as the caller does.
  std::vector<FtTransfer> poll_and_drain(int polls) {
    std::vector<FtTransfer> out;
    for (int i = 0; i < polls; ++i) {
      engine->poll(now);
      for (const FtTransfer& a : answers()) out.push_back(a);
    }
    return out;
  }
  void begin(const Bytes& image, std::uint8_t kind = kKb) {
    send(begin_write(kind, 7, static_cast<std::uint32_t>(image.size())));
    const FtTransfer a = only_answer();
    CHECK_TRUE(a.command == FtTransferCommand::kBeginAccepted);
  }
};

// ---- writes -------------------------------------------------------------------------------------

TEST(Transfer, AWholeImageWrittenInOrderIsAcknowledgedEvery16SegmentsAndCommittedWithItsCrc) {
  const Bytes image = random_image(1000, 1);  // 143 segments, the last of 6 bytes
  send(begin_write(kKb, 7, 1000));
  const FtTransfer accepted = only_answer();
  CHECK_TRUE(accepted.command == FtTransferCommand::kBeginAccepted);
  CHECK_EQUAL(kKb, accepted.kind);
  CHECK_EQUAL(4096u, accepted.length);  // the largest image of that kind
  CHECK_EQUAL(7, sink.layout);
  std::vector<FtTransfer> acks = send_segments(image, 0, segments_of(image));
  CHECK_EQUAL(143u / 16 + 1, acks.size());  // 8 windows and the end
  for (std::size_t i = 0; i + 1 < acks.size(); ++i) check_ack(acks[i], static_cast<std::uint32_t>((i + 1) * 16 * 7));
  check_ack(acks.back(), 1000);
  send(end_write(kKb, oracle_crc32(image)));
  const FtTransfer done = only_answer();
  CHECK_TRUE(done.command == FtTransferCommand::kCommitted);
  CHECK_EQUAL(oracle_crc32(image), done.crc);
  CHECK_TRUE(sink.committed == image);
  CHECK_EQUAL(oracle_crc32(image), sink.committed_crc);
  CHECK_EQUAL(0, sink.aborts);
  CHECK_EQUAL(1u, engine->counters().writes_committed);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, ALostSegmentIsAcknowledgedOnceAtTheGapAndTheTransferResumesFromThere) {
  const Bytes image = random_image(300, 2);  // 43 segments
  begin(image);
  CHECK_EQUAL(0u, send_segments(image, 0, 5).size());
  // Segment 5 is lost: the board says where it is, once, and drops 6..15.
  const std::vector<FtTransfer> gap = send_segments(image, 6, 16);
  CHECK_EQUAL(1u, gap.size());
  check_ack(gap[0], 35);
  CHECK_EQUAL(10u, engine->counters().segments_dropped);
  CHECK_EQUAL(35u, engine->offset());
  // The robot resends from segment 5: a whole window is taken before the next acknowledgement.
  const std::vector<FtTransfer> resumed = send_segments(image, 5, 21);
  CHECK_EQUAL(1u, resumed.size());
  check_ack(resumed[0], 21 * 7);
  const std::vector<FtTransfer> rest = send_segments(image, 21, segments_of(image));
  check_ack(rest.back(), 300);
  send(end_write(kKb, oracle_crc32(image)));
  CHECK_TRUE(only_answer().command == FtTransferCommand::kCommitted);
  CHECK_TRUE(sink.committed == image);
}

TEST(Transfer, AGapLongerThanAWindowIsAcknowledgedAgainEvery16DroppedSegments) {
  const Bytes image = random_image(700, 3);  // 100 segments
  begin(image);
  (void)send_segments(image, 0, 2);
  const std::vector<FtTransfer> gap = send_segments(image, 3, 3 + 33);  // 33 dropped
  CHECK_EQUAL(3u, gap.size());                                           // at the gap, after 16, after 32
  for (const FtTransfer& a : gap) check_ack(a, 14);
}

TEST(Transfer, WhereAmIAnswersTheNextOffsetTheBoardExpects) {
  const Bytes image = random_image(100, 4);
  begin(image);
  (void)send_segments(image, 0, 3);
  send(where_am_i(kKb));
  check_ack(only_answer(), 21);
  send(where_am_i(kConfiguration));  // no write of that kind
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, kNothingOpen);
  CHECK_TRUE(engine->state() == TransferState::kWriting);
}

TEST(Transfer, ACrcMismatchIsRefusedWithTheBoardsCrcAndNothingIsCommitted) {
  const Bytes image = random_image(200, 5);
  begin(image);
  (void)send_segments(image, 0, segments_of(image));
  send(end_write(kKb, oracle_crc32(image) ^ 1u));
  check_refused(only_answer(), TransferRefusal::kCrc, oracle_crc32(image));
  CHECK_EQUAL(0, sink.commits);
  CHECK_EQUAL(1, sink.aborts);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, EndingBeforeEveryByteArrivedIsRefusedSizeAndTheWriteStaysOpen) {
  const Bytes image = random_image(200, 6);  // 29 segments
  begin(image);
  (void)send_segments(image, 0, 20);
  send(end_write(kKb, oracle_crc32(image)));
  check_refused(only_answer(), TransferRefusal::kSize, 140);  // the bytes received
  CHECK_EQUAL(0, sink.commits);
  CHECK_EQUAL(0, sink.aborts);
  (void)send_segments(image, 20, segments_of(image));
  send(end_write(kKb, oracle_crc32(image)));
  CHECK_TRUE(only_answer().command == FtTransferCommand::kCommitted);
  CHECK_TRUE(sink.committed == image);
}

TEST(Transfer, ASegmentPastTheAnnouncedLengthIsRefusedSizeAndDropsTheWrite) {
  const Bytes image = random_image(14, 7);  // exactly 2 segments
  begin(image);
  check_ack(send_segments(image, 0, 2).back(), 14);
  send(segment(image, 2));
  check_refused(only_answer(), TransferRefusal::kSize, 14);
  CHECK_EQUAL(1, sink.aborts);
  CHECK_EQUAL(0, sink.commits);
}

TEST(Transfer, AResentShortLastSegmentIsARepeatAndTheWriteStillCommits) {
  const Bytes image = random_image(13, 17);  // segments of 7 and 6 bytes
  begin(image);
  check_ack(send_segments(image, 0, 2).back(), 13);
  send(segment(image, 1));  // the robot did not hear that acknowledgement and resends
  check_ack(only_answer(), 13);
  send(end_write(kKb, oracle_crc32(image)));
  CHECK_TRUE(only_answer().command == FtTransferCommand::kCommitted);
  CHECK_TRUE(sink.committed == image);
}

TEST(Transfer, BeginWriteWhileAStrategyMovesTheRobotIsRefusedBusyAndNothingBegins) {
  busy.moving = true;
  send(begin_write(kKb, 7, 100));
  check_refused(only_answer(), TransferRefusal::kBusy, 0);
  CHECK_EQUAL(0, sink.begins);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, EndWriteWhileAStrategyMovesTheRobotIsRefusedBusyAndCommitsOnceStill) {
  const Bytes image = random_image(50, 8);
  begin(image);
  (void)send_segments(image, 0, segments_of(image));
  busy.moving = true;
  send(end_write(kKb, oracle_crc32(image)));
  check_refused(only_answer(), TransferRefusal::kBusy, 0);
  CHECK_EQUAL(0, sink.commits);
  busy.moving = false;
  send(end_write(kKb, oracle_crc32(image)));
  CHECK_TRUE(only_answer().command == FtTransferCommand::kCommitted);
  CHECK_TRUE(sink.committed == image);
}

TEST(Transfer, ARobotSilentForTheTimeoutDropsTheWriteWithARefusal) {
  const Bytes image = random_image(100, 9);
  begin(image);
  (void)send_segments(image, 0, 3);
  now += settings.timeout_us - 1;
  engine->poll(now);
  CHECK_EQUAL(0u, answers().size());
  CHECK_TRUE(engine->state() == TransferState::kWriting);
  now += 1;
  engine->poll(now);
  const FtTransfer a = only_answer();
  check_refused(a, TransferRefusal::kOutOfSequence, kNothingOpen);
  CHECK_EQUAL(kKb, a.kind);
  CHECK_EQUAL(1u, engine->counters().timeouts);
  CHECK_EQUAL(1, sink.aborts);
  CHECK_EQUAL(0, sink.commits);
  // What the robot sends after that belongs to no transfer.
  send(segment(image, 3));
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, kNothingOpen);
}

TEST(Transfer, EverySegmentResetsTheTimeout) {
  const Bytes image = random_image(100, 10);
  begin(image);
  for (std::uint32_t i = 0; i < segments_of(image); ++i) {
    now += settings.timeout_us / 2;
    engine->poll(now);
    send(segment(image, i));
  }
  CHECK_EQUAL(0u, engine->counters().timeouts);
  send(end_write(kKb, oracle_crc32(image)));
  (void)answers();
  CHECK_EQUAL(1u, engine->counters().writes_committed);
}

TEST(Transfer, StraySegmentsAreAnsweredOnceAndEachIsCounted) {
  const Bytes image = random_image(70, 11);
  (void)send_segments(image, 0, 0);
  for (std::uint32_t i = 0; i < 5; ++i) send(segment(image, i));
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, kNothingOpen);
  CHECK_EQUAL(5u, engine->counters().stray_segments);
  send(command(RobotTransferCommand::kAbort, kKb));  // any command starts a new run
  send(segment(image, 0));
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, kNothingOpen);
}

TEST(Transfer, ASinkThatRefusesAWriteDropsTheTransfer) {
  const Bytes image = random_image(100, 12);
  sink.refuse_write_at = 21;
  begin(image);
  CHECK_EQUAL(0u, send_segments(image, 0, 3).size());
  send(segment(image, 3));  // the write at offset 21 is refused
  check_refused(only_answer(), TransferRefusal::kStoreFull, 0);
  CHECK_EQUAL(1, sink.aborts);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, AbortDropsTheOpenWriteWithoutAnAnswer) {
  const Bytes image = random_image(100, 13);
  begin(image);
  (void)send_segments(image, 0, 3);
  send(command(RobotTransferCommand::kAbort, kConfiguration));  // another kind: nothing happens
  CHECK_TRUE(engine->state() == TransferState::kWriting);
  send(command(RobotTransferCommand::kAbort, kKb));
  CHECK_EQUAL(0u, answers().size());
  CHECK_EQUAL(1, sink.aborts);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
  CHECK_EQUAL(2u, engine->counters().aborts);
}

TEST(Transfer, ANewBeginReplacesTheOpenWrite) {
  const Bytes first = random_image(100, 14);
  const Bytes second = random_image(60, 15);
  begin(first);
  (void)send_segments(first, 0, 5);
  begin(second, kConfiguration);
  CHECK_EQUAL(1, sink.aborts);
  CHECK_EQUAL(1u, engine->counters().replaced);
  (void)send_segments(second, 0, segments_of(second));
  send(end_write(kConfiguration, oracle_crc32(second)));
  CHECK_TRUE(only_answer().command == FtTransferCommand::kCommitted);
  CHECK_TRUE(sink.committed == second);
  CHECK_EQUAL(kConfiguration, sink.kind);
}

// Every reason of the protocol, each with the detail docs/can-protocol.md gives it.
TEST(Transfer, EveryRefusalReasonReachesTheRobotWithItsDetail) {
  // 1 unknown kind: the kinds the board takes (1, 3 and 8 here).
  send(begin_write(5, 1, 10));
  check_refused(only_answer(), TransferRefusal::kUnknownKind, (1u << 1) | (1u << 3) | (1u << 8));
  // 2 layout version: the sink's, with the layout it takes.
  sink.begin_answer = refuse(TransferRefusal::kLayoutVersion, 4);
  send(begin_write(kKb, 3, 10));
  check_refused(only_answer(), TransferRefusal::kLayoutVersion, 4);
  // 3 size: the largest image of the kind.
  sink.begin_answer = accept();
  send(begin_write(kConfiguration, 1, 513));
  check_refused(only_answer(), TransferRefusal::kSize, 512);
  send(begin_write(kConfiguration, 1, 0));
  check_refused(only_answer(), TransferRefusal::kSize, 512);
  // 4 CRC: the board's CRC of what it received.
  const Bytes image = random_image(20, 16);
  begin(image);
  (void)send_segments(image, 0, segments_of(image));
  send(end_write(kKb, 0));
  check_refused(only_answer(), TransferRefusal::kCrc, oracle_crc32(image));
  // 5 configuration mismatch: the kind's own check at commit (detail: the kind's word).
  sink.commit_answer = refuse(TransferRefusal::kConfigurationMismatch, 0xC0FFEE);
  begin(image);
  (void)send_segments(image, 0, segments_of(image));
  send(end_write(kKb, oracle_crc32(image)));
  check_refused(only_answer(), TransferRefusal::kConfigurationMismatch, 0xC0FFEE);
  // 6 busy.
  busy.moving = true;
  send(begin_write(kKb, 1, 10));
  check_refused(only_answer(), TransferRefusal::kBusy, 0);
  busy.moving = false;
  // 7 store full: the bytes the store takes.
  sink.commit_answer = refuse(TransferRefusal::kStoreFull, 96);
  begin(image);
  (void)send_segments(image, 0, segments_of(image));
  send(end_write(kKb, oracle_crc32(image)));
  check_refused(only_answer(), TransferRefusal::kStoreFull, 96);
  // 8 out of sequence: no write open.
  send(end_write(kKb, 0));
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, kNothingOpen);
  // 9 not authenticated: a key without the session that allows it.
  sink.begin_answer = refuse(TransferRefusal::kNotAuthenticated, 0);
  send(begin_write(kKey, 1, 32));
  check_refused(only_answer(), TransferRefusal::kNotAuthenticated, 0);

  for (std::uint8_t r = 1; r <= proto::kTransferRefusalCount; ++r) {
    CHECK_TEXT(engine->counters().refused[r] >= 1, proto::to_string(static_cast<TransferRefusal>(r)));
  }
  CHECK_EQUAL(0u, engine->counters().writes_committed);
  CHECK_EQUAL(0, static_cast<int>(sink.committed.size()));
  CHECK_EQUAL(sink.begins - 2, sink.aborts);  // every accepted begin ended in an abort
}

// ---- reads --------------------------------------------------------------------------------------

namespace {

// The robot's end of a read: takes segments in order, acknowledges every 16, at the end and when a
// segment is not the one it expects (once per run), with "where am I" and the next offset.
struct ReadingRobot {
  Bytes got;
  std::uint32_t since_ack = 0;
  bool in_gap = false;
  std::vector<RobotTransfer> to_send;

  void on_segment(const FtTransfer& a, std::uint32_t length, std::uint8_t kind) {
    const auto expected = proto::segment_sequence(static_cast<std::uint32_t>(got.size() / kSegmentBytes));
    if (a.sequence != expected) {
      if (!in_gap) to_send.push_back(where_am_i(kind, static_cast<std::uint32_t>(got.size())));
      in_gap = true;
      return;
    }
    in_gap = false;
    const std::size_t n = std::min<std::size_t>(kSegmentBytes, length - got.size());
    got.insert(got.end(), a.data, a.data + n);
    if (++since_ack == 16 || got.size() == length) {
      since_ack = 0;
      to_send.push_back(where_am_i(kind, static_cast<std::uint32_t>(got.size())));
    }
  }
};

}  // namespace

TEST(Transfer, AReadStreamsAWindowOf16SegmentsAndWaitsForTheRobotsAcknowledgement) {
  const Bytes image = random_image(500, 20);  // 72 segments
  source.images[kKb] = {9, image};
  send(command(RobotTransferCommand::kBeginRead, kKb));
  const FtTransfer accepted = only_answer();
  CHECK_TRUE(accepted.command == FtTransferCommand::kBeginAccepted);
  CHECK_EQUAL(9, accepted.layout);
  CHECK_EQUAL(500u, accepted.length);
  // The board sends 16 segments, as the outbox lets it, and then nothing until acknowledged.
  const std::vector<FtTransfer> sent = poll_and_drain(10);
  CHECK_EQUAL(16u, sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    CHECK_TRUE(sent[i].command == FtTransferCommand::kData);
    CHECK_EQUAL(i, sent[i].sequence);
  }
  // A robot that acknowledges as it should gets the whole image and the CRC.
  ReadingRobot robot;
  for (const FtTransfer& a : sent) robot.on_segment(a, 500, kKb);
  FtTransfer last{};
  for (int round = 0; round < 100 && engine->state() == TransferState::kReading; ++round) {
    for (const RobotTransfer& m : robot.to_send) send(m);
    robot.to_send.clear();
    now += 1000;
    engine->poll(now);
    for (const FtTransfer& a : answers()) {
      if (a.command == FtTransferCommand::kData) robot.on_segment(a, 500, kKb);
      else last = a;
    }
  }
  CHECK_TRUE(last.command == FtTransferCommand::kCommitted);
  CHECK_EQUAL(oracle_crc32(image), last.crc);
  CHECK_TRUE(robot.got == image);
  CHECK_EQUAL(1u, engine->counters().reads_completed);
  CHECK_EQUAL(0u, engine->counters().read_resends);
  CHECK_EQUAL(72, source.reads);  // every segment read once
}

TEST(Transfer, ALostReadAcknowledgementSendsTheWindowAgainFromTheLastAcknowledgedOffset) {
  const Bytes image = random_image(300, 21);  // 43 segments
  source.images[kConfiguration] = {2, image};
  send(command(RobotTransferCommand::kBeginRead, kConfiguration));
  (void)answers();
  ReadingRobot robot;
  auto run = [&](std::uint64_t step_us, bool lose_acks) {
    now += step_us;
    engine->poll(now);
    for (const FtTransfer& a : answers()) {
      if (a.command == FtTransferCommand::kData) robot.on_segment(a, 300, kConfiguration);
    }
    if (lose_acks) robot.to_send.clear();
    for (const RobotTransfer& m : robot.to_send) send(m);
    robot.to_send.clear();
  };
  for (int i = 0; i < 5; ++i) run(1000, false);  // first window, acknowledged: second window out
  CHECK_EQUAL(16u * 7, engine->offset());
  for (int i = 0; i < 5; ++i) run(1000, true);  // the second window's acknowledgement is lost
  CHECK_EQUAL(16u * 7, engine->offset());
  CHECK_EQUAL(32u * 7, static_cast<std::uint32_t>(robot.got.size()));
  run(settings.read_retry_us, false);  // the board sends the second window again
  CHECK_EQUAL(1u, engine->counters().read_resends);
  for (int i = 0; i < 20 && engine->state() == TransferState::kReading; ++i) run(1000, false);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
  CHECK_TRUE(robot.got == image);
  CHECK_EQUAL(1u, engine->counters().reads_completed);
  CHECK_EQUAL(0u, engine->counters().timeouts);
}

TEST(Transfer, ARobotThatMissedAReadSegmentGetsTheSegmentsAgainFromThere) {
  const Bytes image = random_image(200, 22);
  source.images[kKb] = {1, image};
  send(command(RobotTransferCommand::kBeginRead, kKb));
  (void)answers();
  CHECK_EQUAL(16u, poll_and_drain(5).size());
  send(where_am_i(kKb, 5 * 7));  // segment 5 did not arrive
  CHECK_EQUAL(1u, engine->counters().read_resends);
  const std::vector<FtTransfer> again = poll_and_drain(5);
  CHECK_EQUAL(16u, again.size());  // a window from segment 5
  CHECK_TRUE(again.size() >= 1);
  CHECK_EQUAL(5, again.front().sequence);
  MEMCMP_EQUAL(&image[35], again.front().data, 7);
}

TEST(Transfer, AReadAcknowledgementBeyondWhatWasSentIsRefused) {
  source.images[kKb] = {1, random_image(400, 23)};
  send(command(RobotTransferCommand::kBeginRead, kKb));
  CHECK_EQUAL(17u, poll_and_drain(5).size());  // begin accepted, 16 segments
  send(where_am_i(kKb, 17 * 7));
  check_refused(only_answer(), TransferRefusal::kOutOfSequence, 16 * 7);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, AReadOfAKindWithoutAnImageOrNeverReadBackIsRefusedByTheSource) {
  send(command(RobotTransferCommand::kBeginRead, kConfiguration));
  check_refused(only_answer(), TransferRefusal::kSize, 0);
  source.images[kKey] = {1, random_image(32, 24)};
  send(command(RobotTransferCommand::kBeginRead, kKey));
  check_refused(only_answer(), TransferRefusal::kUnknownKind, 0x0FE);
  CHECK_EQUAL(0, source.reads);
}

TEST(Transfer, ARobotSilentForTheTimeoutDropsTheRead) {
  source.images[kKb] = {1, random_image(400, 25)};
  send(command(RobotTransferCommand::kBeginRead, kKb));
  std::uint32_t resends = 0;
  for (std::uint64_t t = 0; t < settings.timeout_us; t += settings.read_retry_us / 2) {
    now += settings.read_retry_us / 2;
    engine->poll(now);
    for (const FtTransfer& a : answers()) {
      if (a.command == FtTransferCommand::kRefused) {
        check_refused(a, TransferRefusal::kOutOfSequence, kNothingOpen);
        resends = engine->counters().read_resends;
      }
    }
  }
  CHECK_EQUAL(1u, engine->counters().timeouts);
  CHECK_TRUE(resends >= 3);  // it kept offering the window until then
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

// ---- list ---------------------------------------------------------------------------------------

TEST(Transfer, ListGivesEveryImageWithItsCrcAndEndsWithKindZero) {
  source.images[kKb] = {3, random_image(123, 30)};
  source.images[kConfiguration] = {1, random_image(45, 31)};
  source.images[5] = {2, random_image(6, 32)};
  send(command(RobotTransferCommand::kList));
  const std::vector<FtTransfer> got = poll_and_drain(5);
  CHECK_EQUAL(7u, got.size());
  std::size_t i = 0;
  for (const auto& image : source.images) {
    CHECK_TRUE(got[i].command == FtTransferCommand::kListEntry);
    CHECK_EQUAL(image.first, got[i].kind);
    CHECK_EQUAL(image.second.layout, got[i].layout);
    CHECK_EQUAL(image.second.bytes.size(), got[i].length);
    CHECK_TRUE(got[i + 1].command == FtTransferCommand::kListEntryCrc);
    CHECK_EQUAL(image.first, got[i + 1].kind);
    CHECK_EQUAL(oracle_crc32(image.second.bytes), got[i + 1].crc);
    i += 2;
  }
  CHECK_TRUE(got[6].command == FtTransferCommand::kListEntry);
  CHECK_EQUAL(0, got[6].kind);
  CHECK_EQUAL(3u, got[6].length);
  CHECK_TRUE(engine->state() == TransferState::kIdle);
}

TEST(Transfer, AListLongerThanTheOutboxIsStreamedOverSeveralPolls) {
  for (std::uint8_t k = 1; k <= 8; ++k) source.images[k] = {k, random_image(k, 40 + k)};
  send(command(RobotTransferCommand::kList));
  engine->poll(now);
  const std::size_t first = answers().size();
  CHECK_TRUE(first <= ImageTransfer::kOutboxCapacity - ImageTransfer::kReservedAnswers);
  CHECK_EQUAL(17u, first + poll_and_drain(10).size());  // 8 pairs and the end
  CHECK_EQUAL(0u, engine->counters().answers_dropped);
}

// ---- bounds -------------------------------------------------------------------------------------

TEST(Transfer, AnswersTheOutboxCannotHoldAreDroppedAndCounted) {
  const Bytes image = random_image(100, 50);
  begin(image);
  for (int i = 0; i < 10; ++i) send(where_am_i(kKb));
  CHECK_EQUAL(ImageTransfer::kOutboxCapacity, answers().size());
  CHECK_EQUAL(10u - ImageTransfer::kOutboxCapacity, engine->counters().answers_dropped);
}

TEST(Transfer, TheOracleIsTheCatalogueCrc32) {
  const Bytes check = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK_EQUAL(0xCBF43926u, oracle_crc32(check));
}
