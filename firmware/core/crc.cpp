#include "core/crc.hpp"

namespace ftskill {

namespace {

struct Crc8Table {
  std::uint8_t v[256];
};
struct Crc16Table {
  std::uint16_t v[256];
};
struct Crc32Table {
  std::uint32_t v[256];
};

constexpr Crc8Table make_crc8() {
  Crc8Table t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int b = 0; b < 8; ++b) c = (c & 0x80u) ? ((c << 1) ^ 0x1Du) : (c << 1);
    t.v[i] = static_cast<std::uint8_t>(c);
  }
  return t;
}
constexpr Crc16Table make_crc16() {
  Crc16Table t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i << 8;
    for (int b = 0; b < 8; ++b) c = (c & 0x8000u) ? ((c << 1) ^ 0x1021u) : (c << 1);
    t.v[i] = static_cast<std::uint16_t>(c);
  }
  return t;
}
constexpr Crc32Table make_crc32() {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? ((c >> 1) ^ 0xEDB88320u) : (c >> 1);
    t.v[i] = c;
  }
  return t;
}

constexpr Crc8Table kCrc8 = make_crc8();
constexpr Crc16Table kCrc16 = make_crc16();
constexpr Crc32Table kCrc32 = make_crc32();

}  // namespace

std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) crc = kCrc8.v[crc ^ data[i]];
  return crc;
}

std::uint16_t crc16_ccitt_update(std::uint16_t crc, const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrc16.v[((crc >> 8) ^ data[i]) & 0xFFu]);
  }
  return crc;
}

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) crc = (crc >> 8) ^ kCrc32.v[(crc ^ data[i]) & 0xFFu];
  return crc;
}

}  // namespace ftskill
