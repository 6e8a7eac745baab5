// ports/linux/sim/session.cpp — see session.hpp.
#include "sim/session.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "core/crc.hpp"
#include "lockstep/lockstep.hpp"
#include "slcan/slcan_codec.hpp"

namespace ftskill::sim {

SessionRecorder::SessionRecorder(const std::string& path, const CellParameters& cell, const std::string& comment,
                                 const std::vector<std::uint8_t>& flash)
    : out_(path), path_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << "# ftskill session 1: " << comment << "\n"
       << "# lockstep lines host -> board (drivers/lockstep/lockstep.hpp; g and + where they apply); "
          "'= TIME_US ID#DATA': a frame the board sent\n";
  char line[lockstep::kMaxLine];
  for (const FlashRun& run : flash_runs(flash)) {
    const std::uint32_t crc = ftskill::crc32(run.bytes.data(), run.bytes.size());
    std::size_t n = lockstep::encode_flash_header(run.offset, static_cast<std::uint32_t>(run.bytes.size()), crc, line,
                                                  sizeof line);
    out_ << std::string(line, n - 1) << "\n";  // without the '\r'
    for (std::size_t at = 0; at < run.bytes.size(); at += lockstep::kFlashChunkBytes) {
      const std::size_t len = std::min(lockstep::kFlashChunkBytes, run.bytes.size() - at);
      n = lockstep::encode_flash_chunk(run.bytes.data() + at, len, line, sizeof line);
      out_ << std::string(line, n - 1) << "\n";
    }
  }
  char text[kCellTextMax];
  const std::size_t n = encode_cell_parameters(cell, text, sizeof text);
  out_ << "K" << std::string(text, n) << "\n";
}

SessionRecorder::~SessionRecorder() {
  if (!finished_) {
    out_ << "X\n";
    out_.close();
  }
}

void SessionRecorder::frame_in(const CanFrame& frame) {
  char line[slcan::kMaxLine + 1];
  const std::size_t n = slcan::format_frame(frame, line, sizeof line);
  if (n < 2) return;  // an invalid frame never reaches the board's link
  inputs_.append(line, n - 1);  // without the '\r'
  inputs_ += '\n';
}

void SessionRecorder::sample_in(const RawGaugeSample& sample) {
  char line[lockstep::kMaxLine];
  std::size_t n = sampled_ ? lockstep::encode_short_sample(sample, last_sequence_, line, sizeof line) : 0;
  if (n == 0) n = lockstep::encode_sample(sample, line, sizeof line);
  if (n < 2) return;
  inputs_.append(line, n - 1);
  inputs_ += '\n';
  sampled_ = true;
  last_sequence_ = sample.sequence;
}

void SessionRecorder::frame_out(const CanFrame& frame) { outputs_.push_back(frame); }

void SessionRecorder::end_tick(std::uint64_t time_us, bool idle) {
  if (idle && inputs_.empty() && outputs_.empty()) {
    ++idle_ticks_;
    return;
  }
  char line[32];
  const bool next = ticks_ > 0 && time_us == last_tick_us_ + lockstep::kTickStepUs;
  const std::size_t n = next ? lockstep::encode_next_tick(line, sizeof line) : lockstep::encode_tick(time_us, line, sizeof line);
  last_tick_us_ = time_us;
  out_ << inputs_;
  out_.write(line, static_cast<std::streamsize>(n - 1));
  out_ << '\n';
  for (const CanFrame& f : outputs_) out_ << "= " << format_board_frame(time_us, f) << '\n';
  inputs_.clear();
  outputs_.clear();
  ++ticks_;
}

void SessionRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  out_ << "X\n";
  out_.close();
  if (!out_) throw std::runtime_error("cannot write " + path_);
}

Status RecordingFrontEnd::read(RawGaugeSample& out) {
  const Status s = inner_.read(out);
  if (ok(s)) recorder_.sample_in(out);
  return s;
}

CanSendResult RecordingCanBus::send(const CanFrame& frame) {
  const CanSendResult r = inner_.send(frame);
  if (r == CanSendResult::kSent) recorder_.frame_out(frame);
  return r;
}

bool RecordingCanBus::receive(CanRxFrame& out) {
  if (!inner_.receive(out)) return false;
  recorder_.frame_in(out.frame);
  return true;
}

