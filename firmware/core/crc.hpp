// firmware/core/crc.hpp — the CRCs ftskill uses, one implementation each, table-driven.
//
//   crc8_j1850    poly 0x1D, MSB first (SAE J1850 / AUTOSAR CRC8). With init 0xFF and final
//                 XOR 0xFF it is the catalogued CRC-8/SAE-J1850 ("123456789" -> 0x4B); AUTOSAR
//                 E2E profile 1/11 use it with init 0x00 and no final XOR (see firmware/proto).
//   crc16_ccitt   poly 0x1021, MSB first, init 0xFFFF, no XOR (CRC-16/CCITT-FALSE,
//                 "123456789" -> 0x29B1): the TI ADS131M06 output-frame CRC (MODE.CRC_TYPE = 0).
//   crc32         poly 0x04C11DB7 reflected (0xEDB88320), init and XOR 0xFFFFFFFF (CRC-32/ISO-HDLC,
//                 "123456789" -> 0xCBF43926, as zlib): knowledge-base and flash images.
// Each *_update takes the running value so data can be fed in pieces; pass the init for the
// first piece and apply the final XOR yourself (the plain functions do both).
// Cost: one table look-up per byte; tables are constexpr in flash (256 B, 512 B, 1 KiB).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill {

std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* data, std::size_t len);
inline std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t len) {
  return static_cast<std::uint8_t>(crc8_j1850_update(0xFF, data, len) ^ 0xFFu);
}

std::uint16_t crc16_ccitt_update(std::uint16_t crc, const std::uint8_t* data, std::size_t len);
inline std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t len) { return crc16_ccitt_update(0xFFFF, data, len); }

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t len);
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t len) { return crc32_update(0xFFFFFFFFu, data, len) ^ 0xFFFFFFFFu; }

}  // namespace ftskill
