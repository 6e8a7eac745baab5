// ports/linux/canio/message_fields.hpp — every ftskill message as named fields (the DBC's signal
// names), for host tools: `ftskill can encode/decode`, the capture analyser, JSON output.
// tests/firmware/proto/dbc_test.cpp checks these names against docs/ftskill.dbc.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "platform/status.hpp"
#include "proto/messages.hpp"

namespace ftskill::canio {

struct FieldValue {
  const char* name;
  std::int64_t raw;  // the integer on the wire
  double physical;   // raw times the DBC factor (0.01 N, 0.001 N·m, 1/16384, 0.5 %)
  const char* text;  // value-table spelling ("X+", "insert", ...) or nullptr
};

// The fields of a decoded message in DBC signal order (Crc omitted).
std::vector<FieldValue> fields_of(const proto::AnyMessage& m);

// Builds a message of kind from name=raw pairs; fields not given are 0 (Counter, too; the
// encoder computes the CRC). Throws std::invalid_argument naming an unknown field.
proto::AnyMessage message_from_fields(proto::MessageKind kind, const std::vector<std::pair<std::string, std::int64_t>>& values);

// "FT_MOTION" -> kind; false for an unknown name.
bool kind_from_name(const std::string& name, proto::MessageKind& out);

}  // namespace ftskill::canio
