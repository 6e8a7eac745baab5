// drivers/ft_replay/ft_replay.hpp — recorded F/T traces (CSV) as a source for the pipeline.
// Host only.
//
// Format: '#' starts a comment line, blank lines are skipped, the first other line is the header.
//   raw gauge counts:  timestamp_us,g0,g1,g2,g3,g4,g5[,g6[,g7]]     integers (int32)
//   wrenches:          timestamp_us,fx,fy,fz,mx,my,mz                N and N·m (sensor frame)
// timestamp_us: an unsigned integer, non-decreasing. Wrench fields are decimal numbers; the
// words nan, inf and -inf are accepted on purpose (a recorded sensor glitch) and become the
// pipeline's kNonFinite fault, not a file error. Anything else that does not parse, a wrong
// field count, a count outside int32 or a timestamp going backwards throws TraceError with
// "NAME:LINE:COLUMN: what" (1-based; the column is the field's first character).
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ft_replay/file_error.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/wrench.hpp"

namespace ftskill::ft_replay {

using TraceError = FileError;  // drivers/ft_replay/file_error.hpp

enum class TraceKind { kCounts, kWrench };

struct TraceRecord {
  RawGaugeSample counts{};  // kCounts: channels, counts, timestamp_us, sequence (1, 2, ...)
  Wrench wrench{};          // kWrench
  std::size_t line = 0;     // where it came from
};

struct Trace {
  TraceKind kind = TraceKind::kCounts;
  std::uint8_t channels = 0;  // gauges (kCounts) or 6 (kWrench)
  std::vector<TraceRecord> records;
};

// Parse a whole trace; `name` prefixes error messages. Throws TraceError.
Trace read_trace(std::istream& in, const std::string& name);
// Open and parse a file; an unreadable file is TraceError at line 0, column 0.
Trace read_trace_file(const std::string& path);

// A counts trace as an FtFrontEnd: every read() delivers the next record until the end
// (data_ready() false, read() kEmpty). A wrench trace is refused at construction
// (std::invalid_argument): feed those to FtPipeline::process_wrench().
class ReplaySource final : public FtFrontEnd {
 public:
  explicit ReplaySource(const Trace& trace);
  bool data_ready() const override { return next_ < trace_.records.size(); }
  Status read(RawGaugeSample& out) override;
  std::size_t position() const { return next_; }

 private:
  const Trace& trace_;
  std::size_t next_ = 0;
};

}  // namespace ftskill::ft_replay
