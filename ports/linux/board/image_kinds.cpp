#include "board/image_kinds.hpp"

#include <cstdio>
#include <cstdlib>

#include "config/board_config.hpp"
#include "som/som_monitor.hpp"
#include "transfer/transfer.hpp"

namespace ftskill::board {
namespace {

constexpr const char* kKindNames[kLastNamedKind] = {"kb",            "kb-network", "config", "som-map", "skill",
                                                    "quality-rules", "policy",     "key"};

std::string bytes(std::uint32_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

// A configuration mismatch, in the words of the kind's owner (docs/can-protocol.md, "The kinds
// this build takes"): a configuration record names the field and the rule it breaks; a map what
// in it does not fit the board.
std::string mismatch(std::uint8_t kind, std::uint32_t detail) {
  if (kind == 3) {
    const config::FieldError e = config::field_error_of_detail(detail);
    const std::string name = e.name != nullptr ? e.name : "field " + std::to_string(e.field);
    return "the board's configuration check refused " + name + " (" + config::to_string(e.problem) + ")";
  }
  if (kind == 4) {
    static constexpr const char* kAxes[] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz", "?", "?", "?", "?", "?", "?", "?",
                                            "?", "?", "?"};
    const som::MapMismatch m = som::map_mismatch_of_detail(detail);
    switch (m.fit) {
      case som::MapFit::kInputs: return "the map does not have the six F/T inputs the board feeds it";
      case som::MapFit::kScaling: return "the map was not trained with the fullscale scaling the board normalises with";
      case som::MapFit::kFullScaleMismatch: {
        char value[32];
        std::snprintf(value, sizeof value, "%.3f %s", m.full_scale_milli / 1000.0, m.axis < 3 ? "N" : "N m");
        return std::string("the map was trained with another full scale of ") + kAxes[m.axis] + " than the board's " +
               value;
      }
      default: break;
    }
  }
  return "the image does not match the configuration the board runs (the board's word: " + hex32(detail) + ")";
}

std::string explain(proto::TransferRefusal reason, std::uint32_t detail, std::uint8_t kind, Step step,
                    std::uint32_t ours) {
  using R = proto::TransferRefusal;
  const std::string k = kind_label(kind);
  switch (reason) {
    case R::kUnknownKind:
      if (step == Step::kBeginRead) {
        return "the board reads back no image of " + k + "; it reads back " + kinds_in_mask(detail);
      }
      return "the board takes no image of " + k + "; it takes " + kinds_in_mask(detail);
    case R::kLayoutVersion:
      return "the board does not read layout version " + layout_text(ours) + " of " + k +
             "; it takes layout version " + layout_text(detail);
    case R::kSize:
      switch (step) {
        case Step::kBeginWrite: return "the board takes at most " + bytes(detail) + " of " + k;
        case Step::kEndWrite: return "the board received only " + bytes(detail) + " of the image";
        case Step::kSegment: return "a segment went past the image's length of " + bytes(detail);
        case Step::kBeginRead:
        case Step::kRead: return "the board holds no image of " + k;
        default: return "detail " + std::to_string(detail);
      }
    case R::kCrc:
      return "the board computed CRC-32 " + hex32(detail) + " over what it received, the image's is " +
             hex32(ours) + " (a frame was corrupted on the way; nothing was applied)";
    case R::kConfigurationMismatch: return mismatch(kind, detail);
    case R::kBusy: return "a strategy moves the robot; send it again when the robot is still";
    case R::kStoreFull: return "the board's store has room for " + bytes(detail) + " only";
    case R::kOutOfSequence:
      if (detail == transfer::kNothingOpen) {
        return "the board has no transfer of " + k +
               " open (any more): it timed out, was replaced or the board restarted; begin again";
      }
      return "the board had sent up to offset " + std::to_string(detail) + " only";
    case R::kNotAuthenticated: return "an image of " + k + " needs an authenticated session";
  }
  return "detail " + std::to_string(detail);
}

}  // namespace

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", static_cast<unsigned>(v));
  return b;
}

std::string layout_text(std::uint32_t layout) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04X", static_cast<unsigned>(layout & 0xFFFFu));
  return b;
}

const char* kind_name(std::uint8_t kind) {
  return kind >= 1 && kind <= kLastNamedKind ? kKindNames[kind - 1] : nullptr;
}

std::string kind_label(std::uint8_t kind) {
  const char* name = kind_name(kind);
  std::string s = "kind " + std::to_string(kind);
  if (name != nullptr) s += std::string(" (") + name + ")";
  return s;
}

std::optional<std::uint8_t> parse_kind(const std::string& text) {
  for (std::uint8_t k = 1; k <= kLastNamedKind; ++k) {
    if (text == kKindNames[k - 1]) return k;
  }
  if (text.empty() || text.size() > 3) return std::nullopt;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  const long v = std::strtol(text.c_str(), nullptr, 10);
  if (v < 1 || v > 255) return std::nullopt;
  return static_cast<std::uint8_t>(v);
}

std::string kind_choices() {
  std::string s;
  for (std::uint8_t k = 1; k <= kLastNamedKind; ++k) {
    if (!s.empty()) s += ", ";
    s += std::string(kKindNames[k - 1]) + " (" + std::to_string(k) + ")";
  }
  return s;
}

std::string kinds_in_mask(std::uint32_t mask) {
  std::string s;
  for (std::uint8_t k = 0; k < 32; ++k) {
    if ((mask & (1u << k)) == 0) continue;
    if (!s.empty()) s += ", ";
    s += kind_label(k);
  }
  return s.empty() ? "none" : s;
}

std::string describe_refusal(proto::TransferRefusal reason, std::uint32_t detail, std::uint8_t kind, Step step,
                             std::uint32_t ours) {
  return std::string("refused: ") + proto::to_string(reason) + " — " + explain(reason, detail, kind, step, ours);
}

}  // namespace ftskill::board