namespace {

// "TIME_US ID#DATA" back into a frame.
bool parse_board_frame(const std::string& text, CanFrame& f) {
  const auto space = text.find(' ');
  const auto hash = text.find('#');
  if (space == std::string::npos || hash == std::string::npos || hash < space) return false;
  const std::string id = text.substr(space + 1, hash - space - 1);
  if (id.empty() || id.size() > 8) return false;
  char* end = nullptr;
  f = CanFrame{};
  f.id = static_cast<std::uint32_t>(std::strtoul(id.c_str(), &end, 16));
  if (*end != '\0') return false;
  f.extended = id.size() == 8;
  const std::string data = text.substr(hash + 1);
  if (!data.empty() && data[0] == 'R') {
    f.remote = true;
    f.dlc = static_cast<std::uint8_t>(std::atoi(data.c_str() + 1));
    return f.valid();
  }
  if (data.size() % 2 != 0 || data.size() > 16) return false;
  f.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < f.dlc; ++i) {
    const std::string b = data.substr(2 * i, 2);
    f.data[i] = static_cast<std::uint8_t>(std::strtoul(b.c_str(), &end, 16));
    if (*end != '\0') return false;
  }
  return f.valid();
}

}  // namespace

Session read_session(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Session s;
  SessionTick pending;
  std::string line;
  int n = 0;
  bool sampled = false;  // a G went before (a g counts from it)
  bool celled = false;   // the K line went before (no flash after it)
  std::uint32_t flash_length = 0, flash_crc = 0;  // of the open transfer (the last of s.flash)
  bool flash_open = false;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(path + ":" + std::to_string(n) + ": " + why + ": '" + line.substr(0, 80) + "'");
  };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (s.ended) fail("a record after X");
    const char c = line[0];
    if (c != 'f' && flash_open) fail("the flash transfer above ends short of its length");
    if (c == 'F' || c == 'f') {
      if (celled || !s.ticks.empty() || !pending.lines.empty()) fail("flash after the K line");
      if (c == 'F') {
        std::uint32_t offset = 0;
        if (!lockstep::decode_flash_header(line.c_str(), line.size(), offset, flash_length, flash_crc) ||
            flash_length == 0) {
          fail("malformed flash header");
        }
        s.flash.push_back({offset, {}});
        flash_open = true;
        continue;
      }
      std::uint8_t bytes[lockstep::kFlashChunkBytes];
      std::size_t n_bytes = 0;
      if (!flash_open) fail("a flash chunk without an F header");
      if (!lockstep::decode_flash_chunk(line.c_str(), line.size(), bytes, n_bytes)) fail("malformed flash chunk");
      std::vector<std::uint8_t>& run = s.flash.back().bytes;
      if (run.size() + n_bytes > flash_length) fail("a flash chunk past the transfer's length");
      run.insert(run.end(), bytes, bytes + n_bytes);
      if (run.size() == flash_length) {
        if (ftskill::crc32(run.data(), run.size()) != flash_crc) fail("the flash transfer's CRC-32 differs");
        flash_open = false;
      }
      continue;
    }
    if (c == '@' || c == '+') {
      std::uint64_t t = 0;
      if (c == '+') {
        if (!lockstep::decode_next_tick(line.c_str(), line.size())) fail("malformed tick");
        if (s.ticks.empty()) fail("a + tick before the first @ tick");
        if (s.ticks.back().time_us > ~std::uint64_t{0} - lockstep::kTickStepUs) fail("a + tick past the last time");
        t = s.ticks.back().time_us + lockstep::kTickStepUs;
      } else if (!lockstep::decode_tick(line.c_str(), line.size(), t)) {
        fail("malformed tick");
      }
      if (!s.ticks.empty() && t < s.ticks.back().time_us) fail("tick earlier than the previous one");
      pending.time_us = t;
      s.ticks.push_back(std::move(pending));
      pending = SessionTick{};
    } else if (c == '=') {
      CanFrame f;
      if (s.ticks.empty() || line.size() < 3 || !parse_board_frame(line.substr(2), f)) fail("malformed sent frame");
      s.ticks.back().recorded.push_back(f);
    } else if (c == 'X') {
      s.ended = true;
    } else if (c == 'g' && !sampled) {
      fail("a g sample before the first G sample");
    } else if (c == 'K' || c == 'G' || c == 'g' || c == 't' || c == 'T' || c == 'r' || c == 'R') {
      if (line.size() + 1 > lockstep::kMaxLine) fail("line too long for the lockstep link");
      if (c == 'G' || c == 'g') sampled = true;
      if (c == 'K') celled = true;
      pending.lines.push_back(line);
    } else {
      fail("unknown record");
    }
  }
  if (flash_open) fail("the flash transfer ends short of its length");
  // Input after the last tick would reach a board that never runs again: nothing to replay.
  return s;
}

}  // namespace ftskill::sim
