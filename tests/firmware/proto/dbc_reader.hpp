// tests/firmware/proto/dbc_reader.hpp — a small, independent reader of the DBC subset ftskill uses
// (BO_, SG_ with Intel byte order and simple multiplexing, VAL_), and bit-level signal pack/unpack
// done from the DBC alone. Multiplexing as DBC files write it: `SG_ Name M :` is the message's
// multiplexor, `SG_ Name m7 :` a signal present only when the multiplexor's raw value is 7; other
// signals are always present. Extended multiplexing (mNM, SG_MUL_VAL_) is refused.
// Host-only test code: it shares nothing with firmware/proto, so it can catch a drifted layout.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftskill::test {

struct DbcSignal {
  std::string name;
  int start = 0, length = 0;
  bool intel = true, is_signed = false;
  double factor = 1, offset = 0, min = 0, max = 0;
  std::string unit;
  bool multiplexor = false;  // `M`
  int multiplexed_by = -1;   // `mN`: N; -1 for a signal present in every frame
  // Raw (integer) range implied by [min|max] and the factor.
  std::int64_t raw_min() const { return static_cast<std::int64_t>((min - offset) / factor + (min < 0 ? -0.5 : 0.5)); }
  std::int64_t raw_max() const { return static_cast<std::int64_t>((max - offset) / factor + (max < 0 ? -0.5 : 0.5)); }
  std::int64_t bit_min() const { return is_signed ? -(std::int64_t{1} << (length - 1)) : 0; }
  std::int64_t bit_max() const {
    return is_signed ? (std::int64_t{1} << (length - 1)) - 1 : static_cast<std::int64_t>((std::uint64_t{1} << length) - 1);
  }
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name, sender;
  int dlc = 0;
  std::vector<DbcSignal> signals;
  std::map<std::string, std::map<std::int64_t, std::string>> values;  // VAL_ tables per signal

  const DbcSignal* multiplexor() const {
    for (const DbcSignal& s : signals) {
      if (s.multiplexor) return &s;
    }
    return nullptr;
  }
  // Whether signal s is in a frame whose multiplexor holds `mux` (every signal of a message without
  // a multiplexor is).
  static bool present(const DbcSignal& s, std::int64_t mux) { return s.multiplexed_by < 0 || s.multiplexed_by == mux; }
};

inline std::vector<DbcMessage> read_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) (\w+)\s*$)");
  const std::regex sg(
      R"re(^ SG_ (\w+)(?: (M|m\d+))? : (\d+)\|(\d+)@([01])([+-]) \(([^,]+),([^)]+)\) \[([^|]+)\|([^\]]+)\] "([^"]*)" (.*)$)re");
  const std::regex val(R"(^VAL_ (\d+) (\w+) (.*);\s*$)");
  std::vector<DbcMessage> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::smatch m;
    if (std::regex_match(line, m, bo)) {
      DbcMessage msg;
      msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      msg.sender = m[4];
      out.push_back(msg);
    } else if (line.rfind(" SG_", 0) == 0) {
      if (!std::regex_match(line, m, sg) || out.empty()) {  // mNM (extended multiplexing) lands here
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": unreadable SG_ line");
      }
      DbcSignal s;
      s.name = m[1];
      const std::string mux = m[2];
      s.multiplexor = mux == "M";
      if (!mux.empty() && mux != "M") s.multiplexed_by = std::stoi(mux.substr(1));
      s.start = std::stoi(m[3]);
      s.length = std::stoi(m[4]);
      s.intel = m[5] == "1";
      s.is_signed = m[6] == "-";
      s.factor = std::stod(m[7]);
      s.offset = std::stod(m[8]);
      s.min = std::stod(m[9]);
      s.max = std::stod(m[10]);
      s.unit = m[11];
      if (s.multiplexor && out.back().multiplexor() != nullptr) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": a second multiplexor");
      }
      out.back().signals.push_back(s);
    } else if (line.rfind("SG_MUL_VAL_", 0) == 0) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": extended multiplexing is not read");
    } else if (std::regex_match(line, m, val)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      std::istringstream rest(m[3].str());
      for (DbcMessage& msg : out) {
        if (msg.id != id) continue;
        std::int64_t v;
        while (rest >> v) {
          std::string text;
          rest >> std::ws;
          std::getline(rest, text, '"');
          std::getline(rest, text, '"');
          msg.values[m[2]][v] = text;
        }
      }
    }
  }
  for (const DbcMessage& msg : out) {
    for (const DbcSignal& s : msg.signals) {
      if (s.multiplexed_by >= 0 && msg.multiplexor() == nullptr) {
        throw std::runtime_error(path + ": " + msg.name + "." + s.name + " is multiplexed, the message has no multiplexor");
      }
    }
  }
  return out;
}

// Intel (little-endian) signals only: bit i of the signal is bit (start + i) of the frame,
// counting bit 0 of byte 0 as 0.
inline std::int64_t extract(const DbcSignal& s, const std::uint8_t* data) {
  std::uint64_t raw = 0;
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    if ((data[bit / 8] >> (bit % 8)) & 1u) raw |= std::uint64_t{1} << i;
  }
  if (s.is_signed && ((raw >> (s.length - 1)) & 1u)) return static_cast<std::int64_t>(raw) - (std::int64_t{1} << s.length);
  return static_cast<std::int64_t>(raw);
}

inline void insert(const DbcSignal& s, std::int64_t value, std::uint8_t* data) {
  const auto raw = static_cast<std::uint64_t>(value);
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((raw >> i) & 1u) {
      data[bit / 8] = static_cast<std::uint8_t>(data[bit / 8] | mask);
    } else {
      data[bit / 8] = static_cast<std::uint8_t>(data[bit / 8] & ~mask);
    }
  }
}

}  // namespace ftskill::test
