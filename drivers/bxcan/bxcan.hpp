// drivers/bxcan/bxcan.hpp — the STM32F4 bxCAN controller (CAN1) as a CanBus.
//
// Register facts: RM0090 ch. 32 (docs/datasheet-facts.md, "bxCAN"). The driver takes the register
// block by reference, so tests hand it a plain struct (a fake register block) and the board hands
// it `*reinterpret_cast<BxCanRegisters*>(stm32f405::kCan1Base)` (drivers/stm32f405_map).
//
// Integration (board):
//   BxCan can(regs, clock);                       // static instance
//   can.init(BxCanConfig{.bitrate = 500000, .accept_ids = {0x0A1, 0x111, 0x181, 0x1A1}, ...});
//   CAN1_RX0 and CAN1_SCE interrupts call can.service(); or call it from the 1 ms task.
//   The application uses send()/receive() (CanBus).
// Thread model: service() (interrupt) is the only producer of the receive ring and receive() the
// only consumer (single-producer single-consumer, indices written by one side each). send() and
// recover() are called from thread level only.
//
// Behaviour:
//   - init(): leaves sleep, enters init mode (waits for INAK, bounded: kTimeout), sets MCR
//     (ABOM per config, TXFP = 0 so the three mailboxes go out lowest identifier first, NART = 0,
//     RFLM = 0), BTR from the 42 MHz APB1 clock, the acceptance filters, IER (FIFO 0 message
//     pending and overrun, error, bus-off, error passive/warning), then normal mode (waits for
//     INAK = 0, which needs 11 recessive bits on the bus: kTimeout when the bus is stuck).
//   - filters: up to 8 standard ids in 16-bit list mode (4 per bank, banks 0-1, FIFO 0); no ids
//     means one bank in 32-bit mask mode that accepts everything.
//   - send(): first empty mailbox of three (TSR.TME) or kQueueFull; kBusOff while ESR.BOFF.
//   - service(): drains RX FIFO 0 into a 32-frame ring (overrun of the ring or FOVR0 counted),
//     acknowledges finished mailboxes (TERR counted as a bus error), counts last-error-code
//     changes and bus-off transitions.
//   - bus-off: with auto_bus_off_recovery (ABOM = 1, default) the controller recovers by itself
//     after 128 occurrences of 11 recessive bits (ISO 11898-1); otherwise recover() requests it
//     (INRQ set then cleared; the same 128 x 11 bits apply).
// Cost: send O(1); service O(frames pending) ; init bounded by kMaxWaitPolls register reads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "platform/status.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

