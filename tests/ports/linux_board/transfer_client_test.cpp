// The robot's side of an image transfer (ports/linux/board/transfer_client.hpp) against the board's
// own engine (firmware/transfer, transfer::ImageTransfer) in-process, over a link that can drop,
// hold back (reorder), duplicate or alter chosen frames in either direction. The board keeps its
// images in RAM (RamBoard, below). CRCs are checked against a bitwise CRC-32 written here.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "board/image_kinds.hpp"
#include "board/transfer_client.hpp"
#include "doubles/fake_clock.hpp"
#include "ports/linux_board/ram_board.hpp"
#include "transfer/transfer.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::board;
using proto::FtTransfer;
using proto::FtTransferCommand;
using proto::RobotTransfer;
using proto::RobotTransferCommand;
using proto::TransferRefusal;
using transfer::refuse;
using transfer::Verdict;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint32_t oracle_crc32(const Bytes& b) {
  std::uint32_t crc = 0xFFFFFFFFu;  // CRC-32/ISO-HDLC, bit by bit, reflected poly 0xEDB88320
  for (std::uint8_t byte : b) {
    crc ^= byte;
    for (int i = 0; i < 8; ++i) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

Bytes random_image(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  Bytes b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

std::uint32_t segments_of(std::size_t n) { return static_cast<std::uint32_t>((n + 6) / 7); }

class Busy final : public transfer::BusyPredicate {
 public:
  bool moving = false;
  bool robot_moving() const override { return moving; }
};

enum class Fate { kDeliver, kDrop, kDuplicate, kHold };  // kHold: after the next frame that way

// The client's port: the board's engine behind a link whose rules decide each frame's fate (and may
// alter it). Time moves 500 µs a wait() and 250 µs a frame (8 bytes at 500 kbit/s, about); the
// engine is polled on every receive() and wait().
class LossyLink final : public TransferPort {
 public:
  static constexpr std::uint64_t kStepUs = 500;
  static constexpr std::uint64_t kFrameUs = 250;

  LossyLink(test::FakeClock& clock, transfer::ImageTransfer& engine) : clock_(clock), engine_(engine) {}

  std::function<Fate(RobotTransfer&)> up = [](RobotTransfer&) { return Fate::kDeliver; };
  std::function<Fate(FtTransfer&)> down = [](FtTransfer&) { return Fate::kDeliver; };

  // What crossed (after the rules), for the assertions.
  std::vector<RobotTransfer> delivered_up;
  std::vector<FtTransfer> delivered_down;
  std::uint32_t most_segments_past_ack = 0;  // data segments sent between two delivered acks

  bool send(const RobotTransfer& m) override {
    clock_.advance_us(kFrameUs);
    if (m.command == RobotTransferCommand::kData) {
      most_segments_past_ack = std::max(most_segments_past_ack, ++segments_since_ack_);
    }
    RobotTransfer copy = m;
    route<RobotTransfer>(up(copy), copy, held_up_, [this](const RobotTransfer& r) {
      delivered_up.push_back(r);
      engine_.on_robot(r, clock_.now_us());
      drain();
    });
    return true;
  }
  bool receive(FtTransfer& out) override {
    if (inbox_.empty()) {
      engine_.poll(clock_.now_us());
      drain();
    }
    if (inbox_.empty()) return false;
    out = inbox_.front();
    inbox_.pop_front();
    return true;
  }
  void wait() override {
    clock_.advance_us(kStepUs);
    engine_.poll(clock_.now_us());
    drain();
  }

 private:
  template <typename M, typename Deliver>
  void route(Fate fate, const M& m, std::optional<M>& held, Deliver deliver) {
    if (fate == Fate::kHold && !held) {
      held = m;
      return;
    }
    if (fate == Fate::kDrop) return;
    deliver(m);
    if (fate == Fate::kDuplicate) deliver(m);
    if (held) {
      const M h = *held;
      held.reset();
      deliver(h);
    }
  }
  void drain() {
    FtTransfer a{};
    while (engine_.take_answer(a)) {
      clock_.advance_us(kFrameUs);
      route<FtTransfer>(down(a), a, held_down_, [this](const FtTransfer& d) {
        if (d.command == FtTransferCommand::kAcknowledgement) segments_since_ack_ = 0;
        delivered_down.push_back(d);
        inbox_.push_back(d);
      });
    }
  }

  test::FakeClock& clock_;
  transfer::ImageTransfer& engine_;
  std::deque<FtTransfer> inbox_;
  std::optional<RobotTransfer> held_up_;
  std::optional<FtTransfer> held_down_;
  std::uint32_t segments_since_ack_ = 0;
};

// A rule that applies `fate` to the n-th (from 1) frame `match` accepts, and delivers the rest.
template <typename M>
std::function<Fate(M&)> nth(std::function<bool(const M&)> match, int n, Fate fate) {
  auto seen = std::make_shared<int>(0);
  return [=](M& m) { return match(m) && ++*seen == n ? fate : Fate::kDeliver; };
}
std::function<bool(const RobotTransfer&)> robot_segment(std::uint32_t index) {
  return [=](const RobotTransfer& m) {
    return m.command == RobotTransferCommand::kData && m.sequence == proto::segment_sequence(index);
  };
}
std::function<bool(const RobotTransfer&)> robot_command(RobotTransferCommand c) {
  return [=](const RobotTransfer& m) { return m.command == c; };
}
std::function<bool(const FtTransfer&)> board_segment(std::uint32_t index) {
  return [=](const FtTransfer& m) {
    return m.command == FtTransferCommand::kData && m.sequence == proto::segment_sequence(index);
  };
}
std::function<bool(const FtTransfer&)> board_command(FtTransferCommand c) {
  return [=](const FtTransfer& m) { return m.command == c; };
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The board's engine, its RAM store and the client over a LossyLink, built anew for every test.
class TransferFixture : public Utest {
 public:
  test::FakeClock clock{1000};
  test::RamBoard board;
  Busy busy;
  transfer::ImageTransfer* engine = nullptr;
  LossyLink* link = nullptr;
  TransferClient* client = nullptr;

  void setup() override {
    board.capacities = {{kKindKb, 4096}, {kKindConfig, 512}, {kKindKey, 64}};
    board.layouts = {{kKindKb, 1}, {kKindConfig, 1}};
    engine = new transfer::ImageTransfer(board, board, busy, transfer::TransferSettings{});
    link = new LossyLink(clock, *engine);
    client = new TransferClient(*link, clock, ClientSettings{});
  }
  void teardown() override {
    CHECK_EQUAL(0, board.out_of_order_writes);
    delete client;
    delete link;
    delete engine;
  }

  void preload(std::uint8_t kind, const Bytes& b) { board.preload(kind, 1, b, oracle_crc32(b)); }
  void check_written(std::uint8_t kind, const Bytes& image, const Outcome& r) {
    CHECK_TRUE_TEXT(r.ok(), r.message.c_str());
    CHECK_EQUAL(1u, board.images.count(kind));
    CHECK_TRUE(board.images[kind].bytes == image);
    CHECK_EQUAL(oracle_crc32(image), board.images[kind].crc);
  }
  void check_read(const Bytes& image, const Image& got, const Outcome& r) {
    CHECK_TRUE_TEXT(r.ok(), r.message.c_str());
    CHECK_TRUE(got.bytes == image);
    CHECK_EQUAL(oracle_crc32(image), got.crc);
  }
};

}  // namespace

TEST_GROUP_BASE(TransferClient, TransferFixture){};

// ---- complete transfers --------------------------------------------------------------------------

TEST(TransferClient, WritesOfEverySizeArriveByteIdenticalWithoutAskingWhereTheyAre) {
  for (std::size_t n : {1u, 7u, 8u, 112u, 113u, 4000u}) {
    const Bytes image = random_image(n, static_cast<unsigned>(n));
    const std::uint32_t asked = client->counters().where_am_i;
    const std::uint32_t sent = client->counters().segments_sent;
    check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
    CHECK_EQUAL(asked, client->counters().where_am_i);  // a clean link needs no question
    CHECK_EQUAL(segments_of(n), client->counters().segments_sent - sent);
  }
  CHECK_EQUAL(6u, engine->counters().writes_committed);
}

TEST(TransferClient, ReadsOfEverySizeArriveByteIdenticalWithTheBoardsLayout) {
  for (std::size_t n : {1u, 7u, 8u, 112u, 113u, 4000u}) {
    const Bytes image = random_image(n, static_cast<unsigned>(n) + 100);
    board.preload(kKindKb, 3, image, oracle_crc32(image));
    Image got;
    check_read(image, got, client->read(kKindKb, got));
    CHECK_EQUAL(3, got.layout);
  }
  CHECK_EQUAL(6u, engine->counters().reads_completed);
  CHECK_EQUAL(0u, engine->counters().read_resends);
}

TEST(TransferClient, AWriteSendsAtMostSixteenSegmentsPastTheLastAcknowledgement) {
  const Bytes image = random_image(4000, 7);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_EQUAL(transfer::kWindowSegments, link->most_segments_past_ack);
}

TEST(TransferClient, AReadIsAcknowledgedEverySixteenSegmentsAndAtTheEnd) {
  const Bytes image = random_image(113 * 3, 8);  // 339 bytes: 49 segments
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  Image got;
  check_read(image, got, client->read(kKindKb, got));
  std::vector<std::uint32_t> acks;
  for (const RobotTransfer& m : link->delivered_up) {
    if (m.command == RobotTransferCommand::kWhereAmI) acks.push_back(m.offset);
  }
  const std::vector<std::uint32_t> expected{112, 224, 336, 339};
  CHECK_TRUE(acks == expected);
}

TEST(TransferClient, ListGivesEveryImageWithItsLayoutLengthAndCrc) {
  const Bytes kb = random_image(300, 1), config = random_image(352, 2);
  board.preload(kKindKb, 1, kb, oracle_crc32(kb));
  board.preload(kKindConfig, 1, config, oracle_crc32(config));
  std::vector<ListedImage> images;
  const Outcome r = client->list(images);
  CHECK_TRUE_TEXT(r.ok(), r.message.c_str());
  LONGS_EQUAL(2, images.size());
  CHECK_EQUAL(kKindKb, images[0].kind);
  CHECK_EQUAL(300u, images[0].length);
  CHECK_EQUAL(oracle_crc32(kb), images[0].crc);
  CHECK_EQUAL(kKindConfig, images[1].kind);
  CHECK_EQUAL(352u, images[1].length);
  CHECK_EQUAL(oracle_crc32(config), images[1].crc);
}

TEST(TransferClient, AnEmptyBoardListsNothing) {
  std::vector<ListedImage> images{ListedImage{}};
  CHECK_TRUE(client->list(images).ok());
  CHECK_TRUE(images.empty());
}

// ---- recovery: writes ----------------------------------------------------------------------------

TEST(TransferClient, AWriteRecoversALostSegmentByResendingFromTheAcknowledgedOffset) {
  const Bytes image = random_image(1000, 11);
  link->up = nth<RobotTransfer>(robot_segment(20), 1, Fate::kDrop);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_TRUE(engine->counters().segments_dropped > 0);
  CHECK_TRUE(client->counters().segments_resent >= 1);
  CHECK_TRUE(client->counters().segments_resent <= transfer::kWindowSegments);
}

TEST(TransferClient, AWriteRecoversALostAcknowledgementByAskingWhereItIs) {
  const Bytes image = random_image(500, 12);
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kAcknowledgement), 1, Fate::kDrop);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_EQUAL(1u, client->counters().where_am_i);
}

TEST(TransferClient, AWriteRecoversALostLastSegment) {
  const Bytes image = random_image(113, 13);  // 17 segments, the last of 1 byte
  link->up = nth<RobotTransfer>(robot_segment(16), 1, Fate::kDrop);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_TRUE(client->counters().where_am_i >= 1);
  CHECK_EQUAL(1u, client->counters().segments_resent);
}

TEST(TransferClient, AWriteRecoversReorderedAndDuplicatedSegments) {
  const Bytes image = random_image(700, 14);
  auto reorder = nth<RobotTransfer>(robot_segment(5), 1, Fate::kHold);
  auto duplicate = nth<RobotTransfer>(robot_segment(40), 1, Fate::kDuplicate);
  link->up = [=](RobotTransfer& m) {
    const Fate f = reorder(m);
    return f != Fate::kDeliver ? f : duplicate(m);
  };
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_TRUE(engine->counters().segments_dropped >= 2);
}

TEST(TransferClient, AWriteRecoversALostBeginAccepted) {
  const Bytes image = random_image(50, 15);
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kBeginAccepted), 1, Fate::kDrop);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_EQUAL(1u, client->counters().retries);
}

