// `ftskill quality`: seed 004's two-layer assembly-quality evaluator (firmware/quality, the board's
// own code) over recorded steps, and the tool to edit its rules offline. A contract: keep names,
// options, the rules file's fields and the output columns stable (docs/compliance.md, "ftskill
// quality").
//
//   ftskill quality [--rules FILE] [--data CSV] [--plots DIR] [--write-rules FILE] [--write-image FILE]
// --rules: a rules file (JSON, format "ftskill-quality-rules", as --write-rules writes it) or a
//   board rules image ("QRUL"); default: the table the board ships with.
// --data: CSV with a header naming the columns fy,fz,z,dz (any order; other columns are ignored):
//   the lateral and axial force change since the episode's start (N), the depth reached and the
//   step's depth gain (mm). Prints CSV on stdout, "fy,fz,z,dz,a,b,quality", one row a step: the
//   inputs as given, FLS_A's output a, FLS_B's output b and the score; a summary on stderr.
// --plots: PNGs of the layer-1 output surfaces (the seed's Fig. 7) and of layer 2, with gnuplot.
// --write-rules: the table as the JSON rules file; --write-image: the table as the board image.
// Bad input (a missing column, a row with the wrong number of fields, a value that is not a
// number, a rules file the board would refuse) names the file, line and column or field, and
// exits 3; bad options exit 2; a file that cannot be written, 4.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "quality/quality.hpp"
#include "quality/quality_image.hpp"

namespace {

using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitIoError;
using ftskill::host::kExitUsage;
namespace q = ftskill::quality;
using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "ftskill-quality-rules";
constexpr int kFormatVersion = 1;

struct SystemNames {
  const char* name;
  const char* input[2];
  const char* unit[2];
  const char* output;
};
constexpr SystemNames kNames[q::kSystemCount] = {
    {"forces", {"fy", "fz"}, {"N", "N"}, "a"},
    {"progress", {"z", "dz"}, {"mm", "mm"}, "b"},
    {"score", {"a", "b"}, {"score", "score"}, "quality"},
};

struct QualityOptions {
  std::string rules, data, plots, write_rules, write_image;
};

// The shortest decimal that reads back as the same float, as a double (so JSON shows 1.2, not
// 1.2000000476837158).
double decimal(float v) {
  char text[32];
  for (int p = 1; p <= 9; ++p) {
    std::snprintf(text, sizeof text, "%.*g", p, static_cast<double>(v));
    if (std::strtof(text, nullptr) == v) break;
  }
  return std::strtod(text, nullptr);
}

// ----- the rules file -----

Json to_json(const q::RuleTable& t) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kFormatVersion;
  j["revision"] = t.revision;
  Json systems = Json::object();
  for (int k = 0; k < q::kSystemCount; ++k) {
    const q::FuzzySystem& s = t.system[k];
    const SystemNames& n = kNames[k];
    Json sys;
    Json inputs = Json::array();
    for (int i = 0; i < 2; ++i) {
      Json terms = Json::object();
      for (int g = 0; g < q::kGradeCount; ++g) {
        const q::Triangle& tr = s.input[i].term[g];
        terms[q::to_string(static_cast<q::Grade>(g))] = Json::array({decimal(tr.a), decimal(tr.b), decimal(tr.c)});
      }
      inputs.push_back(Json{{"name", n.input[i]}, {"unit", n.unit[i]}, {"terms", terms}});
    }
    sys["inputs"] = inputs;
    Json singletons = Json::object();
    for (int g = 0; g < q::kGradeCount; ++g) singletons[q::to_string(static_cast<q::Grade>(g))] = decimal(s.output[g]);
    sys["output"] = Json{{"name", n.output}, {"singletons", singletons}, {"no_rule", decimal(s.no_rule_output)}};
    Json table = Json::array();
    for (int i = 0; i < q::kGradeCount; ++i) {
      std::string row;
      for (int jj = 0; jj < q::kGradeCount; ++jj) {
        const std::string g = q::to_string(s.consequent[q::rule_index(i, jj)]);
        row += jj == 0 ? g : (row.size() % 3 == 2 ? " " : "  ") + g;  // each grade in a column of 3
      }
      table.push_back(row);
    }
    sys["rules"] = Json{{"rows", n.input[0]}, {"columns", n.input[1]}, {"table", table}};
    systems[n.name] = sys;
  }
  j["systems"] = systems;
  return j;
}

