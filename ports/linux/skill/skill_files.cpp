// ports/linux/skill/skill_files.cpp — the files of `ftskill skill`: demonstration logs, labelled
// samples, events files, the skill file (JSON). Errors name file, line and column.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "skill/skill_host.hpp"

namespace ftskill::skillhost {

using host::CommandError;
using host::kExitBadInput;
using host::kExitIoError;

namespace {

[[noreturn]] void bad(const std::string& file, std::size_t line, std::size_t column, const std::string& what) {
  throw CommandError(kExitBadInput, file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what);
}

std::ifstream open_in(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw CommandError(kExitBadInput, file + ": cannot open");
  return in;
}

// The column (1-based character position) of field k of a CSV line.
std::size_t column_of(const std::string& line, std::size_t k) {
  std::size_t col = 1;
  for (std::size_t i = 0; i < line.size() && k > 0; ++i) {
    if (line[i] == ',') {
      --k;
      col = i + 2;
    }
  }
  return col;
}

double number(const std::string& file, std::size_t line_no, const std::string& line, std::size_t k,
              const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) bad(file, line_no, column_of(line, k), "'" + text + "' is not a number");
  return v;
}

void expect_header(const std::string& file, const std::string& line, const std::vector<std::string>& want) {
  const std::vector<std::string> f = host::split_csv(line);
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (k >= f.size() || f[k] != want[k]) {
      bad(file, 1, column_of(line, k), "header: expected column '" + want[k] + "'");
    }
  }
  if (f.size() != want.size()) bad(file, 1, column_of(line, want.size()), "header: unexpected column");
}

}  // namespace

namespace {

// Reads a CSV of `header`'s columns: checks the header, skips empty lines, and hands every other
// row, its line number and its fields (as many as the header's) to `row`. Returns the lines read.
template <typename Row>
std::size_t for_each_row(const std::string& file, const std::vector<std::string>& header, Row row) {
  std::ifstream in = open_in(file);
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (no == 1) {
      expect_header(file, host::trim(line), header);
      continue;
    }
    if (host::trim(line).empty()) continue;
    const std::vector<std::string> f = host::split_csv(line);
    if (f.size() != header.size()) {
      bad(file, no, column_of(line, std::min(f.size(), header.size())),
          "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()));
    }
    row(no, line, f);
  }
  return no;
}

}  // namespace

Demo read_demo(const std::string& file) {
  static const std::vector<std::string> kHeader = {"t", "x", "y", "z", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz"};
  Demo d;
  d.file = file;
  const std::size_t lines = for_each_row(file, kHeader, [&](std::size_t no, const std::string& line,
                                                             const std::vector<std::string>& f) {
    DemoSample s;
    s.t = number(file, no, line, 0, f[0]);
    for (int i = 0; i < 6; ++i) s.pose[i] = number(file, no, line, 1 + i, f[1 + i]);
    for (int i = 0; i < 6; ++i) s.wrench[i] = number(file, no, line, 7 + i, f[7 + i]);
    if (!d.samples.empty() && !(s.t > d.samples.back().t)) bad(file, no, 1, "time does not increase");
    d.samples.push_back(s);
  });
  if (lines == 0) bad(file, 1, 1, "empty file (expected the header t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz)");
  if (d.samples.size() < 2) bad(file, lines + 1, 1, "fewer than two samples");
  return d;
}

std::vector<LabelledSample> read_labelled(const std::vector<std::string>& files) {
  static const std::vector<std::string> kHeader = {"fx", "fy", "fz", "mx", "my", "mz", "secf"};
  std::vector<LabelledSample> out;
  for (const std::string& file : files) {
    const std::size_t lines = for_each_row(file, kHeader, [&](std::size_t no, const std::string& line,
                                                               const std::vector<std::string>& f) {
      LabelledSample s;
      for (int i = 0; i < 6; ++i) s.wrench[i] = number(file, no, line, i, f[i]);
      if (!secf::parse_secf(f[6].c_str(), s.secf)) bad(file, no, column_of(line, 6), "'" + f[6] + "' is no SECF name");
      out.push_back(s);
    });
    if (lines == 0) bad(file, 1, 1, "empty file (expected the header fx,fy,fz,mx,my,mz,secf)");
  }
  return out;
}

std::vector<Event> read_events(const std::string& file) {
  std::ifstream in = open_in(file);
  std::vector<Event> out;
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    const std::size_t hash = line.find('#');
    const std::string body = hash == std::string::npos ? line : line.substr(0, hash);
    std::size_t i = 0;
    while (i < body.size() && (body[i] == ' ' || body[i] == '\t')) ++i;
    if (i >= body.size() || body[i] == '\r') continue;
    const std::size_t time_col = i + 1;
    std::size_t j = i;
    while (j < body.size() && body[j] != ' ' && body[j] != '\t') ++j;
    const std::string time_text = body.substr(i, j - i);
    while (j < body.size() && (body[j] == ' ' || body[j] == '\t')) ++j;
    const std::size_t secf_col = j + 1;
    std::size_t k = j;
    while (k < body.size() && body[k] != ' ' && body[k] != '\t' && body[k] != '\r') ++k;
    const std::string name = body.substr(j, k - j);
    while (k < body.size() && (body[k] == ' ' || body[k] == '\t' || body[k] == '\r')) ++k;
    char* end = nullptr;
    Event e;
    e.t = std::strtod(time_text.c_str(), &end);
    if (*end != '\0' || !std::isfinite(e.t) || e.t < 0) bad(file, no, time_col, "'" + time_text + "' is not a time in seconds");
    if (name.empty()) bad(file, no, secf_col, "an SECF name is missing (a line is: TIME SECF)");
    if (!secf::parse_secf(name.c_str(), e.secf)) bad(file, no, secf_col, "'" + name + "' is no SECF name");
    if (k < body.size()) bad(file, no, k + 1, "unexpected text after the SECF");
    if (!out.empty() && !(e.t > out.back().t)) bad(file, no, time_col, "time does not increase");
    out.push_back(e);
  }
  return out;
}