TEST(TransferClient, AWriteWhoseCommittedAnswerWasLostIsConfirmedByTheList) {
  const Bytes image = random_image(200, 16);
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kCommitted), 1, Fate::kDrop);
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_EQUAL(1, board.commits);  // committed once; the second end write found nothing open
  CHECK_EQUAL(1u, engine->counters().lists);
}

TEST(TransferClient, AnEndWriteRefusedBusyIsSentAgainUntilTheRobotIsStill) {
  const Bytes image = random_image(100, 17);
  int ends = 0;
  link->up = [&](RobotTransfer& m) {
    if (m.command == RobotTransferCommand::kEndWrite) busy.moving = ++ends < 3;  // busy for the first two
    return Fate::kDeliver;
  };
  check_written(kKindKb, image, client->write(kKindKb, 1, image.data(), image.size()));
  CHECK_EQUAL(3, ends);
  CHECK_EQUAL(2u, engine->counters().refused[static_cast<int>(TransferRefusal::kBusy)]);
}

// ---- recovery: reads -----------------------------------------------------------------------------

TEST(TransferClient, AReadRecoversALostSegment) {
  const Bytes image = random_image(1000, 21);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  link->down = nth<FtTransfer>(board_segment(20), 1, Fate::kDrop);
  Image got;
  check_read(image, got, client->read(kKindKb, got));
  CHECK_TRUE(client->counters().segments_ignored >= 1);
}

