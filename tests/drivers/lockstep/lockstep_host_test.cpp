// The host end of the lockstep link's flash transfers (ports/linux/sim/lockstep_host): what
// LockstepHost::flash_image() sends is what the board's LockstepLink programs, run by run, and a
// refusal comes back as an exception that names the E code.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/slcan/fake_serial_port.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep_board/lockstep_board.hpp"
#include "platform/ram_flash.hpp"
#include "sim/lockstep_host.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

// A board that is only the link and its flash: it opens like the SlcanBus and answers ticks.
class FlashOnlyBoard final : public sim::BoardStream {
 public:
  FlashOnlyBoard() { port_.written = "C\rS6\rO\r"; }
  void write(const std::string& bytes) override { port_.incoming += bytes; }
  bool read_some(std::string& into, int) override {
    for (int i = 0; i < 1000 && !port_.incoming.empty(); ++i) {
      if (link_.poll() == lockstep::LockstepLink::Event::kTick) (void)link_.answer_tick();
    }
    if (port_.written.empty()) return false;
    into += port_.written;
    port_.written.clear();
    return true;
  }
  std::string name() const override { return "flash-only board"; }

  const RamFlash& flash() const { return flash_; }
  const lockstep::LockstepCounters& counters() const { return link_.counters(); }

 private:
  test::FakeSerialPort port_;
  std::uint8_t bytes_[lockstep::kFlashSize];
  RamFlash flash_{bytes_, lockstep::kFlashBlocks, lockstep::kFlashBlockSize, lockstep::kFlashProgramUnit};
  lockstep::LockstepLink link_{port_, &flash_};
};

std::vector<std::uint8_t> erased_image() { return std::vector<std::uint8_t>(lockstep::kFlashSize, 0xFF); }

bool throws_naming(const std::function<void()>& f, const std::string& text) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return std::string(e.what()).find(text) != std::string::npos;
  }
  return false;
}

}  // namespace

TEST_GROUP(LockstepHostFlash) {
  FlashOnlyBoard board;
  sim::LockstepHost host{board, 1000};
};

TEST(LockstepHostFlash, EachRunOfProgrammedBytesGoesAsOneVerifiedTransfer) {
  std::vector<std::uint8_t> image = erased_image();
  for (std::size_t i = 0; i < 40; ++i) image[i] = static_cast<std::uint8_t>(i);
  image[100] = 0x12;                                        // a short erased gap: the same transfer
  for (std::size_t i = 20000; i < 20099; ++i) image[i] = 0xA5;  // far away: a second one (ends mid-unit)
  host.flash_image(image);
  CHECK_EQUAL(2u, host.counters().flash_transfers);
  CHECK_EQUAL(2u, board.counters().flash_transfers);
  std::vector<std::uint8_t> flashed(image.size());
  CHECK(Status::kOk == board.flash().read(0, flashed.data(), flashed.size()));
  CHECK(image == flashed);
  CHECK(host.tick(1000).empty());  // the session goes on as usual
}

TEST(LockstepHostFlash, AKbProvisioningImageIsTheStoresHeaderAndTheKb) {
  kb::KnowledgeBase base;
  const NormalisedWrench pattern = {kUnormHalf, kUnormHalf, kUnormOne, kUnormHalf, kUnormHalf, kUnormHalf};
  CHECK(Status::kOk == base.add(pattern, MotionPrimitive::kZPlus));
  const std::vector<std::uint8_t> image = sim::kb_provisioning_flash(base);
  CHECK_EQUAL(lockstep::kFlashSize, image.size());
  host.flash_image(image);
  CHECK_EQUAL(1u, host.counters().flash_transfers);
  CHECK(host.counters().flash_bytes < 200u);  // a 32-byte slot header and a one-entry KB
}

TEST(LockstepHostFlash, ARefusedTransferThrowsNamingTheErrorAndATickBeforeItToo) {
  std::vector<std::uint8_t> too_big(lockstep::kFlashSize + 8, 0x00);
  CHECK_TRUE(throws_naming([&] { host.flash_image(too_big); }, "E08 (flash range)"));

  FlashOnlyBoard ticked_board;
  sim::LockstepHost ticked{ticked_board, 1000};
  (void)ticked.tick(1000);
  std::vector<std::uint8_t> image = erased_image();
  image[0] = 0;
  CHECK_TRUE(throws_naming([&] { ticked.flash_image(image); }, "before the first tick"));
}
