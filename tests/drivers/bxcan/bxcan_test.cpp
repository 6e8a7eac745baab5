// bxCAN against a fake register block: a plain BxCanRegisters in RAM, plus a wait hook that
// acknowledges INRQ/SLEEP the way the controller does (MSR.INAK/SLAK follow MCR.INRQ/SLEEP).
#include <cstring>

#include "bxcan/bxcan.hpp"
#include "doubles/fake_clock.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::bxcan;

namespace {

struct FakeHardware {
  bool responds = true;  // false: a controller stuck (no transceiver, bus dominant)
  int waits = 0;
};

void hardware_hook(BxCanRegisters& r, void* ctx) {
  auto* hw = static_cast<FakeHardware*>(ctx);
  ++hw->waits;
  if (!hw->responds) return;
  r.MSR = (r.MCR & bits::kMcrInrq) ? (r.MSR | bits::kMsrInak) : (r.MSR & ~bits::kMsrInak);
  r.MSR = (r.MCR & bits::kMcrSleep) ? (r.MSR | bits::kMsrSlak) : (r.MSR & ~bits::kMsrSlak);
}

void reset_values(BxCanRegisters& r) {
  std::memset(static_cast<void*>(&r), 0, sizeof r);
  r.MCR = 0x00010002u;  // RM0090 reset values
  r.MSR = 0x00000C02u;
  r.TSR = 0x1C000000u;  // three empty mailboxes
  r.BTR = 0x01230000u;
  r.FMR = 0x2A1C0E01u;
}

}  // namespace

TEST_GROUP(BxCan) {
  BxCanRegisters regs;
  FakeHardware hw;
  test::FakeClock clock{777};
  BxCan* can = nullptr;
  void setup() override {
    reset_values(regs);
    can = new BxCan(regs, clock);
    can->set_wait_hook(hardware_hook, &hw);
  }
  void teardown() override { delete can; }
  BxCanConfig config() {
    BxCanConfig c;
    c.accept_ids[0] = 0x0A1;
    c.accept_ids[1] = 0x111;
    c.accept_ids[2] = 0x181;
    c.accept_ids[3] = 0x1A1;
    c.accept_ids[4] = 0x0A2;
    c.accept_count = 5;
    return c;
  }
};

TEST(BxCan, BitTimingAt42MHzMatchesTheReferenceWords) {
  CHECK_EQUAL(0x001A0005u, bit_timing(42000000, 500000).value());
  CHECK_EQUAL(0x001A0002u, bit_timing(42000000, 1000000).value());
  CHECK_EQUAL(0x001A000Bu, bit_timing(42000000, 250000).value());
  CHECK_TRUE(bit_timing(42000000, 0).status() == Status::kInvalidArgument);
  CHECK_TRUE(bit_timing(42000000, 333333).status() == Status::kInvalidArgument);
}

TEST(BxCan, EveryComputedTimingGivesTheRequestedRate) {
  // Independent check from the RM formula: bit = (1 + BS1 + BS2) * (BRP + 1) / PCLK.
  for (std::uint32_t rate : {10000u, 20000u, 50000u, 100000u, 125000u, 250000u, 500000u, 1000000u}) {
    const Result<std::uint32_t> btr = bit_timing(42000000, rate);
    CHECK_TRUE(btr.ok());
    const std::uint32_t brp = (btr.value() & 0x3FFu) + 1;
    const std::uint32_t bs1 = ((btr.value() >> 16) & 0xFu) + 1;
    const std::uint32_t bs2 = ((btr.value() >> 20) & 0x7u) + 1;
    CHECK_EQUAL(42000000u, rate * brp * (1 + bs1 + bs2));
    const double sample = static_cast<double>(1 + bs1) / (1 + bs1 + bs2);
    CHECK(sample > 0.75 && sample < 0.9);
  }
}

TEST(BxCan, InitWritesModeTimingFiltersAndInterruptsThenLeavesInitMode) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  CHECK_EQUAL(0u, regs.MCR & (bits::kMcrInrq | bits::kMcrSleep));
  CHECK_EQUAL(bits::kMcrAbom, regs.MCR & (bits::kMcrAbom | bits::kMcrTxfp | bits::kMcrNart));
  CHECK_EQUAL(0x001A0005u, regs.BTR);
  CHECK_EQUAL(0u, regs.MSR & bits::kMsrInak);
  CHECK_EQUAL(0u, regs.FMR & bits::kFmrFinit);
  CHECK_EQUAL(3u, regs.FA1R & 3u);   // banks 0 and 1 active
  CHECK_EQUAL(3u, regs.FM1R & 3u);   // list mode
  CHECK_EQUAL(0u, regs.FS1R & 3u);   // 16-bit
  CHECK_EQUAL(0u, regs.FFA1R & 3u);  // FIFO 0
  CHECK_EQUAL((0x0A1u << 5) | (0x111u << 21), regs.filter[0].FR1);
  CHECK_EQUAL((0x181u << 5) | (0x1A1u << 21), regs.filter[0].FR2);
  CHECK_EQUAL((0x0A2u << 5) | (0x0A1u << 21), regs.filter[1].FR1);
  CHECK(regs.IER & bits::kIerFmpie0);
  CHECK(regs.IER & bits::kIerBofie);
  CHECK(regs.IER & bits::kIerErrie);
}

TEST(BxCan, NoIdsMeansOneAcceptAllMaskFilter) {
  BxCanConfig c;
  c.bitrate = 1000000;
  CHECK_TRUE(can->init(c) == Status::kOk);
  CHECK_EQUAL(0x001A0002u, regs.BTR);
  CHECK_EQUAL(1u, regs.FS1R & 1u);
  CHECK_EQUAL(0u, regs.FM1R & 1u);
  CHECK_EQUAL(0u, regs.filter[0].FR2);
}