TEST(TransferClient, AReadRecoversALostAcknowledgement) {
  const Bytes image = random_image(1000, 22);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  link->up = nth<RobotTransfer>(robot_command(RobotTransferCommand::kWhereAmI), 1, Fate::kDrop);
  Image got;
  check_read(image, got, client->read(kKindKb, got));
  CHECK_TRUE(engine->counters().read_resends >= 1);
}

TEST(TransferClient, AReadRecoversALostLastSegmentAndALostLastAcknowledgement) {
  const Bytes image = random_image(113, 23);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  link->down = nth<FtTransfer>(board_segment(16), 1, Fate::kDrop);
  auto last_ack = nth<RobotTransfer>([](const RobotTransfer& m) {
    return m.command == RobotTransferCommand::kWhereAmI && m.offset == 113;
  }, 1, Fate::kDrop);
  link->up = last_ack;
  Image got;
  check_read(image, got, client->read(kKindKb, got));
  CHECK_EQUAL(1u, engine->counters().reads_completed);
}

TEST(TransferClient, AReadRecoversReorderedAndDuplicatedSegments) {
  const Bytes image = random_image(900, 24);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  auto reorder = nth<FtTransfer>(board_segment(3), 1, Fate::kHold);
  auto duplicate = nth<FtTransfer>(board_segment(30), 1, Fate::kDuplicate);
  link->down = [=](FtTransfer& m) {
    const Fate f = reorder(m);
    return f != Fate::kDeliver ? f : duplicate(m);
  };
  Image got;
  check_read(image, got, client->read(kKindKb, got));
}

