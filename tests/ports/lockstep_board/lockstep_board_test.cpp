// tests/ports/lockstep_board: the board side of the lockstep protocol, one loop for the QEMU
// image and the host's in-process board: it opens the SLCAN channel, builds the Application at K
// (or at the first tick), answers each tick after the frames it sent, refuses a late K, and
// writes the report at X before the caller answers it.
#include <string>

#include "app/cell_config.hpp"
#include "drivers/slcan/fake_serial_port.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep_board/lockstep_board.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using lockstep::LockstepLink;

namespace {

std::string tick_line(std::uint64_t time_us) {
  char line[lockstep::kMaxLine];
  return std::string(line, lockstep::encode_tick(time_us, line, sizeof line));
}

std::string cell_line() {
  char text[kCellTextMax];
  const std::size_t n = encode_cell_parameters(CellParameters{}, text, sizeof text);
  return "K" + std::string(text, n) + "\r";
}

// Serves until the link has nothing complete left; returns the last event that was not kNone.
LockstepLink::Event serve_all(lockstep::LockstepBoard& board, test::FakeSerialPort& link) {
  LockstepLink::Event last = LockstepLink::Event::kNone;
  for (int i = 0; i < 100; ++i) {
    const LockstepLink::Event e = board.serve();
    if (e != LockstepLink::Event::kNone) last = e;
    if (e == LockstepLink::Event::kNone && link.incoming.empty()) break;
  }
  return last;
}

}  // namespace

TEST_GROUP(LockstepBoard) {
  test::FakeSerialPort link;
  test::FakeSerialPort console;
  lockstep::LockstepBoard* board = nullptr;
  void setup() override { board = new lockstep::LockstepBoard(link, console); }
  void teardown() override { delete board; }
};

TEST(LockstepBoard, StartOpensTheSlcanChannel) {
  board->start();
  STRCMP_EQUAL("C\rS6\rO\r", link.written.c_str());
  CHECK_TRUE(board->application() == nullptr);
  CHECK_EQUAL(lockstep::kFlashSize, board->flash().size());
}

TEST(LockstepBoard, BuildsTheApplicationAtTheCellRecordAndRefusesASecond) {
  board->start();
  link.written.clear();
  link.incoming = cell_line();
  CHECK(LockstepLink::Event::kCell == serve_all(*board, link));
  CHECK_TRUE(board->application() != nullptr);
  STRCMP_EQUAL("", link.written.c_str());
  link.incoming = cell_line();
  CHECK(LockstepLink::Event::kCell == serve_all(*board, link));
  STRCMP_EQUAL("E06\r", link.written.c_str());
}

TEST(LockstepBoard, FirstTickBuildsTheApplicationAndEveryTickIsAnsweredLast) {
  board->start();
  link.written.clear();
  link.incoming = tick_line(1000);
  CHECK(LockstepLink::Event::kTick == serve_all(*board, link));
  CHECK_TRUE(board->application() != nullptr);
  const std::string answer = tick_line(1000);
  CHECK_TRUE(link.written.size() >= answer.size());
  STRCMP_EQUAL(answer.c_str(), link.written.substr(link.written.size() - answer.size()).c_str());
  CHECK_EQUAL(1u, board->link().counters().ticks);
}

TEST(LockstepBoard, EndWritesTheReportAndLeavesTheAnswerToTheCaller) {
  board->start();
  link.incoming = tick_line(1000);
  (void)serve_all(*board, link);
  link.written.clear();
  console.written.clear();
  link.incoming = "X\r";
  CHECK(LockstepLink::Event::kEnd == serve_all(*board, link));
  CHECK_TRUE(!console.written.empty());
  STRCMP_EQUAL("", link.written.c_str());
  CHECK(Status::kOk == board->answer_end());
  STRCMP_EQUAL("X\r", link.written.c_str());
}