void write_events(const std::string& file, const std::vector<Event>& events, const std::string& comment) {
  std::ofstream out(file);
  if (!out) throw CommandError(kExitIoError, file + ": cannot write");
  out << comment;
  char buf[96];
  for (const Event& e : events) {
    std::snprintf(buf, sizeof buf, "%.3f %s\n", e.t, secf::secf_name(e.secf));
    out << buf;
  }
}

// ----- the skill file -----

namespace {

using nlohmann::json;

json vec3(const double v[3]) { return json::array({v[0], v[1], v[2]}); }
void get3(const json& j, double v[3]) {
  for (int i = 0; i < 3; ++i) v[i] = j.at(i).get<double>();
}
std::string hex(const std::vector<std::uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::uint8_t x : b) {
    s += d[x >> 4];
    s += d[x & 15];
  }
  return s;
}
std::vector<std::uint8_t> unhex(const std::string& s) {
  std::vector<std::uint8_t> b;
  if (s.size() % 2 != 0) throw std::runtime_error("classifier: odd hex length");
  for (std::size_t i = 0; i < s.size(); i += 2) b.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return b;
}
std::uint8_t secf_of(const json& j) {
  std::uint8_t s = 0;
  if (!secf::parse_secf(j.get<std::string>().c_str(), s)) throw std::runtime_error("'" + j.get<std::string>() + "' is no SECF name");
  return s;
}

json settings_json(const secf::SkillSettings& s) {
  return json{{"persist_ms", s.persist_ms},
              {"reaction", secf::to_string(s.reaction)},
              {"back_off_percent", s.back_off_percent},
              {"linear_speed_um_s", s.linear_speed_um_s},
              {"angular_speed_mdeg_s", s.angular_speed_mdeg_s},
              {"force_limit_mN", s.force_limit_mN},
              {"force_set_mN", s.force_set_mN},
              {"limit_gain_um_s_per_N", s.limit_gain_um_s_per_N},
              {"guard_force_mN", s.guard_force_mN},
              {"guard_moment_mNm", s.guard_moment_mNm},
              {"guard_hold_ms", s.guard_hold_ms},
              {"back_off_ms", s.back_off_ms},
              {"hold_ms", s.hold_ms},
              {"node_timeout_ms", s.node_timeout_ms}};
}
secf::SkillSettings settings_from(const json& j) {
  secf::SkillSettings s;
  s.persist_ms = j.at("persist_ms").get<std::uint16_t>();
  if (!secf::parse_reaction(j.at("reaction").get<std::string>().c_str(), s.reaction)) throw std::runtime_error("unknown reaction");
  s.back_off_percent = j.at("back_off_percent").get<std::uint8_t>();
  s.linear_speed_um_s = j.at("linear_speed_um_s").get<std::uint32_t>();
  s.angular_speed_mdeg_s = j.at("angular_speed_mdeg_s").get<std::uint32_t>();
  s.force_limit_mN = j.at("force_limit_mN").get<std::uint32_t>();
  s.force_set_mN = j.at("force_set_mN").get<std::uint32_t>();
  s.limit_gain_um_s_per_N = j.at("limit_gain_um_s_per_N").get<std::uint32_t>();
  s.guard_force_mN = j.at("guard_force_mN").get<std::uint32_t>();
  s.guard_moment_mNm = j.at("guard_moment_mNm").get<std::uint32_t>();
  s.guard_hold_ms = j.at("guard_hold_ms").get<std::uint16_t>();
  s.back_off_ms = j.at("back_off_ms").get<std::uint16_t>();
  s.hold_ms = j.at("hold_ms").get<std::uint16_t>();
  s.node_timeout_ms = j.at("node_timeout_ms").get<std::uint16_t>();
  return s;
}

}  // namespace