TEST(TransferClient, AReadWhoseCommittedAnswerWasLostIsConfirmedByTheList) {
  const Bytes image = random_image(300, 28);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kCommitted), 1, Fate::kDrop);
  Image got;
  check_read(image, got, client->read(kKindKb, got));
  CHECK_EQUAL(1u, engine->counters().lists);
}

TEST(TransferClient, AReadWhoseListedCrcDiffersAfterALostCommitIsRefused) {
  const Bytes image = random_image(300, 29);
  board.preload(kKindKb, 1, image, oracle_crc32(image) ^ 1);
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kCommitted), 1, Fate::kDrop);
  Image got;
  const Outcome r = client->read(kKindKb, got);
  CHECK_EQUAL(static_cast<int>(Failure::kRefused), static_cast<int>(r.failure));
  CHECK_EQUAL(static_cast<int>(TransferRefusal::kOutOfSequence), static_cast<int>(r.reason));
}

TEST(TransferClient, AReadWhoseCommittedCrcDiffersIsReportedAsACrcMismatch) {
  const Bytes image = random_image(100, 25);
  board.preload(kKindKb, 1, image, oracle_crc32(image));
  board.images[kKindKb].crc ^= 1;  // the board's record of its CRC is wrong
  Image got;
  const Outcome r = client->read(kKindKb, got);
  CHECK_EQUAL(static_cast<int>(Failure::kCrcMismatch), static_cast<int>(r.failure));
  CHECK_TRUE_TEXT(contains(r.message, hex32(oracle_crc32(image))), r.message.c_str());
}

