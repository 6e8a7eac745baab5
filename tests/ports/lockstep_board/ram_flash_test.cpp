// tests/ports/lockstep_board: the RAM flash with NOR semantics (platform/ram_flash.hpp), the one
// RAM flash of the project: the lockstep board's, the simulation's, and the tests' flash fake's.
#include <cstdint>

#include "lockstep_board/lockstep_board.hpp"
#include "platform/ram_flash.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(RamFlash) {
  std::uint8_t bytes[256];
  RamFlash flash{bytes, 4, 64, 4};
};

TEST(RamFlash, StartsErasedWithTheGeometryItWasGiven) {
  CHECK_EQUAL(256u, flash.size());
  CHECK_EQUAL(64u, flash.block_size());
  CHECK_EQUAL(4u, flash.program_unit());
  std::uint8_t buf[256];
  CHECK(Status::kOk == flash.read(0, buf, sizeof buf));
  for (std::uint8_t b : buf) CHECK_EQUAL(0xFF, b);
  CHECK_EQUAL(65536u, lockstep::kFlashSize);
}

TEST(RamFlash, ProgramOnlyClearsBitsAndEraseSetsTheWholeBlock) {
  const std::uint8_t a[4] = {0xF0, 0x0F, 0xAA, 0xFF};
  const std::uint8_t b[4] = {0x3C, 0xFF, 0x55, 0x00};
  CHECK(Status::kOk == flash.program(64, a, 4));
  CHECK(Status::kOk == flash.program(64, b, 4));
  std::uint8_t out[4];
  CHECK(Status::kOk == flash.read(64, out, 4));
  CHECK_EQUAL(0x30, out[0]);
  CHECK_EQUAL(0x0F, out[1]);
  CHECK_EQUAL(0x00, out[2]);
  CHECK_EQUAL(0x00, out[3]);
  CHECK(Status::kOk == flash.program(0, a, 4));
  CHECK(Status::kOk == flash.erase(1));
  CHECK(Status::kOk == flash.read(64, out, 4));
  for (std::uint8_t v : out) CHECK_EQUAL(0xFF, v);
  CHECK(Status::kOk == flash.read(0, out, 4));
  CHECK_EQUAL(0xF0, out[0]);  // block 0 untouched
  CHECK_EQUAL(1u, flash.erases());
}

TEST(RamFlash, RefusesMisalignedAndOutOfRangeAccessChangingNothing) {
  const std::uint8_t z[8] = {};
  CHECK(Status::kInvalidArgument == flash.program(2, z, 4));
  CHECK(Status::kInvalidArgument == flash.program(0, z, 3));
  CHECK(Status::kOutOfRange == flash.program(252, z, 8));
  CHECK(Status::kOutOfRange == flash.erase(4));
  std::uint8_t out[8];
  CHECK(Status::kOutOfRange == flash.read(250, out, 8));
  CHECK(Status::kOutOfRange == flash.read(257, out, 0));
  CHECK(Status::kOk == flash.read(256, out, 0));
  CHECK(Status::kOk == flash.read(248, out, 8));
  for (std::uint8_t v : out) CHECK_EQUAL(0xFF, v);
}

TEST(RamFlash, ChecksAnswerWhatEraseAndProgramWouldRefuse) {
  CHECK(Status::kOk == flash.check_erase(3));
  CHECK(Status::kOutOfRange == flash.check_erase(4));
  CHECK(Status::kOk == flash.check_program(252, 4));
  CHECK(Status::kInvalidArgument == flash.check_program(1, 4));
  CHECK(Status::kOutOfRange == flash.check_program(256, 4));
  CHECK_EQUAL(0u, flash.erases());
}

TEST(RamFlash, InvalidGeometryLeavesAnEmptyFlashThatRefusesEverything) {
  std::uint8_t other[64];
  RamFlash odd(other, 2, 30, 4);  // a block is not a whole number of program units
  CHECK_EQUAL(0u, odd.size());
  const std::uint8_t z[4] = {};
  CHECK(Status::kOutOfRange == odd.program(0, z, 4));
  CHECK(Status::kOutOfRange == odd.erase(0));
}
