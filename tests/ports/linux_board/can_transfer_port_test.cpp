// The client's CAN port (ports/linux/board/can_transfer_port.hpp) on the in-process bus
// (drivers/can_sim): its frames go out on ROBOT_TRANSFER of the node, it takes FT_TRANSFER of the
// node only, and a whole write and read pass through it to the board's engine on another endpoint.
#include <cstdint>
#include <vector>

#include "board/can_transfer_port.hpp"
#include "board/transfer_client.hpp"
#include "can_sim/can_sim.hpp"
#include "doubles/fake_clock.hpp"
#include "ports/linux_board/ram_board.hpp"
#include "transfer/transfer.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

constexpr std::uint8_t kNode = 5;

class Still final : public transfer::BusyPredicate {
 public:
  bool robot_moving() const override { return false; }
};

}  // namespace

TEST_GROUP(CanTransferPort) {
  test::FakeClock clock{1000};
  can_sim::SimCanNetwork net{clock};
  test::RamBoard store;
  Still still;
  transfer::ImageTransfer* engine = nullptr;
  std::vector<std::uint32_t> ids_seen;  // identifiers the board's endpoint received

  void setup() override {
    store.capacities = {{1, 4096}};
    (void)net.endpoint(0);  // both ends on the bus before the first frame
    (void)net.endpoint(1);
    engine = new transfer::ImageTransfer(store, store, still, transfer::TransferSettings{});
  }
  void teardown() override { delete engine; }

  // The board's endpoint: decode ROBOT_TRANSFER of kNode, answer on the bus.
  void serve() {
    CanBus& bus = net.endpoint(1);
    CanRxFrame rx;
    while (bus.receive(rx)) {
      ids_seen.push_back(rx.frame.id);
      proto::RobotTransfer m{};
      if (proto::decode(rx.frame, kNode, m) == proto::DecodeResult::kOk) engine->on_robot(m, clock.now_us());
    }
    clock.advance_us(100);
    engine->poll(clock.now_us());
    proto::FtTransfer a{};
    while (engine->take_answer(a)) {
      CanFrame f;
      CHECK_TRUE(ok(proto::encode(a, kNode, f)));
      CHECK_TRUE(net.endpoint(1).send(f) == CanSendResult::kSent);
    }
  }
};

TEST(CanTransferPort, AWriteAndAReadPassOnTheNodesTransferIdentifiers) {
  board::CanTransferPort port(net.endpoint(0), kNode, [this] { serve(); }, 0);
  board::TransferClient client(port, clock);
  std::vector<std::uint8_t> image(500);
  for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<std::uint8_t>(i * 7);
  const board::Outcome w = client.write(1, 1, image.data(), image.size());
  CHECK_TRUE_TEXT(w.ok(), w.message.c_str());
  board::Image back;
  const board::Outcome r = client.read(1, back);
  CHECK_TRUE_TEXT(r.ok(), r.message.c_str());
  CHECK_TRUE(back.bytes == image);
  for (std::uint32_t id : ids_seen) CHECK_EQUAL(0x600u + kNode, id);
  CHECK_EQUAL(port.counters().sent, static_cast<std::uint32_t>(ids_seen.size()));
  CHECK_TRUE(port.counters().received > 0);
  CHECK_EQUAL(0u, client.counters().retries);
}

TEST(CanTransferPort, FramesOfOtherNodesAndMessagesAreCountedNotTaken) {
  board::CanTransferPort port(net.endpoint(0), kNode, {}, 0);
  proto::FtTransfer a{};
  a.command = proto::FtTransferCommand::kListEntry;
  CanFrame other_node, ours;
  CHECK_TRUE(ok(proto::encode(a, kNode + 1, other_node)));
  CHECK_TRUE(ok(proto::encode(a, kNode, ours)));
  CanFrame heartbeat{};
  heartbeat.id = 0x700 + kNode;
  heartbeat.dlc = 8;
  CanFrame malformed = ours;
  malformed.dlc = 5;
  CanBus& board_side = net.endpoint(1);
  CHECK_TRUE(board_side.send(other_node) == CanSendResult::kSent);
  CHECK_TRUE(board_side.send(heartbeat) == CanSendResult::kSent);
  CHECK_TRUE(board_side.send(malformed) == CanSendResult::kSent);
  CHECK_TRUE(board_side.send(ours) == CanSendResult::kSent);
  proto::FtTransfer got{};
  CHECK_TRUE(port.receive(got));
  CHECK_EQUAL(static_cast<int>(proto::FtTransferCommand::kListEntry), static_cast<int>(got.command));
  CHECK_FALSE(port.receive(got));
  CHECK_EQUAL(2u, port.counters().other);
  CHECK_EQUAL(1u, port.counters().malformed);
  CHECK_EQUAL(1u, port.counters().received);
}