void write_skill(const std::string& file, const HostSkill& s) {
  json j;
  j["format"] = "ftskill-secf-skill";
  j["version"] = 1;
  j["secf_set"] = secf::kSecfSetVersion;
  j["goal"] = secf::secf_name(s.goal);
  j["grasp"] = {{"name", std::string(s.grasp.name)},
                {"offset_um", {s.grasp.offset_um[0], s.grasp.offset_um[1], s.grasp.offset_um[2]}},
                {"rotation_mdeg", {s.grasp.rotation_mdeg[0], s.grasp.rotation_mdeg[1], s.grasp.rotation_mdeg[2]}}};
  j["settings"] = settings_json(s.settings);
  j["paths"] = json::array();
  for (const HostPath& p : s.paths) {
    json jp;
    jp["sequence"] = json::array();
    for (std::uint8_t x : p.sequence) jp["sequence"].push_back(secf::secf_name(x));
    jp["demonstrations"] = p.demonstrations;
    jp["nodes"] = json::array();
    for (const HostNode& n : p.nodes) {
      jp["nodes"].push_back({{"secf", secf::secf_name(n.secf)},
                             {"direction", vec3(n.direction)},
                             {"rotation", vec3(n.rotation)},
                             {"translation_mm", n.translation_mm},
                             {"rotation_deg", n.rotation_deg}});
    }
    j["paths"].push_back(jp);
  }
  j["demonstrations"] = json::array();
  for (const DemoRecord& d : s.demonstrations) {
    json jd{{"file", d.file}, {"runs", json::array()}, {"events", json::array()}};
    for (const Run& r : d.runs) jd["runs"].push_back({r.t_start, r.t_end, secf::secf_name(r.secf)});
    for (const Event& e : d.events) jd["events"].push_back({e.t, secf::secf_name(e.secf)});
    j["demonstrations"].push_back(jd);
  }
  j["classifier"] = hex(s.classifier_image);
  std::ofstream out(file);
  if (!out) throw CommandError(kExitIoError, file + ": cannot write");
  out << j.dump(1) << "\n";
}

HostSkill read_skill(const std::string& file) {
  std::ifstream in = open_in(file);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw CommandError(kExitBadInput, file + ": not JSON (" + std::string(e.what()) + ")");
  }
  HostSkill s;
  try {
    if (j.at("format") != "ftskill-secf-skill" || j.at("version") != 1) throw std::runtime_error("not an ftskill skill file, version 1");
    if (j.at("secf_set") != secf::kSecfSetVersion) throw std::runtime_error("made for another SECF set");
    s.goal = secf_of(j.at("goal"));
    const std::string name = j.at("grasp").at("name").get<std::string>();
    if (name.empty() || name.size() >= secf::kGraspNameBytes) throw std::runtime_error("grasp name: 1..15 characters");
    secf::Grasp g{};
    for (std::size_t i = 0; i < secf::kGraspNameBytes; ++i) g.name[i] = i < name.size() ? name[i] : '\0';
    for (int i = 0; i < 3; ++i) {
      g.offset_um[i] = j.at("grasp").at("offset_um").at(i).get<std::int32_t>();
      g.rotation_mdeg[i] = j.at("grasp").at("rotation_mdeg").at(i).get<std::int32_t>();
    }
    s.grasp = g;
    s.settings = settings_from(j.at("settings"));
    for (const json& jp : j.at("paths")) {
      HostPath p;
      for (const json& x : jp.at("sequence")) p.sequence.push_back(secf_of(x));
      p.demonstrations = jp.at("demonstrations").get<std::vector<std::string>>();
      for (const json& jn : jp.at("nodes")) {
        HostNode n;
        n.secf = secf_of(jn.at("secf"));
        get3(jn.at("direction"), n.direction);
        get3(jn.at("rotation"), n.rotation);
        n.translation_mm = jn.at("translation_mm").get<double>();
        n.rotation_deg = jn.at("rotation_deg").get<double>();
        p.nodes.push_back(n);
      }
      s.paths.push_back(p);
    }
    for (const json& jd : j.at("demonstrations")) {
      DemoRecord d;
      d.file = jd.at("file").get<std::string>();
      for (const json& r : jd.at("runs")) d.runs.push_back({r.at(0).get<double>(), r.at(1).get<double>(), secf_of(r.at(2))});
      for (const json& e : jd.at("events")) d.events.push_back({e.at(0).get<double>(), secf_of(e.at(1))});
      s.demonstrations.push_back(d);
    }
    s.classifier_image = unhex(j.at("classifier").get<std::string>());
  } catch (const CommandError&) {
    throw;
  } catch (const std::exception& e) {
    throw CommandError(kExitBadInput, file + ": " + e.what());
  }
  return s;
}

}  // namespace ftskill::skillhost