TEST(TransferClient, AListWithALostEntryIsAskedAgain) {
  preload(kKindKb, random_image(10, 26));
  preload(kKindConfig, random_image(20, 27));
  link->down = nth<FtTransfer>(board_command(FtTransferCommand::kListEntryCrc), 2, Fate::kDrop);
  std::vector<ListedImage> images;
  CHECK_TRUE(client->list(images).ok());
  LONGS_EQUAL(2, images.size());
  CHECK_EQUAL(2u, engine->counters().lists);
}

// ---- refusals ------------------------------------------------------------------------------------

TEST_GROUP_BASE(TransferClientRefusals, TransferFixture) {
  Outcome write_kb(std::size_t n, std::uint8_t kind = kKindKb, std::uint16_t layout = 1) {
    const Bytes image = random_image(n, 31);
    return client->write(kind, layout, image.data(), image.size());
  }
  void check_refused(const Outcome& r, TransferRefusal reason, std::uint32_t detail, const std::string& text) {
    CHECK_EQUAL(static_cast<int>(Failure::kRefused), static_cast<int>(r.failure));
    CHECK_EQUAL(static_cast<int>(reason), static_cast<int>(r.reason));
    CHECK_EQUAL(detail, r.detail);
    CHECK_TRUE_TEXT(contains(r.message, std::string("refused: ") + proto::to_string(reason) + " — "), r.message.c_str());
    CHECK_TRUE_TEXT(contains(r.message, text), r.message.c_str());
  }
};

TEST(TransferClientRefusals, UnknownKindNamesTheKindsTheBoardTakes) {
  check_refused(write_kb(10, 9), TransferRefusal::kUnknownKind, (1u << 1) | (1u << 3) | (1u << 8),
                "the board takes no image of kind 9; it takes kind 1 (kb), kind 3 (config), kind 8 (key)");
}

TEST(TransferClientRefusals, UnknownKindOfAReadNamesTheKindsReadBack) {
  Image got;
  check_refused(client->read(kKindKey, got), TransferRefusal::kUnknownKind, (1u << 1) | (1u << 3),
                "the board reads back no image of kind 8 (key); it reads back kind 1 (kb), kind 3 (config)");
}

TEST(TransferClientRefusals, LayoutVersionNamesTheLayoutTheBoardTakes) {
  check_refused(write_kb(10, kKindKb, 7), TransferRefusal::kLayoutVersion, 1,
                "the board does not read layout version 0x0007 of kind 1 (kb); it takes layout version 0x0001");
}

TEST(TransferClientRefusals, SizeAtBeginNamesTheLargestImage) {
  const Outcome r = write_kb(5000);
  check_refused(r, TransferRefusal::kSize, 4096, "");
  STRCMP_EQUAL("refused: size — the board takes at most 4096 bytes of kind 1 (kb)", r.message.c_str());
}

TEST(TransferClientRefusals, SizeOfAReadSaysTheBoardHoldsNoImage) {
  Image got;
  check_refused(client->read(kKindConfig, got), TransferRefusal::kSize, 0,
                "the board holds no image of kind 3 (config)");
}

TEST(TransferClientRefusals, CrcNamesBothCrcsAndNothingIsCommitted) {
  const Bytes image = random_image(300, 32);
  Bytes received = image;
  received[2 * 7 + 3] ^= 0x40;  // the link alters a byte of segment 2
  link->up = [](RobotTransfer& m) {
    if (m.command == RobotTransferCommand::kData && m.sequence == 2) m.data[3] ^= 0x40;
    return Fate::kDeliver;
  };
  const Outcome r = client->write(kKindKb, 1, image.data(), image.size());
  check_refused(r, TransferRefusal::kCrc, oracle_crc32(received),
                "the board computed CRC-32 " + hex32(oracle_crc32(received)) +
                    " over what it received, the image's is " + hex32(oracle_crc32(image)));
  CHECK_EQUAL(0u, board.images.count(kKindKb));
}