// dump(2), with every array of numbers on one line ("VG": [0.0, 0.0, 2.5]), so that a term
// reads as one line of the file.
std::string readable(const Json& j) {
  const std::string text = j.dump(2);
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '[') {
      const std::size_t end = text.find(']', i);
      const std::string inner = text.substr(i + 1, end - i - 1);
      if (end != std::string::npos && inner.find_first_of("[{\"") == std::string::npos) {
        std::istringstream items(inner);
        std::string item, joined;
        while (items >> item) joined += (joined.empty() ? "" : " ") + item;
        out += "[" + joined + "]";
        i = end;
        continue;
      }
    }
    out += text[i];
  }
  return out + "\n";
}

[[noreturn]] void bad(const std::string& file, const std::string& where, const std::string& what) {
  throw CommandError(kExitBadInput, file + ": " + where + ": " + what);
}

const Json& member(const std::string& file, const Json& j, const std::string& where, const char* key) {
  if (!j.is_object() || !j.contains(key)) bad(file, where, std::string("missing \"") + key + "\"");
  return j.at(key);
}

float number(const std::string& file, const Json& j, const std::string& where) {
  if (!j.is_number()) bad(file, where, "not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::fabs(v) > 1e30) bad(file, where, "not a finite number");
  return static_cast<float>(v);
}

void expect_name(const std::string& file, const Json& j, const std::string& where, const char* key, const char* want) {
  if (!j.contains(key)) return;
  if (!j.at(key).is_string() || j.at(key).get<std::string>() != want) bad(file, where + "." + key, std::string("must be \"") + want + "\"");
}

q::Grade grade(const std::string& file, const std::string& text, const std::string& where) {
  q::Grade g = q::Grade::kVeryGood;
  if (!q::parse_grade(text.c_str(), g)) bad(file, where, "'" + text + "' is not one of VG, G, M, B, VB");
  return g;
}

q::FuzzySystem system_from_json(const std::string& file, const Json& s, int k) {
  const SystemNames& n = kNames[k];
  const std::string at = std::string("systems.") + n.name;
  q::FuzzySystem out{};
  const Json& inputs = member(file, s, at, "inputs");
  if (!inputs.is_array() || inputs.size() != 2) bad(file, at + ".inputs", "expected two inputs");
  for (int i = 0; i < 2; ++i) {
    const Json& in = inputs.at(static_cast<std::size_t>(i));
    const std::string ai = at + ".inputs[" + std::to_string(i) + "]";
    expect_name(file, in, ai, "name", n.input[i]);
    expect_name(file, in, ai, "unit", n.unit[i]);
    const Json& terms = member(file, in, ai, "terms");
    for (int g = 0; g < q::kGradeCount; ++g) {
      const char* gname = q::to_string(static_cast<q::Grade>(g));
      const std::string ag = ai + ".terms." + gname;
      const Json& abc = member(file, terms, ai + ".terms", gname);
      if (!abc.is_array() || abc.size() != 3) bad(file, ag, "expected [a, b, c]");
      out.input[i].term[g] = q::Triangle{number(file, abc[0], ag + "[0]"), number(file, abc[1], ag + "[1]"),
                                         number(file, abc[2], ag + "[2]")};
    }
  }
  const Json& output = member(file, s, at, "output");
  expect_name(file, output, at + ".output", "name", n.output);
  const Json& singletons = member(file, output, at + ".output", "singletons");
  for (int g = 0; g < q::kGradeCount; ++g) {
    const char* gname = q::to_string(static_cast<q::Grade>(g));
    out.output[g] = number(file, member(file, singletons, at + ".output.singletons", gname), at + ".output.singletons." + gname);
  }
  out.no_rule_output = number(file, member(file, output, at + ".output", "no_rule"), at + ".output.no_rule");
  const Json& rules = member(file, s, at, "rules");
  expect_name(file, rules, at + ".rules", "rows", n.input[0]);
  expect_name(file, rules, at + ".rules", "columns", n.input[1]);
  const Json& table = member(file, rules, at + ".rules", "table");
  if (!table.is_array() || table.size() != q::kGradeCount) bad(file, at + ".rules.table", "expected 5 rows (one per grade of " + std::string(n.input[0]) + ")");
  for (int i = 0; i < q::kGradeCount; ++i) {
    const std::string ar = at + ".rules.table[" + std::to_string(i) + "]";
    if (!table[static_cast<std::size_t>(i)].is_string()) bad(file, ar, "expected a string of 5 grades");
    std::istringstream row(table[static_cast<std::size_t>(i)].get<std::string>());
    std::vector<std::string> cells{std::istream_iterator<std::string>(row), std::istream_iterator<std::string>()};
    if (cells.size() != q::kGradeCount) bad(file, ar, "expected 5 grades (one per grade of " + std::string(n.input[1]) + "), found " + std::to_string(cells.size()));
    for (int jj = 0; jj < q::kGradeCount; ++jj) out.consequent[q::rule_index(i, jj)] = grade(file, cells[static_cast<std::size_t>(jj)], ar);
  }
  return out;
}

std::string site_text(const q::RefusalSite& s, q::TableRefusal r) {
  std::string at = std::string("systems.") + kNames[s.system].name;
  if (s.input >= 0) at += std::string(" input ") + kNames[s.system].input[s.input];
  if (s.grade >= 0) {
    if (r == q::TableRefusal::kInvalidField) {
      at += " rule R" + std::to_string(s.grade + 1);
    } else {
      at += std::string(s.input >= 0 ? " term " : " output ") + q::to_string(static_cast<q::Grade>(s.grade));
    }
  }
  return at;
}

q::RuleTable table_from_json(const std::string& file, const Json& j) {
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) bad(file, "format", std::string("not a rules file (\"format\": \"") + kFormat + "\")");
  if (!j.contains("version") || j["version"] != kFormatVersion) bad(file, "version", "this build reads version " + std::to_string(kFormatVersion));
  q::RuleTable t{};
  const Json& revision = member(file, j, "top level", "revision");
  if (!revision.is_number_unsigned() || revision.get<std::uint64_t>() > 0xFFFFFFFFull) bad(file, "revision", "not an integer 0..4294967295");
  t.revision = revision.get<std::uint32_t>();
  const Json& systems = member(file, j, "top level", "systems");
  for (int k = 0; k < q::kSystemCount; ++k) t.system[k] = system_from_json(file, member(file, systems, "systems", kNames[k].name), k);
  q::RefusalSite site;
  const q::TableRefusal r = q::check_table(t, &site);
  if (r != q::TableRefusal::kNone) bad(file, site_text(site, r), std::string("the board would refuse it: ") + q::to_string(r));
  return t;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(kExitIoError, "cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw CommandError(kExitIoError, "cannot write " + path);
}

q::RuleTable load_rules(const std::string& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() >= 4 && bytes.compare(0, 4, "QRUL") == 0) {
    q::RuleTable t{};
    const q::TableRefusal r = q::decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), t);
    if (r != q::TableRefusal::kNone) throw CommandError(kExitBadInput, path + ": rules image refused: " + q::to_string(r));
    return t;
  }
  Json j;
  try {
    j = Json::parse(bytes);
  } catch (const Json::parse_error& e) {
    throw CommandError(kExitBadInput, path + ": not JSON: " + e.what());
  }
  return table_from_json(path, j);
}