TEST(BxCan, InitTimesOutBoundedWhenTheControllerNeverAcknowledges) {
  hw.responds = false;
  CHECK_TRUE(can->init(config()) == Status::kTimeout);
  CHECK(hw.waits <= static_cast<int>(2 * BxCan::kMaxWaitPolls));
}

TEST(BxCan, InitRefusesARateWithoutTiming) {
  BxCanConfig c;
  c.bitrate = 333333;
  CHECK_TRUE(can->init(c) == Status::kInvalidArgument);
}

TEST(BxCan, SendFillsThreeMailboxesThenReportsQueueFull) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  CanFrame f;
  f.id = 0x101;
  f.dlc = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 + i);
  for (std::uint32_t m = 0; m < 3; ++m) {
    CHECK_TRUE(can->send(f) == CanSendResult::kSent);
    CHECK_EQUAL((0x101u << 21) | bits::kTirTxrq, regs.tx[m].TIR);
    CHECK_EQUAL(8u, regs.tx[m].TDTR);
    CHECK_EQUAL(0x13121110u, regs.tx[m].TDLR);
    CHECK_EQUAL(0x17161514u, regs.tx[m].TDHR);
    regs.TSR &= ~(bits::kTsrTme0 << m);  // the hardware marks the mailbox busy
  }
  CHECK_TRUE(can->send(f) == CanSendResult::kQueueFull);
  CHECK_EQUAL(3u, can->counters().tx_frames);
}

TEST(BxCan, ExtendedAndRemoteFramesUseIdeAndRtr) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  CanFrame f;
  f.id = 0x1ABCDEF;
  f.extended = true;
  f.remote = true;
  f.dlc = 2;
  CHECK_TRUE(can->send(f) == CanSendResult::kSent);
  CHECK_EQUAL((0x1ABCDEFu << 3) | bits::kTirIde | bits::kTirRtr | bits::kTirTxrq, regs.tx[0].TIR);
}

TEST(BxCan, ReceivedFrameIsReadFromFifoZeroAndReleased) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  regs.rx[0].RIR = 0x1A1u << 21;
  regs.rx[0].RDTR = 2 | (0x5u << 8);
  regs.rx[0].RDLR = 0x0000AA01u;
  regs.RF0R = 1;
  can->service();
  CHECK(regs.RF0R & bits::kRfrRfom);
  CanRxFrame rx;
  CHECK_TRUE(can->receive(rx));
  CHECK_EQUAL(0x1A1u, rx.frame.id);
  CHECK_EQUAL(2, rx.frame.dlc);
  CHECK_EQUAL(0x01, rx.frame.data[0]);
  CHECK_EQUAL(0xAA, rx.frame.data[1]);
  CHECK_EQUAL(777u, rx.timestamp_us);
  CHECK_FALSE(can->receive(rx));
}

TEST(BxCan, FifoOverrunAndRingOverrunAreCounted) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  regs.rx[0].RIR = 0x111u << 21;
  regs.rx[0].RDTR = 0;
  for (int i = 0; i < 12; ++i) {
    regs.RF0R = 3;
    can->service();
  }
  CHECK_EQUAL(4u, can->counters().rx_overruns);  // 36 frames into a 32-frame ring
  regs.RF0R = bits::kRfrFovr;
  can->service();
  CHECK_EQUAL(1u, can->bxcan_counters().fifo_overruns);
}

TEST(BxCan, FinishedMailboxesAreAcknowledgedAndTransmitErrorsCounted) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  regs.TSR = bits::kTsrRqcp0 | bits::kTsrTxok0 | ((bits::kTsrRqcp0 | bits::kTsrTerr0) << 8);
  can->service();
  CHECK_EQUAL(1u, can->bxcan_counters().tx_ok);
  CHECK_EQUAL(1u, can->bxcan_counters().tx_errors);
}

TEST(BxCan, BusOffRefusesSendsAndIsCountedOncePerTransition) {
  CHECK_TRUE(can->init(config()) == Status::kOk);
  regs.ESR = bits::kEsrBoff | bits::kEsrEpvf | bits::kEsrEwgf | (255u << 16) | (3u << bits::kEsrLecShift);
  can->service();
  can->service();
  CHECK_TRUE(can->bus_off());
  CHECK_EQUAL(1u, can->counters().bus_off_events);
  CHECK_EQUAL(3u, can->bxcan_counters().last_error_code);
  CHECK_EQUAL(1u, can->bxcan_counters().error_passive);
  CHECK_EQUAL(255, can->transmit_error_count());
  CanFrame f;
  f.id = 0x91;
  CHECK_TRUE(can->send(f) == CanSendResult::kBusOff);
  regs.ESR = 0;  // ABOM: the controller recovered by itself
  can->service();
  CHECK_FALSE(can->bus_off());
  CHECK_TRUE(can->send(f) == CanSendResult::kSent);
}

TEST(BxCan, ManualRecoveryTogglesInitModeOnlyWhenBusOff) {
  BxCanConfig c = config();
  c.auto_bus_off_recovery = false;
  CHECK_TRUE(can->init(c) == Status::kOk);
  CHECK_EQUAL(0u, regs.MCR & bits::kMcrAbom);
  CHECK_TRUE(can->recover() == Status::kRefused);
  regs.ESR = bits::kEsrBoff;
  const int waits_before = hw.waits;
  CHECK_TRUE(can->recover() == Status::kOk);
  CHECK(hw.waits > waits_before);
  CHECK_EQUAL(0u, regs.MCR & bits::kMcrInrq);
}
