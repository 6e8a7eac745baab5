// The board's identity as the robot asks for it (ports/linux/board/identity.hpp): ROBOT_COMMAND
// identify on the node's identifier, the four FT_IDENTITY rows back, against a fake board on the
// in-process bus that checks the command's E2E counter as the board does (proto::E2eCounterCheck).
#include <cstdint>
#include <functional>

#include "board/identity.hpp"
#include "can_sim/can_sim.hpp"
#include "doubles/fake_clock.hpp"
#include "proto/e2e.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

constexpr std::uint8_t kNode = 4;

bool taken(proto::CounterVerdict v) {
  return v != proto::CounterVerdict::kRepeated && v != proto::CounterVerdict::kWrongSequence;
}

}  // namespace

TEST_GROUP(Identity) {
  test::FakeClock clock{1000};
  can_sim::SimCanNetwork net{clock};
  proto::E2eCounterCheck counter_check;
  bool answer = true;
  int skip_row = -1;  // a row the board's answer loses once
  int identifies = 0;

  void setup() override {
    (void)net.endpoint(0);
    (void)net.endpoint(1);
  }

  proto::FtIdentity row(std::uint8_t r) {
    proto::FtIdentity f{};
    f.row = r;
    f.firmware_major = 1;
    f.firmware_minor = 4;
    f.firmware_patch = 2;
    f.protocol_version = 2;
    f.node_id = kNode;
    f.strategy = proto::StrategyId::kContactFormation;
    f.monitors = 0x01;
    for (std::uint8_t i = 0; i < proto::kCommitBytes; ++i) f.commit[i] = static_cast<std::uint8_t>(0x10 * i + 0x0A);
    f.configuration_flags = proto::kConfigurationFlagConfigured | proto::kConfigurationFlagPending;
    f.configuration_layout = 1;
    f.configuration_crc = 0xC0FFEE01u;
    f.image_count = 2;
    f.max_sector_erases = 1234;
    return f;
  }

  // The board: identify with a counter the check takes -> rows 0..3 (less a lost one, once).
  void serve() {
    clock.advance_us(100);
    CanRxFrame rx;
    while (net.endpoint(1).receive(rx)) {
      proto::RobotCommand c{};
      if (proto::decode(rx.frame, kNode, c) != proto::DecodeResult::kOk) continue;
      if (!taken(counter_check.check(c.counter)) || c.command != proto::RobotCommandCode::kIdentify) continue;
      ++identifies;
      if (!answer) continue;
      for (std::uint8_t r = 0; r < proto::kIdentityRows; ++r) {
        if (r == skip_row) {
          skip_row = -1;
          continue;
        }
        CanFrame f;
        CHECK_TRUE(ok(proto::encode(row(r), kNode, f)));
        CHECK_TRUE(net.endpoint(1).send(f) == CanSendResult::kSent);
      }
    }
  }

  board::IdentityOutcome ask(board::Identity& id) {
    return board::read_identity(net.endpoint(0), kNode, clock, [this] { serve(); }, board::ClientSettings{}, id);
  }
};

TEST(Identity, TheFourRowsGiveEveryField) {
  board::Identity id;
  const board::IdentityOutcome r = ask(id);
  CHECK_TRUE_TEXT(r.ok, r.message.c_str());
  CHECK_EQUAL(1u, r.asks);
  STRCMP_EQUAL("1.4.2", id.firmware_text().c_str());
  STRCMP_EQUAL("0a1a2a3a4a5a6a", id.commit_text().c_str());
  CHECK_EQUAL(2, id.protocol_version);
  CHECK_EQUAL(kNode, id.node_id);
  CHECK_EQUAL(static_cast<int>(proto::StrategyId::kContactFormation), static_cast<int>(id.strategy));
  CHECK_EQUAL(0x01, id.monitors);
  CHECK_TRUE(id.configured());
  CHECK_TRUE(id.configuration_pending());
  CHECK_EQUAL(1, id.configuration_layout);
  CHECK_EQUAL(0xC0FFEE01u, id.configuration_crc);
  CHECK_EQUAL(2, id.image_count);
  CHECK_EQUAL(1234u, id.max_sector_erases);
}

TEST(Identity, ABoardThatHeardAnotherToolsCountersTakesOneOfTheNextAsks) {
  // Another tool's identify with counter 5 came first: 0 and 1 are refused, 2 re-synchronises.
  CHECK_TRUE(taken(counter_check.check(5)));
  board::Identity id;
  const board::IdentityOutcome r = ask(id);
  CHECK_TRUE_TEXT(r.ok, r.message.c_str());
  CHECK_EQUAL(3u, r.asks);
  CHECK_EQUAL(1, identifies);
}

TEST(Identity, ALostRowIsAskedForAgain) {
  skip_row = 2;
  board::Identity id;
  const board::IdentityOutcome r = ask(id);
  CHECK_TRUE_TEXT(r.ok, r.message.c_str());
  CHECK_EQUAL(2u, r.asks);
  CHECK_EQUAL(0xC0FFEE01u, id.configuration_crc);
}

TEST(Identity, ABoardThatDoesNotAnswerIsATimeoutNamingTheRows) {
  answer = false;
  board::Identity id;
  const std::uint64_t start = clock.now_us();
  const board::IdentityOutcome r = ask(id);
  CHECK_FALSE(r.ok);
  STRCMP_CONTAINS("did not send FT_IDENTITY rows 0, 1, 2, 3 after identify (6 asks, 200 ms each)", r.message.c_str());
  const board::ClientSettings s{};
  CHECK_TRUE(clock.now_us() - start <= (s.max_retries + 1) * static_cast<std::uint64_t>(s.answer_timeout_us) + 1000);
}

TEST(Identity, TheCommitOfABuildWithoutGitIsUnknown) {
  board::Identity id;
  STRCMP_EQUAL("unknown", id.commit_text().c_str());
}