// ----- the steps -----

struct Step {
  std::vector<std::string> text;  // fy, fz, z, dz as given
  q::StepInputs in;
  std::size_t line;
};

float parse_number(const std::string& field, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (field.empty() || end == field.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || std::fabs(v) > 1e30) {
    throw CommandError(kExitBadInput, where + ": '" + field + "' is not a number");
  }
  return static_cast<float>(v);
}

std::vector<Step> read_steps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CommandError(kExitIoError, "cannot read " + path);
  static const char* wanted[4] = {"fy", "fz", "z", "dz"};
  std::vector<Step> steps;
  std::vector<std::string> header;
  int column[4] = {-1, -1, -1, -1};
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = ftskill::host::trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = ftskill::host::split_csv(t);
    if (header.empty()) {
      header = fields;
      for (int c = 0; c < 4; ++c) {
        for (std::size_t f = 0; f < fields.size(); ++f) {
          if (fields[f] == wanted[c]) column[c] = static_cast<int>(f);
        }
        if (column[c] < 0) {
          throw CommandError(kExitBadInput, path + ": line " + std::to_string(number) + ": the header has no column '" +
                                                wanted[c] + "' (it needs fy,fz,z,dz)");
        }
      }
      continue;
    }
    const std::string where = path + ": line " + std::to_string(number);
    if (fields.size() != header.size()) {
      throw CommandError(kExitBadInput, where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                                            std::to_string(header.size()));
    }
    Step s{{}, {}, number};
    float v[4];
    for (int c = 0; c < 4; ++c) {
      const std::string& f = fields[static_cast<std::size_t>(column[c])];
      v[c] = parse_number(f, where + ", column '" + wanted[c] + "'");
      s.text.push_back(f);
    }
    s.in = q::StepInputs{v[0], v[1], v[2], v[3]};
    steps.push_back(s);
  }
  if (in.bad()) throw CommandError(kExitIoError, path + ": read error");
  if (header.empty()) throw CommandError(kExitBadInput, path + ": empty (it needs a header fy,fz,z,dz)");
  return steps;
}