TEST(TransferClientRefusals, ConfigurationMismatchGivesTheBoardsWord) {
  board.commit_answer = refuse(TransferRefusal::kConfigurationMismatch, 0xC0FFEE);
  check_refused(write_kb(30), TransferRefusal::kConfigurationMismatch, 0xC0FFEE,
                "does not match the configuration the board runs (the board's word: 0x00C0FFEE)");
}

TEST(TransferClientRefusals, BusyAtBeginIsReportedAtOnce) {
  busy.moving = true;
  check_refused(write_kb(30), TransferRefusal::kBusy, 0, "a strategy moves the robot");
  CHECK_EQUAL(0u, client->counters().retries);
}

TEST(TransferClientRefusals, BusyAtTheEndIsReportedAfterItsRetries) {
  ClientSettings s;
  s.busy_retries = 2;
  TransferClient patient(*link, clock, s);
  link->up = [&](RobotTransfer& m) {
    if (m.command == RobotTransferCommand::kEndWrite) busy.moving = true;
    return Fate::kDeliver;
  };
  const Bytes image = random_image(30, 33);
  check_refused(patient.write(kKindKb, 1, image.data(), image.size()), TransferRefusal::kBusy, 0,
                "a strategy moves the robot");
  CHECK_EQUAL(3u, engine->counters().refused[static_cast<int>(TransferRefusal::kBusy)]);
}

TEST(TransferClientRefusals, StoreFullGivesTheRoomLeft) {
  board.begin_answer = refuse(TransferRefusal::kStoreFull, 1000);
  check_refused(write_kb(2000), TransferRefusal::kStoreFull, 1000, "the board's store has room for 1000 bytes only");
}

TEST(TransferClientRefusals, OutOfSequenceAfterTheBoardTimedOutSaysBeginAgain) {
  // Every robot frame after segment 20 is lost for 1.5 s: the board drops the write after 1 s.
  std::uint64_t lost_until = 0;
  link->up = [&](RobotTransfer& m) {
    if (lost_until == 0 && m.command == RobotTransferCommand::kData && m.sequence == 20) {
      lost_until = clock.now_us() + 1500000;
    }
    return clock.now_us() < lost_until ? Fate::kDrop : Fate::kDeliver;
  };
  ClientSettings s;
  s.max_retries = 10;  // the client keeps asking longer than the board waits
  TransferClient patient(*link, clock, s);
  const Bytes image = random_image(1000, 34);
  check_refused(patient.write(kKindKb, 1, image.data(), image.size()), TransferRefusal::kOutOfSequence,
                transfer::kNothingOpen, "the board has no transfer of kind 1 (kb) open (any more)");
  CHECK_EQUAL(1u, engine->counters().timeouts);
}

TEST(TransferClientRefusals, NotAuthenticatedNamesTheKind) {
  board.begin_answer = refuse(TransferRefusal::kNotAuthenticated, 0);
  check_refused(write_kb(16, kKindKey), TransferRefusal::kNotAuthenticated, 0,
                "an image of kind 8 (key) needs an authenticated session");
}

// ---- timeouts ------------------------------------------------------------------------------------

TEST(TransferClient, ABoardThatNeverAnswersIsATimeoutNotAHang) {
  link->down = [](FtTransfer&) { return Fate::kDrop; };
  const ClientSettings s{};
  const std::uint64_t bound = static_cast<std::uint64_t>(s.max_retries + 1) * s.answer_timeout_us + 10000;
  const Bytes image = random_image(100, 41);
  std::uint64_t start = clock.now_us();
  Outcome r = client->write(kKindKb, 1, image.data(), image.size());
  CHECK_EQUAL(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure));
  CHECK_TRUE_TEXT(contains(r.message, "timeout: the board did not answer begin write of kind 1 (kb)"), r.message.c_str());
  CHECK_TRUE(clock.now_us() - start <= bound);

  Image got;
  start = clock.now_us();
  r = client->read(kKindKb, got);
  CHECK_EQUAL(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure));
  CHECK_TRUE(clock.now_us() - start <= bound);

  std::vector<ListedImage> images;
  start = clock.now_us();
  r = client->list(images);
  CHECK_EQUAL(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure));
  CHECK_TRUE(clock.now_us() - start <= bound);
}

