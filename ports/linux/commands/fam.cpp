// `ftskill fam`: trains the firmware's Fuzzy ARTMAP (firmware/artmap, the same integer code as
// the board) on a CSV file and tests it on another. A contract: keep names, options and JSON
// fields stable.
//
//   ftskill fam --train FILE --test FILE [--rho-a R] [--rho-b R] [--rho-map R] [--alpha A]
//               [--beta B] [--epochs N] [--capacity N] [--json FILE]
// CSV: one sample a line, "x1,...,xM,label": M features in [0, 1] (1 <= M <= 64, the same M on
// every line) and an integer label >= 0; each label is its own ARTb class. Empty lines and lines
// starting with '#' are skipped. Any other malformed line fails with its file, line and column
// (exit 3) before anything is trained.
// Prints the test and training accuracy and the category counts; --json FILE writes
//   {"test_accuracy": 0.9625, "train_accuracy": 1.0, "categories_a": 12, "categories_b": 2,
//    "refused": 0, "conflicts": 0, "features": 2, "train_rows": 100, "test_rows": 10000}
// Defaults are seed 000's settings (rho_a 0.2, rho_b 0.9, rho_map 0.9, alpha 0.001, beta 1,
// epochs 2). Values are rounded to the Unorm grid (1/32768) the firmware uses.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "artmap/artmap.hpp"
#include "host/exit_code.hpp"

namespace {

using ftskill::Unorm;
using ftskill::host::CommandError;

constexpr int kMaxFeatures = 64;
constexpr int kMaxCategoriesA = 16384;
constexpr int kMaxClasses = 256;

struct FamOptions {
  std::string train_path, test_path, json_path;
  double rho_a = 0.2, rho_b = 0.9, rho_map = 0.9, alpha = 0.001, beta = 1.0;
  int epochs = 2;
  int capacity = 4096;
};

struct Table {
  int features = 0;
  std::vector<std::vector<Unorm>> x;
  std::vector<long> labels;
};

[[noreturn]] void bad(const std::string& path, std::size_t line, std::size_t column, const std::string& what) {
  throw CommandError(ftskill::host::kExitBadInput,
                     path + ": line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what);
}

Table read_csv(const std::string& path, int expected_features) {
  std::ifstream in(path);
  if (!in) throw CommandError(ftskill::host::kExitBadInput, "cannot read " + path);
  Table t;
  t.features = expected_features;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const int features = static_cast<int>(cells.size()) - 1;
    if (features < 1) bad(path, line_no, 1, "need at least one feature and a label");
    if (features > kMaxFeatures) bad(path, line_no, kMaxFeatures + 2, "more than " + std::to_string(kMaxFeatures) + " features");
    if (t.features == 0) t.features = features;
    if (features != t.features) {
      bad(path, line_no, static_cast<std::size_t>(std::min(features, t.features) + 1),
          std::to_string(features + 1) + " columns, expected " + std::to_string(t.features + 1));
    }
    std::vector<Unorm> row;
    for (int c = 0; c < features; ++c) {
      const std::string& cell = cells[static_cast<std::size_t>(c)];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end == cell.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
        bad(path, line_no, static_cast<std::size_t>(c + 1), "'" + cell + "' is not a number");
      }
      if (v < 0.0 || v > 1.0) bad(path, line_no, static_cast<std::size_t>(c + 1), "feature " + cell + " is outside [0, 1]");
      row.push_back(ftskill::unorm_from_float(static_cast<float>(v)));
    }
    const std::string& cell = cells.back();
    char* end = nullptr;
    errno = 0;
    const long label = std::strtol(cell.c_str(), &end, 10);
    if (cell.empty() || *end != '\0' || errno != 0 || label < 0) {
      bad(path, line_no, static_cast<std::size_t>(features + 1), "label '" + cell + "' is not an integer >= 0");
    }
    t.x.push_back(std::move(row));
    t.labels.push_back(label);
  }
  if (t.x.empty()) throw CommandError(ftskill::host::kExitBadInput, path + ": no samples");
  return t;
}

struct FamResult {
  double test_accuracy = 0, train_accuracy = 0;
  std::size_t test_correct = 0, train_correct = 0;
  ftskill::artmap::Diagnostics diag;
};