namespace ftskill::bxcan {

struct BxCanRegisters {
  struct TxMailbox {
    volatile std::uint32_t TIR, TDTR, TDLR, TDHR;
  };
  struct RxFifo {
    volatile std::uint32_t RIR, RDTR, RDLR, RDHR;
  };
  struct FilterBank {
    volatile std::uint32_t FR1, FR2;
  };
  volatile std::uint32_t MCR, MSR, TSR, RF0R, RF1R, IER, ESR, BTR;
  std::uint32_t reserved0[88];
  TxMailbox tx[3];
  RxFifo rx[2];
  std::uint32_t reserved1[12];
  volatile std::uint32_t FMR, FM1R, reserved2, FS1R, reserved3, FFA1R, reserved4, FA1R;
  std::uint32_t reserved5[8];
  FilterBank filter[28];
};
static_assert(offsetof(BxCanRegisters, BTR) == 0x1C, "BTR offset");
static_assert(offsetof(BxCanRegisters, tx) == 0x180, "TI0R offset");
static_assert(offsetof(BxCanRegisters, rx) == 0x1B0, "RI0R offset");
static_assert(offsetof(BxCanRegisters, FMR) == 0x200, "FMR offset");
static_assert(offsetof(BxCanRegisters, FA1R) == 0x21C, "FA1R offset");
static_assert(offsetof(BxCanRegisters, filter) == 0x240, "F0R1 offset");

constexpr std::uintptr_t kCan1Base = stm32f405::kCan1Base;

// Register bits used (RM0090 §32.9).
namespace bits {
constexpr std::uint32_t kMcrInrq = 1u << 0, kMcrSleep = 1u << 1, kMcrTxfp = 1u << 2, kMcrRflm = 1u << 3,
                        kMcrNart = 1u << 4, kMcrAwum = 1u << 5, kMcrAbom = 1u << 6, kMcrTtcm = 1u << 7;
constexpr std::uint32_t kMsrInak = 1u << 0, kMsrSlak = 1u << 1, kMsrErri = 1u << 2;
constexpr std::uint32_t kTsrRqcp0 = 1u << 0, kTsrTxok0 = 1u << 1, kTsrTerr0 = 1u << 3, kTsrTme0 = 1u << 26;
constexpr std::uint32_t kRfrFmpMask = 3u, kRfrFull = 1u << 3, kRfrFovr = 1u << 4, kRfrRfom = 1u << 5;
constexpr std::uint32_t kIerFmpie0 = 1u << 1, kIerFovie0 = 1u << 3, kIerEwgie = 1u << 8, kIerEpvie = 1u << 9,
                        kIerBofie = 1u << 10, kIerLecie = 1u << 11, kIerErrie = 1u << 15;
constexpr std::uint32_t kEsrEwgf = 1u << 0, kEsrEpvf = 1u << 1, kEsrBoff = 1u << 2, kEsrLecShift = 4,
                        kEsrLecMask = 7u << 4;
constexpr std::uint32_t kTirTxrq = 1u << 0, kTirRtr = 1u << 1, kTirIde = 1u << 2;
constexpr std::uint32_t kFmrFinit = 1u << 0;
}  // namespace bits

// BTR for a bit rate from the APB1 clock: 14 time quanta (BS1 11, BS2 2, SJW 1, sample point
// 85.7 %) when the prescaler divides exactly, else the nearest 8..25-tq layout with a sample point
// near 87.5 %. kInvalidArgument when no exact prescaler 1..1024 exists.
// 42 MHz: 500 kbit/s -> 0x001A0005, 1 Mbit/s -> 0x001A0002.
Result<std::uint32_t> bit_timing(std::uint32_t pclk_hz, std::uint32_t bitrate);

struct BxCanConfig {
  std::uint32_t pclk_hz = 42000000;
  std::uint32_t bitrate = 500000;
  std::uint16_t accept_ids[8] = {};
  std::uint8_t accept_count = 0;  // 0 = accept everything
  bool auto_bus_off_recovery = true;
  bool loopback = false;  // BTR.LBKM (bench tests without a transceiver)
};

struct BxCanCounters {
  std::uint32_t tx_ok = 0;
  std::uint32_t tx_errors = 0;       // TERR on a mailbox
  std::uint32_t fifo_overruns = 0;   // FOVR0 (hardware FIFO full)
  std::uint32_t last_error_code = 0; // the LEC seen last (1 stuff .. 6 CRC)
  std::uint32_t error_warning = 0;   // transitions into EWGF
  std::uint32_t error_passive = 0;   // transitions into EPVF
};

class BxCan final : public CanBus {
 public:
  static constexpr std::size_t kRxRing = 32;
  static constexpr std::uint32_t kMaxWaitPolls = 100000;
  // Test seam: called on every poll of a bounded wait, so a fake register block can act like the
  // hardware (acknowledge INRQ, SLEEP). nullptr on the board.
  using WaitHook = void (*)(BxCanRegisters& regs, void* context);

  BxCan(BxCanRegisters& regs, const Clock& clock) : regs_(regs), clock_(clock) {}
  void set_wait_hook(WaitHook hook, void* context) {
    hook_ = hook;
    hook_context_ = context;
  }

  // kInvalidArgument: no bit timing for the rate or more than 8 ids; kTimeout: INAK never came.
  Status init(const BxCanConfig& config);
  // Manual bus-off recovery (ABOM = 0): kRefused when not bus-off; kTimeout when INAK does not follow.
  Status recover();
  void service();

  CanSendResult send(const CanFrame& frame) override;
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return counters_; }
  bool bus_off() const override { return (regs_.ESR & bits::kEsrBoff) != 0; }
  const BxCanCounters& bxcan_counters() const { return bxcan_counters_; }
  std::uint8_t transmit_error_count() const { return static_cast<std::uint8_t>(regs_.ESR >> 16); }
  std::uint8_t receive_error_count() const { return static_cast<std::uint8_t>(regs_.ESR >> 24); }

 private:
  bool wait_for(std::uint32_t mask, bool set);
  void configure_filters(const BxCanConfig& config);

  BxCanRegisters& regs_;
  const Clock& clock_;
  WaitHook hook_ = nullptr;
  void* hook_context_ = nullptr;
  CanRxFrame ring_[kRxRing] = {};
  volatile std::size_t ring_head_ = 0;  // written by receive() only
  volatile std::size_t ring_tail_ = 0;  // written by service() only
  bool was_bus_off_ = false;
  bool was_warning_ = false;
  bool was_passive_ = false;
  CanCounters counters_;
  BxCanCounters bxcan_counters_;
};

}  // namespace ftskill::bxcan