void score_steps(const q::RuleTable& t, const std::string& path) {
  const std::vector<Step> steps = read_steps(path);
  std::string out = "fy,fz,z,dz,a,b,quality\n";
  double sum = 0;
  float worst = 1.0f;
  std::size_t worst_line = 0;
  char tail[96];
  for (const Step& s : steps) {
    const q::Evaluation e = q::evaluate(t, s.in);
    std::snprintf(tail, sizeof tail, ",%.6f,%.6f,%.6f\n", static_cast<double>(e.a.value), static_cast<double>(e.b.value),
                  static_cast<double>(e.score.value));
    out += s.text[0] + "," + s.text[1] + "," + s.text[2] + "," + s.text[3] + tail;
    sum += e.score.value;
    if (e.score.value < worst) {
      worst = e.score.value;
      worst_line = s.line;
    }
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  if (steps.empty()) {
    std::fprintf(stderr, "ftskill quality: %s: no steps\n", path.c_str());
  } else {
    std::fprintf(stderr, "ftskill quality: %zu steps, mean quality %.4f, worst %.4f (line %zu), rules revision %u\n",
                 steps.size(), sum / static_cast<double>(steps.size()), static_cast<double>(worst), worst_line, t.revision);
  }
}

// ----- plots -----

void input_range(const q::InputTerms& terms, float& lo, float& hi) {
  const float first = terms.term[0].b, last = terms.term[q::kGradeCount - 1].b;
  lo = std::fmin(first, last);
  hi = std::fmax(first, last);
}

// A 41 x 41 grid of one system's output over its two inputs' ranges, in gnuplot's grid format.
std::string surface(const q::FuzzySystem& s) {
  float lo[2], hi[2];
  input_range(s.input[0], lo[0], hi[0]);
  input_range(s.input[1], lo[1], hi[1]);
  std::string d;
  char line[96];
  constexpr int kN = 40;
  for (int i = 0; i <= kN; ++i) {
    const float x = lo[0] + (hi[0] - lo[0]) * static_cast<float>(i) / kN;
    for (int j = 0; j <= kN; ++j) {
      const float y = lo[1] + (hi[1] - lo[1]) * static_cast<float>(j) / kN;
      std::snprintf(line, sizeof line, "%g %g %.6f\n", static_cast<double>(x), static_cast<double>(y),
                    static_cast<double>(q::infer(s, x, y).value));
      d += line;
    }
    d += "\n";
  }
  return d;
}

void draw_plots(const q::RuleTable& t, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError(kExitIoError, "cannot create " + dir + ": " + ec.message());
  static const char* files[q::kSystemCount] = {"layer1_forces", "layer1_progress", "layer2_score"};
  static const char* titles[q::kSystemCount] = {"FLS_A: a over F_Y = |fy| and F_Z = |fz|",
                                                "FLS_B: b over the depth z and the depth gain dz of the step",
                                                "FLS_C: the quality score over a and b"};
  static const char* axes[q::kSystemCount][2] = {{"F_Y (N)", "F_Z (N)"}, {"z (mm)", "dz (mm)"}, {"a", "b"}};
  std::string gp =
      "# Written by `ftskill quality --plots`; run `gnuplot plots.gp` in this folder to redraw.\n"
      "set terminal pngcairo size 800,600\nset hidden3d\nset ticslevel 0\nset zrange [-1:0]\n"
      "set palette defined (-1 'red', -0.5 'yellow', 0 'forest-green')\nset pm3d\n";
  for (int k = 0; k < q::kSystemCount; ++k) {
    write_file(dir + "/" + files[k] + ".dat", surface(t.system[k]));
    gp += std::string("set output '") + files[k] + ".png'\nset title '" + titles[k] + "'\nset xlabel '" + axes[k][0] +
          "'\nset ylabel '" + axes[k][1] + "'\nset zlabel 'output'\nsplot '" + files[k] +
          ".dat' using 1:2:3 with lines notitle\n";
  }
  write_file(dir + "/plots.gp", gp);
  const std::string cmd = "cd '" + dir + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(cmd.c_str()) != 0) {
    throw CommandError(kExitIoError, "gnuplot failed; see " + dir + "/gnuplot.log (--plots needs gnuplot with pngcairo; Debian: gnuplot-nox)");
  }
  std::fprintf(stderr, "ftskill quality: plots in %s (layer1_forces.png, layer1_progress.png, layer2_score.png)\n", dir.c_str());
}

