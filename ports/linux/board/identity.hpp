// ports/linux/board/identity.hpp — the board's identity as the robot asks for it: ROBOT_COMMAND
// identify (code 10), then the four FT_IDENTITY rows (docs/can-protocol.md, "FT_IDENTITY (v2)").
// Host only; `ftskill board info` is its user, followed by the transfer's list for the images.
//
//   board::Identity id;
//   board::IdentityOutcome r = board::read_identity(can->bus(), node, clock, wait, settings, id);
//
// ROBOT_COMMAND is E2E-protected and the board checks its alive counter: the first frame after the
// board's start is taken, a repeat of the last counter or one out of sequence is refused, and two
// refused frames whose counters follow each other re-synchronise the next one. So each ask sends
// the next counter (0, 1, 2, ...): with at least 3 asks (max_retries >= 2) a board that heard
// another tool's commands before takes one. A robot controller that sends its own commands on the
// same bus at the same time shares that counter: ask for the identity while it is quiet.
// Rows are kept across asks; the outcome is ok once rows 0..3 all arrived. Every other frame on
// the bus is dropped. Bounded: (max_retries + 1) x answer_timeout_us.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "board/transfer_client.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "proto/messages.hpp"

namespace ftskill::board {

struct Identity {
  // Row 0
  std::uint8_t firmware_major = 0, firmware_minor = 0, firmware_patch = 0;
  std::uint8_t protocol_version = 0;
  std::uint8_t node_id = 0;
  proto::StrategyId strategy = proto::StrategyId::kNeuralNetwork;
  std::uint8_t monitors = 0;
  // Row 1
  std::uint8_t commit[proto::kCommitBytes] = {};
  // Row 2
  std::uint8_t configuration_flags = 0;
  std::uint16_t configuration_layout = 0;
  std::uint32_t configuration_crc = 0;
  // Row 3
  std::uint8_t image_count = 0;
  std::uint32_t max_sector_erases = 0;

  std::string firmware_text() const;  // "1.2.3"
  std::string commit_text() const;    // 14 hex digits, lower case; "unknown" when all zero
  bool configured() const { return (configuration_flags & proto::kConfigurationFlagConfigured) != 0; }
  bool configuration_pending() const { return (configuration_flags & proto::kConfigurationFlagPending) != 0; }
};

struct IdentityOutcome {
  bool ok = false;
  std::uint8_t rows = 0;  // bit r: row r arrived
  std::uint32_t asks = 0;
  std::string message;    // when not ok
};

// `wait` lets a little time pass and services the transport (as TransferPort::wait does).
IdentityOutcome read_identity(CanBus& bus, std::uint8_t node_id, const Clock& clock, const std::function<void()>& wait,
                              const ClientSettings& settings, Identity& out);

}  // namespace ftskill::board
