// The file-backed Storage behaves like flash and keeps its contents across a reopen, so the
// host port's flash image survives a restart of the program.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "file_storage/file_storage.hpp"
#include "persist/persist.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(FileStorage) {
  std::string path;
  void setup() override {
    path = std::string(FTSKILL_TEST_TMP) + "/flash_" + UtestShell::getCurrent()->getName().asCharString() + ".bin";
    std::remove(path.c_str());
  }
  void teardown() override { std::remove(path.c_str()); }
};

TEST(FileStorage, NewFileIsErased) {
  FileStorage s(2, 256, 4, false);
  CHECK_TRUE(ok(s.open(path)));
  CHECK_EQUAL(512u, s.size());
  std::vector<std::uint8_t> b(512);
  CHECK_TRUE(ok(s.read(0, b.data(), b.size())));
  for (std::uint8_t x : b) CHECK_EQUAL(0xFF, x);
}

TEST(FileStorage, ProgramOnlyClearsBitsAndEraseSetsThem) {
  FileStorage s(2, 256, 4, false);
  CHECK_TRUE(ok(s.open(path)));
  const std::uint8_t a[4] = {0xF0, 0x0F, 0xAA, 0xFF};
  const std::uint8_t b[4] = {0xCC, 0xFF, 0x0F, 0x00};
  CHECK_TRUE(ok(s.program(8, a, 4)));
  CHECK_TRUE(ok(s.program(8, b, 4)));
  std::uint8_t got[4];
  CHECK_TRUE(ok(s.read(8, got, 4)));
  CHECK_EQUAL(0xC0, got[0]);
  CHECK_EQUAL(0x0F, got[1]);
  CHECK_EQUAL(0x0A, got[2]);
  CHECK_EQUAL(0x00, got[3]);
  CHECK_TRUE(ok(s.erase(0)));
  CHECK_TRUE(ok(s.read(8, got, 4)));
  CHECK_EQUAL(0xFF, got[0]);
}

TEST(FileStorage, RejectsMisalignedAndOutOfRangeAccess) {
  FileStorage s(2, 256, 4, false);
  CHECK_TRUE(ok(s.open(path)));
  const std::uint8_t d[8] = {};
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(s.program(2, d, 4)));
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(s.program(0, d, 3)));
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(s.program(508, d, 8)));
  std::uint8_t out[8];
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(s.read(510, out, 4)));
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(s.erase(2)));
}

TEST(FileStorage, ClosedStorageReportsIoError) {
  FileStorage s(2, 256, 4, false);
  std::uint8_t out[4];
  CHECK_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(s.read(0, out, 4)));
  CHECK_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(s.open("/nonexistent/dir/flash.bin")));
}

TEST(FileStorage, ExistingFileOfAnotherSizeIsRefused) {
  {
    FileStorage s(2, 256, 4, false);
    CHECK_TRUE(ok(s.open(path)));
  }
  FileStorage other(4, 256, 4, false);
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(other.open(path)));
}

TEST(FileStorage, FlashImageSurvivesReopen) {
  const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  {
    FileStorage s(2, 256, 4);
    CHECK_TRUE(ok(s.open(path)));
    persist::FlashImageStore store(s);
    CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(store.mount()));
    CHECK_TRUE(ok(store.save(7, [&](persist::ImageWriter& w) { return w.write(payload.data(), payload.size()); })));
  }
  FileStorage s(2, 256, 4);
  CHECK_TRUE(ok(s.open(path)));
  persist::FlashImageStore store(s);
  CHECK_TRUE(ok(store.mount()));
  std::vector<std::uint8_t> back;
  CHECK_TRUE(ok(store.load([&](persist::ImageReader& r, const persist::ImageInfo& info) {
    CHECK_EQUAL(7, info.layout);
    back.resize(info.length);
    return r.read(back.data(), back.size());
  })));
  CHECK_TRUE(payload == back);
}
