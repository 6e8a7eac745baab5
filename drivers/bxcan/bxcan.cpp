#include "bxcan/bxcan.hpp"

#include "core/bytes.hpp"

namespace ftskill::bxcan {

Result<std::uint32_t> bit_timing(std::uint32_t pclk_hz, std::uint32_t bitrate) {
  if (bitrate == 0) return Status::kInvalidArgument;
  // Preferred layouts first: 14 tq at 85.7 % is what two public F4 drivers use at 42 MHz.
  static constexpr std::uint8_t kTq[] = {14, 16, 15, 13, 12, 18, 20, 10, 8, 24, 25, 9, 11, 17, 19, 21, 22, 23};
  for (const std::uint8_t tq : kTq) {
    const std::uint64_t per_bit = static_cast<std::uint64_t>(bitrate) * tq;
    if (pclk_hz % per_bit != 0) continue;
    const std::uint64_t prescaler = pclk_hz / per_bit;
    if (prescaler < 1 || prescaler > 1024) continue;
    std::uint32_t bs1;
    std::uint32_t bs2;
    if (tq == 14) {
      bs1 = 11;
      bs2 = 2;
    } else {
      const std::uint32_t sample = (static_cast<std::uint32_t>(tq) * 875u + 500u) / 1000u;  // 1 + BS1
      bs1 = sample - 1;
      bs2 = tq - sample;
      if (bs2 < 1) {
        bs2 = 1;
        bs1 = tq - 2u;
      }
      if (bs2 > 8) continue;
      if (bs1 > 16) continue;
    }
    const std::uint32_t sjw = 1;
    return ((sjw - 1) << 24) | ((bs2 - 1) << 20) | ((bs1 - 1) << 16) | static_cast<std::uint32_t>(prescaler - 1);
  }
  return Status::kInvalidArgument;
}

bool BxCan::wait_for(std::uint32_t mask, bool set) {
  for (std::uint32_t i = 0; i < kMaxWaitPolls; ++i) {
    if (hook_ != nullptr) hook_(regs_, hook_context_);
    if (((regs_.MSR & mask) != 0) == set) return true;
  }
  return false;
}

Status BxCan::init(const BxCanConfig& config) {
  const Result<std::uint32_t> btr = bit_timing(config.pclk_hz, config.bitrate);
  if (!btr.ok() || config.accept_count > 8) return Status::kInvalidArgument;
  regs_.MCR = (regs_.MCR & ~bits::kMcrSleep) | bits::kMcrInrq;
  if (!wait_for(bits::kMsrSlak, false) || !wait_for(bits::kMsrInak, true)) return Status::kTimeout;
  std::uint32_t mcr = bits::kMcrInrq;  // TXFP 0 (by identifier), NART 0, RFLM 0, AWUM 0, TTCM 0
  if (config.auto_bus_off_recovery) mcr |= bits::kMcrAbom;
  regs_.MCR = mcr;
  regs_.BTR = btr.value() | (config.loopback ? (1u << 30) : 0u);
  configure_filters(config);
  regs_.IER = bits::kIerFmpie0 | bits::kIerFovie0 | bits::kIerEwgie | bits::kIerEpvie | bits::kIerBofie |
              bits::kIerLecie | bits::kIerErrie;
  regs_.MCR = mcr & ~bits::kMcrInrq;
  if (!wait_for(bits::kMsrInak, false)) return Status::kTimeout;
  return Status::kOk;
}

void BxCan::configure_filters(const BxCanConfig& config) {
  regs_.FMR |= bits::kFmrFinit;
  regs_.FA1R &= ~3u;  // banks 0 and 1 off while they change
  if (config.accept_count == 0) {
    regs_.FS1R |= 1u;    // bank 0: one 32-bit filter
    regs_.FM1R &= ~1u;   // mask mode
    regs_.FFA1R &= ~1u;  // FIFO 0
    regs_.filter[0].FR1 = 0;
    regs_.filter[0].FR2 = 0;  // mask 0: every id matches
    regs_.FA1R |= 1u;
  } else {
    // 16-bit list mode: STID[10:0] in bits 15:5, RTR 4 = 0, IDE 3 = 0. Unused slots repeat the
    // first id so they accept nothing new.
    for (std::uint32_t bank = 0; bank < 2; ++bank) {
      const std::uint32_t first = bank * 4;
      if (first >= config.accept_count) break;
      std::uint32_t ids[4];
      for (std::uint32_t k = 0; k < 4; ++k) {
        const std::uint32_t idx = first + k < config.accept_count ? first + k : 0;
        ids[k] = static_cast<std::uint32_t>(config.accept_ids[idx] & 0x7FFu) << 5;
      }
      regs_.FS1R &= ~(1u << bank);
      regs_.FM1R |= 1u << bank;
      regs_.FFA1R &= ~(1u << bank);
      regs_.filter[bank].FR1 = ids[0] | (ids[1] << 16);
      regs_.filter[bank].FR2 = ids[2] | (ids[3] << 16);
      regs_.FA1R |= 1u << bank;
    }
  }
  regs_.FMR &= ~bits::kFmrFinit;
}

Status BxCan::recover() {
  if (!bus_off()) return Status::kRefused;
  regs_.MCR |= bits::kMcrInrq;
  if (!wait_for(bits::kMsrInak, true)) return Status::kTimeout;
  regs_.MCR &= ~bits::kMcrInrq;  // leaves init mode after 128 x 11 recessive bits
  if (!wait_for(bits::kMsrInak, false)) return Status::kTimeout;
  return Status::kOk;
}

CanSendResult BxCan::send(const CanFrame& frame) {
  if (!frame.valid()) {
    ++counters_.tx_dropped;
    return CanSendResult::kError;
  }
  if (bus_off()) {
    ++counters_.tx_dropped;
    return CanSendResult::kBusOff;
  }
  const std::uint32_t tsr = regs_.TSR;
  for (std::uint32_t m = 0; m < 3; ++m) {
    if ((tsr & (bits::kTsrTme0 << m)) == 0) continue;
    BxCanRegisters::TxMailbox& box = regs_.tx[m];
    box.TDTR = frame.dlc;
    box.TDLR = get_le32(frame.data);  // the mailbox's data registers hold the bytes little-endian
    box.TDHR = get_le32(frame.data + 4);
    const std::uint32_t id = frame.extended ? (frame.id << 3) | bits::kTirIde : frame.id << 21;
    box.TIR = id | (frame.remote ? bits::kTirRtr : 0u) | bits::kTirTxrq;
    ++counters_.tx_frames;
    return CanSendResult::kSent;
  }
  ++counters_.tx_dropped;
  return CanSendResult::kQueueFull;
}

bool BxCan::receive(CanRxFrame& out) {
  const std::size_t head = ring_head_;
  if (head == ring_tail_) return false;
  out = ring_[head % kRxRing];
  ring_head_ = head + 1;
  ++counters_.rx_frames;
  return true;
}

void BxCan::service() {
  // Receive FIFO 0: the messages pending when the call starts (at most the three hardware slots).
  const std::uint32_t pending = regs_.RF0R & bits::kRfrFmpMask;
  for (std::uint32_t i = 0; i < pending; ++i) {
    const BxCanRegisters::RxFifo& box = regs_.rx[0];
    CanRxFrame rx;
    const std::uint32_t rir = box.RIR;
    rx.frame.extended = (rir & bits::kTirIde) != 0;
    rx.frame.remote = (rir & bits::kTirRtr) != 0;
    rx.frame.id = rx.frame.extended ? (rir >> 3) : (rir >> 21);
    const std::uint32_t dlc = box.RDTR & 0xFu;
    rx.frame.dlc = static_cast<std::uint8_t>(dlc > 8 ? 8 : dlc);
    put_le32(rx.frame.data, box.RDLR);
    put_le32(rx.frame.data + 4, box.RDHR);
    rx.timestamp_us = clock_.now_us();
    regs_.RF0R |= bits::kRfrRfom;  // release the output mailbox
    const std::size_t tail = ring_tail_;
    if (tail - ring_head_ >= kRxRing) {
      ++counters_.rx_overruns;
    } else {
      ring_[tail % kRxRing] = rx;
      ring_tail_ = tail + 1;
    }
  }
  if (regs_.RF0R & bits::kRfrFovr) {
    ++bxcan_counters_.fifo_overruns;
    ++counters_.rx_overruns;
    regs_.RF0R = bits::kRfrFovr;  // rc_w1
  }
  // Transmit mailboxes that finished.
  const std::uint32_t tsr = regs_.TSR;
  for (std::uint32_t m = 0; m < 3; ++m) {
    const std::uint32_t shift = 8 * m;
    if ((tsr & (bits::kTsrRqcp0 << shift)) == 0) continue;
    if (tsr & (bits::kTsrTxok0 << shift)) {
      ++bxcan_counters_.tx_ok;
    } else if (tsr & (bits::kTsrTerr0 << shift)) {
      ++bxcan_counters_.tx_errors;
      ++counters_.bus_errors;
    }
    regs_.TSR = bits::kTsrRqcp0 << shift;  // also clears TXOK, ALST, TERR
  }
  // Errors.
  const std::uint32_t esr = regs_.ESR;
  const std::uint32_t lec = (esr & bits::kEsrLecMask) >> bits::kEsrLecShift;
  if (lec != 0 && lec != 7) {
    ++counters_.bus_errors;
    bxcan_counters_.last_error_code = lec;
    regs_.ESR = (esr & ~bits::kEsrLecMask) | (7u << bits::kEsrLecShift);  // 7 = "set by software"
  }
  const bool off = (esr & bits::kEsrBoff) != 0;
  if (off && !was_bus_off_) ++counters_.bus_off_events;
  was_bus_off_ = off;
  const bool warning = (esr & bits::kEsrEwgf) != 0;
  if (warning && !was_warning_) ++bxcan_counters_.error_warning;
  was_warning_ = warning;
  const bool passive = (esr & bits::kEsrEpvf) != 0;
  if (passive && !was_passive_) ++bxcan_counters_.error_passive;
  was_passive_ = passive;
  regs_.MSR = bits::kMsrErri;  // rc_w1
}

}  // namespace ftskill::bxcan
