// tests/drivers/null_storage: an empty geometry and every access refused.
#include "CppUTest/TestHarness.h"
#include "null_storage/null_storage.hpp"

using namespace ftskill;

TEST_GROUP(NullStorage) {
  null_storage::NullStorage storage;
};

TEST(NullStorage, HasAnEmptyValidGeometry) {
  CHECK_EQUAL(0u, storage.size());
  CHECK_EQUAL(1u, storage.block_size());
  CHECK_EQUAL(1u, storage.program_unit());
}

TEST(NullStorage, RefusesEveryAccessTouchingNothing) {
  std::uint8_t byte = 0x5A;
  CHECK_TRUE(storage.read(0, &byte, 1) == Status::kNotSupported);
  CHECK_EQUAL(0x5A, byte);
  CHECK_TRUE(storage.read(0, &byte, 0) == Status::kNotSupported);
  CHECK_TRUE(storage.erase(0) == Status::kNotSupported);
  CHECK_TRUE(storage.program(0, &byte, 1) == Status::kNotSupported);
}
