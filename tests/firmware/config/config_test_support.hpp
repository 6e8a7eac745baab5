// tests/firmware/config/config_test_support.hpp — what the config suites share: a record for a
// real-looking cell with every field off its default, images built by hand (the test's own
// layout code, so parse() is checked against the layout the header states), and words of floats.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "config/board_config.hpp"
#include "core/bytes.hpp"
#include "core/crc.hpp"

namespace ftskill::config::fixture {

// The float-bits helpers are core's (core/bytes.hpp), under the names the tests read.
inline std::uint32_t bits(float f) { return float_bits(f); }
inline float from_bits(std::uint32_t u) { return bits_float(u); }

// Sets a field by name through the text form; fails the test on a refusal.
void set(BoardConfig& c, const char* name, const char* text);

// A record with every field away from its default and valid: eight channels, an ATI-like matrix
// (diagonal-dominant with cross terms), offsets, a peg, other limits, steps, node id, bit rate.
BoardConfig a_cell_record();

// An image as the header lays it out: magic, format, count, the words, CRC-32 of the rest.
std::vector<std::uint8_t> image_of(const std::vector<std::uint32_t>& words, std::uint16_t format = kImageFormat,
                                   std::uint32_t magic = kImageMagic);
// The words of every field of c, in table order.
std::vector<std::uint32_t> words_of(const BoardConfig& c);

}  // namespace ftskill::config::fixture
