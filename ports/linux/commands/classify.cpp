// `ftskill classify`: the board's fuzzy classifier (firmware/fuzzy, the same fixed-point code as
// the board image) over CSV rows of normalised wrenches. A contract: keep names, options and the
// output format stable.
//
//   ftskill classify FILE|- [--rules chamfered|chamferless]
//                    [--m-fneg X] [--m-fmed X] [--m-mneg X] [--m-mmed X]
// Input: one row a line, "fx,fy,fz,mx,my,mz", each normalised to [0,1] with 0.5 = zero (the wrench
// on the peg in the tool frame, docs/fuzzy.md); an optional header line "fx,fy,fz,mx,my,mz" first;
// empty lines and lines starting with '#' are skipped. '-' reads standard input.
// Output: one line a row, "PRIMITIVE,ACTIVATION": the winning motion spelled as motion.hpp's
// to_string (X+ ... X-Y-) and its activation with 6 decimals, or "none,0" when no rule fired.
// A malformed row fails with its line number (exit 3) before anything is printed; a bad limit
// names its option (exit 2). Limits default to firmware/fuzzy's kDefaultThresholds and must
// satisfy 0 <= m_neg < 0.5 < m_med <= 1; values are rounded to the Unorm grid (1/32768).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fuzzy/fuzzy.hpp"
#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"

namespace {

using ftskill::Unorm;
using ftskill::host::CommandError;
namespace fuzzy = ftskill::fuzzy;

struct ClassifyOptions {
  std::string input;
  std::string rules = "chamfered";
  double m_fneg = ftskill::unorm_to_float(fuzzy::kDefaultThresholds.force_neg);
  double m_fmed = ftskill::unorm_to_float(fuzzy::kDefaultThresholds.force_med);
  double m_mneg = ftskill::unorm_to_float(fuzzy::kDefaultThresholds.moment_neg);
  double m_mmed = ftskill::unorm_to_float(fuzzy::kDefaultThresholds.moment_med);
};

using ftskill::host::trim;
std::vector<std::string> split(const std::string& line) { return ftskill::host::split_csv(line); }

bool is_header(const std::vector<std::string>& fields) {
  static const char* names[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  if (fields.size() != 6) return false;
  for (std::size_t i = 0; i < 6; ++i) {
    std::string f = fields[i];
    for (char& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (f != names[i]) return false;
  }
  return true;
}

// A value in [0,1] or a CommandError naming the line and column.
Unorm parse_value(const std::string& field, const std::string& where, std::size_t column) {
  const std::string at = where + ", column " + std::to_string(column) + ": ";
  if (field.empty()) throw CommandError(ftskill::host::kExitBadInput, at + "empty value");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw CommandError(ftskill::host::kExitBadInput, at + "'" + field + "' is not a number");
  }
  if (v < 0.0 || v > 1.0) {
    throw CommandError(ftskill::host::kExitBadInput, at + field + " is outside [0,1] (inputs are normalised, 0.5 = zero)");
  }
  return ftskill::unorm_from_float(static_cast<float>(v));
}

std::vector<ftskill::NormalisedWrench> read_rows(std::istream& in, const std::string& name) {
  std::vector<ftskill::NormalisedWrench> rows;
  std::string line;
  std::size_t number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = split(t);
    const bool header = first && is_header(fields);
    first = false;
    if (header) continue;
    const std::string where = name + ": line " + std::to_string(number);
    if (fields.size() != 6) {
      throw CommandError(ftskill::host::kExitBadInput,
                         where + ": expected 6 values fx,fy,fz,mx,my,mz, found " + std::to_string(fields.size()));
    }
    ftskill::NormalisedWrench p{};
    for (std::size_t i = 0; i < 6; ++i) p[i] = parse_value(fields[i], where, i + 1);
    rows.push_back(p);
  }
  if (in.bad()) throw CommandError(ftskill::host::kExitIoError, name + ": read error");
  return rows;
}

Unorm limit(double v, const char* option) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw CommandError(ftskill::host::kExitUsage, std::string(option) + ": " + std::to_string(v) + " is outside [0,1]");
  }
  return ftskill::unorm_from_float(static_cast<float>(v));
}

int run_classify(const ClassifyOptions& o) {
  fuzzy::RuleSet rules = fuzzy::RuleSet::kChamfered;
  if (!fuzzy::parse_rule_set(o.rules.c_str(), rules)) {
    throw CommandError(ftskill::host::kExitUsage, "--rules: '" + o.rules + "' is not chamfered or chamferless");
  }
  const fuzzy::Thresholds t{limit(o.m_fneg, "--m-fneg"), limit(o.m_fmed, "--m-fmed"), limit(o.m_mneg, "--m-mneg"),
                            limit(o.m_mmed, "--m-mmed")};
  if (!(t.force_neg < ftskill::kUnormHalf)) throw CommandError(ftskill::host::kExitUsage, "--m-fneg: must be below 0.5");
  if (!(t.force_med > ftskill::kUnormHalf)) throw CommandError(ftskill::host::kExitUsage, "--m-fmed: must be above 0.5");
  if (!(t.moment_neg < ftskill::kUnormHalf)) throw CommandError(ftskill::host::kExitUsage, "--m-mneg: must be below 0.5");
  if (!(t.moment_med > ftskill::kUnormHalf)) throw CommandError(ftskill::host::kExitUsage, "--m-mmed: must be above 0.5");
  fuzzy::Classifier classifier;
  if (!ftskill::ok(classifier.configure(t))) throw CommandError(ftskill::host::kExitUsage, "invalid membership limits");

  std::vector<ftskill::NormalisedWrench> rows;
  if (o.input == "-") {
    rows = read_rows(std::cin, "stdin");
  } else {
    std::ifstream in(o.input);
    if (!in) throw CommandError(ftskill::host::kExitIoError, "cannot read " + o.input);
    rows = read_rows(in, o.input);
  }
  std::string out;
  char line[64];
  for (const ftskill::NormalisedWrench& p : rows) {
    const fuzzy::Classification k = classifier.classify(p, rules);
    if (k.motion == ftskill::MotionPrimitive::kNone) {
      out += "none,0\n";
    } else {
      std::snprintf(line, sizeof line, "%s,%.6f\n", ftskill::to_string(k.motion), ftskill::unorm_to_float(k.activation));
      out += line;
    }
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  return ftskill::host::kExitOk;
}

}  // namespace

void register_classify(CLI::App& app) {
  auto opts = std::make_shared<ClassifyOptions>();
  CLI::App* cmd = app.add_subcommand("classify", "Classify normalised wrenches with the board's fuzzy rules (seed 000 §4.2.2)");
  cmd->add_option("input", opts->input, "CSV file of fx,fy,fz,mx,my,mz rows in [0,1], or - for stdin")->required();
  cmd->add_option("--rules", opts->rules, "rule set: chamfered (the seed's 12 rules) or chamferless (without Fx, Fy)")
      ->capture_default_str();
  cmd->add_option("--m-fneg", opts->m_fneg, "force membership limit m_fneg (< 0.5)")->capture_default_str();
  cmd->add_option("--m-fmed", opts->m_fmed, "force membership limit m_fmed (> 0.5)")->capture_default_str();
  cmd->add_option("--m-mneg", opts->m_mneg, "moment membership limit m_mneg (< 0.5)")->capture_default_str();
  cmd->add_option("--m-mmed", opts->m_mmed, "moment membership limit m_mmed (> 0.5)")->capture_default_str();
  cmd->callback([opts]() { ftskill::host::run_command("classify", [&] { return run_classify(*opts); }); });
}