int run_quality(const QualityOptions& o) {
  if (o.data.empty() && o.plots.empty() && o.write_rules.empty() && o.write_image.empty()) {
    throw CommandError(kExitUsage, "nothing to do: give --data, --plots, --write-rules or --write-image");
  }
  const q::RuleTable t = o.rules.empty() ? q::kDefaultRules : load_rules(o.rules);
  if (!o.write_rules.empty()) write_file(o.write_rules, readable(to_json(t)));
  if (!o.write_image.empty()) {
    std::uint8_t image[q::kImageBytes];
    std::size_t written = 0;
    if (q::encode_image(t, image, sizeof image, written) != ftskill::Status::kOk) {
      throw CommandError(kExitBadInput, "the table cannot be encoded");  // unreachable: t passed check_table
    }
    write_file(o.write_image, std::string(reinterpret_cast<const char*>(image), written));
  }
  if (!o.data.empty()) score_steps(t, o.data);
  if (!o.plots.empty()) draw_plots(t, o.plots);
  return ftskill::host::kExitOk;
}

}  // namespace

void register_quality(CLI::App& app) {
  auto o = std::make_shared<QualityOptions>();
  CLI::App* cmd = app.add_subcommand("quality", "Score recorded steps with the board's assembly-quality evaluator (seed 004) and edit its rules");
  cmd->add_option("--rules", o->rules, "rules file (JSON from --write-rules) or board rules image; default: the board's table")
      ->check(CLI::ExistingFile);
  cmd->add_option("--data", o->data, "CSV of steps with the columns fy,fz,z,dz (N, N, mm, mm)")->check(CLI::ExistingFile);
  cmd->add_option("--plots", o->plots, "folder for the PNGs of the output surfaces (gnuplot)");
  cmd->add_option("--write-rules", o->write_rules, "write the rules as a JSON rules file");
  cmd->add_option("--write-image", o->write_image, "write the rules as the board's rules image");
  cmd->callback([o]() { ftskill::host::run_command("quality", [&] { return run_quality(*o); }); });
}
