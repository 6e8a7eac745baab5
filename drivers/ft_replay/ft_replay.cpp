#include "ft_replay/ft_replay.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace ftskill::ft_replay {

namespace {

struct Field {
  std::string text;
  std::size_t column;  // 1-based
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    std::size_t end = raw.size();
    while (end > lead && (raw[end - 1] == ' ' || raw[end - 1] == '\t' || raw[end - 1] == '\r')) --end;
    fields.push_back({raw.substr(lead, end - lead), start + lead + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parse_i64(const std::string& s, long long& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

bool parse_float(const std::string& s, float& out) {
  if (s == "nan" || s == "NaN") {
    out = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  if (s == "inf" || s == "+inf") {
    out = std::numeric_limits<float>::infinity();
    return true;
  }
  if (s == "-inf") {
    out = -std::numeric_limits<float>::infinity();
    return true;
  }
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;  // no hex-float words, no overflow
  if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) return false;
  out = static_cast<float>(v);
  return true;
}

}  // namespace

Trace read_trace(std::istream& in, const std::string& name) {
  Trace trace;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  std::size_t expected = 0;
  std::uint64_t last_t = 0;
  std::uint32_t sequence = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<Field> f = split(line);
    if (!have_header) {
      if (f[0].text != "timestamp_us") {
        throw TraceError(name, line_no, f[0].column, "header must start with timestamp_us, found '" + f[0].text + "'");
      }
      if (f.size() >= 2 && f[1].text == "fx") {
        const char* names[] = {"fx", "fy", "fz", "mx", "my", "mz"};
        if (f.size() != 7) throw TraceError(name, line_no, f.back().column, "wrench header needs timestamp_us,fx,fy,fz,mx,my,mz");
        for (int i = 0; i < 6; ++i) {
          if (f[i + 1].text != names[i]) {
            throw TraceError(name, line_no, f[i + 1].column, std::string("expected column '") + names[i] + "', found '" + f[i + 1].text + "'");
          }
        }
        trace.kind = TraceKind::kWrench;
        trace.channels = 6;
      } else {
        if (f.size() < 7 || f.size() > 9) {
          throw TraceError(name, line_no, f.back().column, "counts header needs timestamp_us and 6 to 8 gauge columns g0..g7, found " +
                                                                std::to_string(f.size() - 1));
        }
        for (std::size_t i = 1; i < f.size(); ++i) {
          if (f[i].text != "g" + std::to_string(i - 1)) {
            throw TraceError(name, line_no, f[i].column, "expected column 'g" + std::to_string(i - 1) + "', found '" + f[i].text + "'");
          }
        }
        trace.kind = TraceKind::kCounts;
        trace.channels = static_cast<std::uint8_t>(f.size() - 1);
      }
      expected = f.size();
      have_header = true;
      continue;
    }
    if (f.size() != expected) {
      const std::size_t col = f.size() > expected ? f[expected].column : line.size() + 1;
      throw TraceError(name, line_no, col, "expected " + std::to_string(expected) + " fields, found " + std::to_string(f.size()));
    }
    long long t = 0;
    if (!parse_i64(f[0].text, t) || t < 0) {
      throw TraceError(name, line_no, f[0].column, "timestamp_us '" + f[0].text + "' is not a non-negative integer");
    }
    if (static_cast<std::uint64_t>(t) < last_t) {
      throw TraceError(name, line_no, f[0].column, "timestamp " + f[0].text + " is earlier than the line before (" + std::to_string(last_t) + ")");
    }
    last_t = static_cast<std::uint64_t>(t);
    TraceRecord r;
    r.line = line_no;
    if (trace.kind == TraceKind::kCounts) {
      r.counts.channels = trace.channels;
      r.counts.timestamp_us = last_t;
      r.counts.sequence = ++sequence;
      for (std::size_t i = 1; i < f.size(); ++i) {
        long long v = 0;
        if (!parse_i64(f[i].text, v) || v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
          throw TraceError(name, line_no, f[i].column, "gauge count '" + f[i].text + "' is not a 32-bit integer");
        }
        r.counts.counts[i - 1] = static_cast<std::int32_t>(v);
      }
    } else {
      float v[6];
      for (int i = 0; i < 6; ++i) {
        if (!parse_float(f[i + 1].text, v[i])) {
          throw TraceError(name, line_no, f[i + 1].column, "'" + f[i + 1].text + "' is not a number");
        }
      }
      r.wrench = Wrench{v[0], v[1], v[2], v[3], v[4], v[5], last_t};
    }
    trace.records.push_back(r);
  }
  if (!have_header) throw TraceError(name, line_no, 1, "no header line (timestamp_us,...)");
  return trace;
}

Trace read_trace_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TraceError(path, 0, 0, "cannot open");
  return read_trace(in, path);
}

ReplaySource::ReplaySource(const Trace& trace) : trace_(trace) {
  if (trace.kind != TraceKind::kCounts) throw std::invalid_argument("ReplaySource needs a trace of gauge counts");
}

Status ReplaySource::read(RawGaugeSample& out) {
  if (!data_ready()) return Status::kEmpty;
  out = trace_.records[next_++].counts;
  return Status::kOk;
}

}  // namespace ftskill::ft_replay