TEST(TransferClient, ABoardThatStopsAnsweringMidWriteIsATimeout) {
  link->down = [](FtTransfer& m) {
    return m.command == FtTransferCommand::kBeginAccepted ? Fate::kDeliver : Fate::kDrop;
  };
  const Bytes image = random_image(1000, 42);
  const Outcome r = client->write(kKindKb, 1, image.data(), image.size());
  CHECK_EQUAL(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure));
  CHECK_EQUAL(ClientSettings{}.max_retries, client->counters().where_am_i);
}

TEST(TransferClient, AWriteThatMakesNoProgressIsATimeoutThoughTheBoardAnswers) {
  // Every segment is lost; the board answers each where am I with offset 0.
  link->up = [](RobotTransfer& m) { return m.command == RobotTransferCommand::kData ? Fate::kDrop : Fate::kDeliver; };
  const ClientSettings s{};
  const Bytes image = random_image(500, 43);
  const std::uint64_t start = clock.now_us();
  const Outcome r = client->write(kKindKb, 1, image.data(), image.size());
  CHECK_EQUAL(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure));
  CHECK_TRUE(client->counters().where_am_i >= 1);
  CHECK_TRUE(clock.now_us() - start <= static_cast<std::uint64_t>(s.max_retries + 3) * s.answer_timeout_us);
}

TEST(TransferClient, AReadThatMakesNoProgressIsATimeoutThoughSegmentsKeepComing) {
  // Every segment arrives with a sequence one ahead: never the one expected.
  board.preload(kKindKb, 1, random_image(500, 44), 0);
  link->down = [](FtTransfer& m) {
    if (m.command == FtTransferCommand::kData) m.sequence = proto::segment_sequence(m.sequence + 1u);
    return Fate::kDeliver;
  };
  const ClientSettings s{};
  Image got;
  const std::uint64_t start = clock.now_us();
  const Outcome r = client->read(kKindKb, got);
  CHECK_EQUAL_TEXT(static_cast<int>(Failure::kTimeout), static_cast<int>(r.failure), r.message.c_str());
  CHECK_TRUE(client->counters().segments_ignored > transfer::kWindowSegments);
  CHECK_TRUE(clock.now_us() - start <= static_cast<std::uint64_t>(s.max_retries + 3) * s.answer_timeout_us);
}

TEST(TransferClient, AnEmptyImageIsRefusedBeforeAnythingIsSent) {
  const Outcome r = client->write(kKindKb, 1, nullptr, 0);
  CHECK_EQUAL(static_cast<int>(Failure::kBadRequest), static_cast<int>(r.failure));
  CHECK_EQUAL(0u, client->counters().frames_sent);
}

// ---- names ---------------------------------------------------------------------------------------

TEST_GROUP(ImageKinds){};

TEST(ImageKinds, KindsAreTakenByNameOrNumber) {
  const char* names[] = {"kb", "kb-network", "config", "som-map", "skill", "quality-rules", "policy", "key"};
  for (std::uint8_t k = 1; k <= 8; ++k) {
    CHECK_EQUAL(k, parse_kind(names[k - 1]).value_or(0));
    CHECK_EQUAL(k, parse_kind(std::to_string(k)).value_or(0));
    STRCMP_EQUAL(names[k - 1], kind_name(k));
  }
  CHECK_EQUAL(200, parse_kind("200").value_or(0));
  CHECK_FALSE(parse_kind("0").has_value());
  CHECK_FALSE(parse_kind("256").has_value());
  CHECK_FALSE(parse_kind("KB").has_value());
  CHECK_FALSE(parse_kind("3x").has_value());
  CHECK_FALSE(parse_kind("").has_value());
  STRCMP_EQUAL("kind 12", kind_label(12).c_str());
}
