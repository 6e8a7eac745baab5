// ports/linux/board/image_kinds.hpp — the image kinds as the host tools name them, and the board's
// refusals of a transfer in words (docs/can-protocol.md, "Images over CAN (v2)", "What the detail
// holds").
//
//   kind 1 kb             knowledge base, provisioning form (what `ftskill kb import` writes)
//   kind 2 kb-network     knowledge base with its network
//   kind 3 config         configuration record (config::serialise()'s bytes)
//   kind 4 som-map        contact-state map
//   kind 5 skill          skill graph
//   kind 6 quality-rules  quality rules
//   kind 7 policy         stiffness policy
//   kind 8 key            key (written, never read back)
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "proto/messages.hpp"

namespace ftskill::board {

constexpr std::uint8_t kKindKb = 1;
constexpr std::uint8_t kKindKbNetwork = 2;
constexpr std::uint8_t kKindConfig = 3;
constexpr std::uint8_t kKindKey = 8;
constexpr std::uint8_t kLastNamedKind = 8;

// "kb", "kb-network", ... for kinds 1..8; nullptr for any other.
const char* kind_name(std::uint8_t kind);
// "kind 1 (kb)", or "kind 12" for a kind with no name.
std::string kind_label(std::uint8_t kind);
// A kind by name ("config") or by number 1..255 ("3"); nothing for anything else.
std::optional<std::uint8_t> parse_kind(const std::string& text);
// The accepted spellings, for help and error messages: "kb (1), kb-network (2), ...".
std::string kind_choices();
// The kinds whose bit is set in a refusal's mask (bit k: kind k), as labels: "kind 1 (kb), kind 3
// (config)"; "none" for an empty mask.
std::string kinds_in_mask(std::uint32_t mask);

// A CRC-32 or a detail word as the tools print it: "0x1234ABCD".
std::string hex32(std::uint32_t v);
// A layout version as the tools print it (docs/fuzzy.md writes them so): "0x0602".
std::string layout_text(std::uint32_t layout);

// Where a refusal came from: the detail word means something else in each (the table of the
// protocol page).
enum class Step : std::uint8_t { kBeginWrite, kSegment, kEndWrite, kBeginRead, kRead, kWhereAmI, kList };

// "refused: size — the board takes at most 4096 bytes of kind 1 (kb)": the reason's name (the
// DBC's spelling, proto::to_string) and its detail explained for the step it answered. `ours` is
// the robot's value the detail stands beside: the image's CRC-32 (reason CRC), the layout version
// it sent (reason layout version); ignored otherwise.
std::string describe_refusal(proto::TransferRefusal reason, std::uint32_t detail, std::uint8_t kind, Step step,
                             std::uint32_t ours = 0);

}  // namespace ftskill::board