template <int M>
FamResult train_and_test(const Table& train, const Table& test, const ftskill::artmap::Config& config) {
  using Net = ftskill::artmap::FuzzyArtmap<M, kMaxCategoriesA, kMaxClasses>;
  std::unique_ptr<Net> net(new Net());
  if (!ftskill::ok(net->configure(config))) throw CommandError(ftskill::host::kExitUsage, "settings out of range");
  // Labels to ARTb classes in order of first appearance in the training set.
  std::map<long, std::uint16_t> classes;
  for (long l : train.labels) {
    if (classes.count(l) == 0) {
      if (classes.size() >= kMaxClasses) {
        throw CommandError(ftskill::host::kExitBadInput, "more than " + std::to_string(kMaxClasses) + " distinct labels");
      }
      classes.emplace(l, static_cast<std::uint16_t>(classes.size()));
    }
  }
  auto pattern = [](const std::vector<Unorm>& row, Unorm (&p)[M]) {
    for (int i = 0; i < M; ++i) p[i] = row[static_cast<std::size_t>(i)];
  };
  for (int e = 0; e < config.epochs; ++e) {
    for (std::size_t i = 0; i < train.x.size(); ++i) {
      Unorm p[M];
      pattern(train.x[i], p);
      (void)net->learn_class(p, classes.at(train.labels[i]));  // refusals are counted in diagnostics
    }
  }
  auto score = [&](const Table& t) {
    std::size_t correct = 0;
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      Unorm p[M];
      pattern(t.x[i], p);
      const ftskill::artmap::Prediction pr = net->predict(p);
      const auto it = classes.find(t.labels[i]);
      if (pr.found() && it != classes.end() && pr.category_b == it->second) ++correct;
    }
    return correct;
  };
  FamResult r;
  r.train_correct = score(train);
  r.test_correct = score(test);
  r.train_accuracy = static_cast<double>(r.train_correct) / static_cast<double>(train.x.size());
  r.test_accuracy = static_cast<double>(r.test_correct) / static_cast<double>(test.x.size());
  r.diag = net->diagnostics();
  return r;
}

using Runner = FamResult (*)(const Table&, const Table&, const ftskill::artmap::Config&);
template <std::size_t... I>
constexpr std::array<Runner, sizeof...(I)> make_runners(std::index_sequence<I...>) {
  return {{&train_and_test<static_cast<int>(I) + 1>...}};
}

Unorm setting(double v, const char* option, bool zero_allowed) {
  const Unorm u = ftskill::unorm_from_float(static_cast<float>(v));
  if (!zero_allowed && u == 0) {
    throw CommandError(ftskill::host::kExitUsage, std::string(option) + ": must be at least 1/32768 (the Unorm resolution)");
  }
  return u;
}

int fam(const FamOptions& o) {
  ftskill::artmap::Config c;
  c.rho_a = setting(o.rho_a, "--rho-a", true);
  c.rho_b = setting(o.rho_b, "--rho-b", true);
  c.rho_map = setting(o.rho_map, "--rho-map", false);
  c.alpha = setting(o.alpha, "--alpha", false);
  c.beta = setting(o.beta, "--beta", false);
  c.epochs = static_cast<std::uint16_t>(o.epochs);
  c.limit_a = static_cast<std::uint16_t>(o.capacity);
  const Table train = read_csv(o.train_path, 0);
  const Table test = read_csv(o.test_path, train.features);
  static constexpr auto runners = make_runners(std::make_index_sequence<kMaxFeatures>{});
  const FamResult r = runners[static_cast<std::size_t>(train.features - 1)](train, test, c);
  std::printf("features %d, training rows %zu, test rows %zu\n", train.features, train.x.size(), test.x.size());
  std::printf("test accuracy %.2f%% (%zu/%zu)\n", 100.0 * r.test_accuracy, r.test_correct, test.x.size());
  std::printf("train accuracy %.2f%% (%zu/%zu)\n", 100.0 * r.train_accuracy, r.train_correct, train.x.size());
  std::printf("categories ARTa %u of %u, ARTb %u\n", r.diag.used_a, r.diag.capacity_a, r.diag.used_b);
  std::printf("refused %u (capacity), conflicts %u\n", r.diag.refused, r.diag.conflicts);
  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["test_accuracy"] = r.test_accuracy;
    j["train_accuracy"] = r.train_accuracy;
    j["categories_a"] = r.diag.used_a;
    j["categories_b"] = r.diag.used_b;
    j["refused"] = r.diag.refused;
    j["conflicts"] = r.diag.conflicts;
    j["features"] = train.features;
    j["train_rows"] = train.x.size();
    j["test_rows"] = test.x.size();
    std::ofstream out(o.json_path);
    if (!out) throw CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json_path);
    out << j.dump(2) << "\n";
    if (!out) throw CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json_path);
  }
  return ftskill::host::kExitOk;
}

}  // namespace

void register_fam(CLI::App& app) {
  auto o = std::make_shared<FamOptions>();
  CLI::App* cmd = app.add_subcommand("fam", "Train and test the firmware's Fuzzy ARTMAP on CSV files (x1,...,xM,label)");
  cmd->add_option("--train", o->train_path, "training CSV: x1,...,xM,label per line")->required()->check(CLI::ExistingFile);
  cmd->add_option("--test", o->test_path, "test CSV, same columns")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rho-a", o->rho_a, "ARTa base vigilance")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--rho-b", o->rho_b, "ARTb vigilance (unused: each label is its own ARTb class)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--rho-map", o->rho_map, "map-field vigilance, (0, 1]")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "choice parameter, (0, 1]")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--beta", o->beta, "learning rate, (0, 1]; 1 = fast learning")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--epochs", o->epochs, "passes over the training set")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--capacity", o->capacity, "ARTa categories at most")
      ->check(CLI::Range(1, kMaxCategoriesA))->capture_default_str();
  cmd->add_option("--json", o->json_path, "write the results as JSON to FILE");
  cmd->callback([o]() { ftskill::host::run_command("fam", [&] { return fam(*o); }); });
}
