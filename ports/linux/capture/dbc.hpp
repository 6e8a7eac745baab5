// ports/linux/capture/dbc.hpp — a DBC (Vector CANdb++) reader and signal decoder (host-only).
//
//   Dbc db = parse_dbc_file("docs/ftskill.dbc");      // throws DbcError only when it cannot open it
//   for (const auto& w : db.warnings) ...               // "FILE:LINE:COL: what", the defects it read past
//   const DbcMessage* m = db.find(0x181, false);
//   double v = m->signals[0].decode(frame.data, frame.len);
//
// Understood: VERSION, NS_ (skipped), BS_, BU_, BO_ (id, name, length up to 64, transmitter), SG_
// (start bit, length, @1 Intel / @0 Motorola, + unsigned / - signed, (factor,offset), [min|max],
// "unit", receivers), multiplexing: simple (`M` and `mN` signals present when it holds N) and
// extended (`mNM` switches inside switches, SG_MUL_VAL_ with value ranges per signal), CM_ on the
// network, nodes, messages and signals, VAL_ (value descriptions, or the name of a VAL_TABLE_),
// VAL_TABLE_, SIG_VALTYPE_ (1 = IEEE float, 2 = double), BA_DEF_/BA_DEF_DEF_/BA_ (numbers and
// strings, kept as text per message/signal). Every other statement is skipped to its ';'.
// Extended ids carry bit 31 in BO_ as DBC files write them; an id above 0x7FF without it is taken
// as extended with a warning. The pseudo-message VECTOR__INDEPENDENT_SIG_MSG (signals of no
// message) is skipped.
// Text: UTF-8 (a byte-order mark is dropped) or, when the file is not valid UTF-8, Windows-1252
// (what CANdb++ writes), converted to UTF-8; `encoding` says which.
// Defects: the reader warns (`warnings`, "FILE:LINE:COL: what") and goes on with the next
// statement: a statement it cannot read is skipped; a missing ';' before the next line's keyword
// is noted and the statement kept; a second message with an id already used, a signal that lies
// beyond its message or with an impossible length, a float signal of the wrong length are dropped
// (or their float type) with a warning. Nothing makes the whole file unreadable.
// Bit numbering follows the DBC convention: Intel start = least significant bit; Motorola start
// = most significant bit, counted 7..0 within byte 0, 15..8 within byte 1 and so on.
// Cost: parsing O(file); decode O(1) (one 8-byte load) for a signal within eight consecutive bytes,
// O(length) for one spanning nine.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace ftskill::capture {

class DbcError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DbcSignal {
  // What decoding reads, first and together (one cache line; the text below it is for reports).
  unsigned start_bit = 0;
  unsigned length = 1;
  unsigned lowest_byte = 0, highest_byte = 0;  // bytes touched (computed by the parser)
  unsigned be_msb = 0;                          // Motorola: MSB position counted from bit 0 of byte 0 as the MSB
  bool little_endian = true;   // @1 (Intel)
  bool is_signed = false;
  bool multiplexor = false;    // `M` or `mNM`: its value selects the multiplexed signals
  int float_kind = 0;          // 0 integer, 1 float32, 2 float64 (SIG_VALTYPE_)
  // The switch this signal depends on (index in the message; -1 none, -2 a switch that does not
  // exist, so the signal is never present) and the raw values for which it is present: [N, N]
  // for `mN`, the ranges of SG_MUL_VAL_ when the file has them.
  int mux_switch = -1;
  double factor = 1.0, offset = 0.0;
  std::int64_t multiplexed_by = -1;  // `mN` / `mNM`: present only when its switch's raw value is N
  std::vector<std::pair<std::int64_t, std::int64_t>> mux_ranges;

  std::string name;
  double minimum = 0.0, maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::string comment;
  std::map<std::int64_t, std::string> values;   // VAL_
  std::map<std::string, std::string> attributes;  // BA_ ... SG_

  // True when the signal's bits lie within `len` bytes.
  bool fits(std::size_t len) const { return highest_byte < len; }
  // The raw value (sign-extended when signed; bit pattern for floats). Requires fits(len).
  std::int64_t raw(const std::uint8_t* data, std::size_t len) const;
  // raw * factor + offset (or the float's value).
  double decode(const std::uint8_t* data, std::size_t len) const;
  double physical(std::int64_t raw_value) const;
  // The VAL_ text of a raw value, or nullptr.
  const char* value_name(std::int64_t raw_value) const;
};

struct DbcMessage {
  std::uint32_t id = 0;  // without the extended flag
  bool extended = false;
  std::string name;
  unsigned length = 0;
  std::string transmitter;
  std::string comment;
  std::vector<DbcSignal> signals;
  std::map<std::string, std::string> attributes;  // BA_ ... BO_

  // Index of signal `name`, or -1.
  int signal_index(const std::string& signal_name) const;
  // Index of the top multiplexor signal (`M`), or -1 (a message without multiplexing).
  int multiplexor = -1;
  // Whether signal i is in this frame: every plain signal and the top multiplexor are; a
  // multiplexed signal when its switch is present and holds one of its values, up the chain of
  // switches (and it fits in len bytes). Cost: O(depth of the switches).
  bool present(std::size_t i, const std::uint8_t* data, std::size_t len) const;
};

class Dbc {
 public:
  std::string name;        // the file, as given
  std::string encoding;    // "UTF-8" or "Windows-1252"
  std::vector<std::string> warnings;  // "FILE:LINE:COL: what"
  std::map<std::string, std::map<std::int64_t, std::string>> value_tables;  // VAL_TABLE_
  std::string version;
  std::vector<std::string> nodes;
  std::vector<DbcMessage> messages;
  std::map<std::string, std::string> attribute_defaults;

  const DbcMessage* find(std::uint32_t id, bool extended) const;
  const DbcMessage* find(const std::string& name) const;
  int index_of(std::uint32_t id, bool extended) const;  // -1 when unknown
  void build_index();

 private:
  std::unordered_map<std::uint32_t, int> by_key_;
};

// Parses DBC text; `name` appears in the warnings ("name:line:column: what"). Never throws for
// content. Cost: O(text) plus O(messages) a BO_ for the duplicate check.
Dbc parse_dbc(const std::string& text, const std::string& name);
// The same from a file; throws DbcError naming it when it cannot be read.
Dbc parse_dbc_file(const std::string& path);

}  // namespace ftskill::capture
