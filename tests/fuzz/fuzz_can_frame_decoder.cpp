// Fuzz target: the CAN frame decoder (firmware/proto/messages.hpp decode_any).
// Input: [id lo][id hi (3 bits) | ext | rtr][dlc 0..15][node][8 data bytes].
// Properties: never crashes or trips a contract; a frame that decodes re-encodes, and the
// re-encoded frame decodes to a message that encodes to the same frame (a fixed point).
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "proto/messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill;
  if (size < 4) return 0;
  CanFrame f;
  f.extended = (data[1] & 0x08) != 0;
  f.remote = (data[1] & 0x10) != 0;
  f.id = static_cast<std::uint32_t>(data[0] | ((data[1] & 0x07) << 8));
  if (f.extended) f.id |= static_cast<std::uint32_t>(data[1] >> 5) << 11;
  f.dlc = static_cast<std::uint8_t>(data[2] & 0x0F);
  const auto node = static_cast<std::uint8_t>(data[3] & 0x1F);
  const std::size_t n = size - 4 < 8 ? size - 4 : 8;
  std::memcpy(f.data, data + 4, n);

  proto::AnyMessage m{};
  if (proto::decode_any(f, node, m) != proto::DecodeResult::kOk) return 0;
  CanFrame again;
  if (proto::encode_any(m, node, again) != Status::kOk) std::abort();  // a decoded message must encode
  proto::AnyMessage m2{};
  if (proto::decode_any(again, node, m2) != proto::DecodeResult::kOk) std::abort();
  CanFrame third;
  if (proto::encode_any(m2, node, third) != Status::kOk || !(third == again)) std::abort();
  return 0;
}
