// `ftskill kb`: knowledge-base images (firmware/kb, the board's own parser and serialiser) and
// their readable forms. A contract: keep names, options and formats stable.
//
//   ftskill kb show   IMAGE | --given
//   ftskill kb export IMAGE | --given [--format csv|json] [-o FILE]
//   ftskill kb import FILE -o IMAGE [--format csv|json] [--kind given|acquired|enhanced]
//                     [--source chamfered|chamferless|hand]
// IMAGE is the binary image of docs/fuzzy.md ("Knowledge-base format"; magic FTKB, version,
// counts, CRC-32). --given uses the GVN-PKB built into the firmware (firmware/kb/given_pkb.hpp).
// A corrupt image is refused with the parser's reason (exit 3) and nothing is written.
// CSV form: '#' comment lines, of which "# kind: K" and "# source: S" set the metadata, a header
//   "fx,fy,fz,mx,my,mz,motion", then one entry a line: six values in [0,1] and a motion (X+ ... X-Y-).
// JSON form: {"format": "ftskill-kb", "version": 1, "kind": K, "source": S,
//   "entries": [{"pattern": [fx, fy, fz, mx, my, mz], "motion": "X+"}, ...]}
// Import refuses (exit 3, naming the line or entry) any malformed value, a motion that is not one of
// the twelve, and more than the firmware's capacity of entries. --format defaults to the file's
// extension (.json, else csv); --kind/--source override the file's metadata (default acquired /
// chamfered when the file has none).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "kb_json/kb_json.hpp"
#include "kb/given_pkb.hpp"
#include "kb/kb.hpp"

namespace {

using ftskill::Unorm;
using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitIoError;
using ftskill::host::kExitUsage;
namespace kb = ftskill::kb;

struct KbOptions {
  std::string image;
  bool given = false;
  std::string format;
  std::string output;
  std::string input;
  std::string kind;
  std::string source;
};

using ftskill::host::trim;
std::vector<std::string> split(const std::string& line) { return ftskill::host::split_csv(line); }

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(kExitIoError, "cannot read " + path);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw CommandError(kExitIoError, "cannot write " + path);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw CommandError(kExitIoError, "cannot write " + path);
}

// The store to show or export: the built-in GVN-PKB or a parsed image (refused with its reason).
std::unique_ptr<kb::KnowledgeBase> load(const KbOptions& o) {
  auto base = std::make_unique<kb::KnowledgeBase>();
  if (o.given) {
    if (!o.image.empty()) throw CommandError(kExitUsage, "give either IMAGE or --given, not both");
    if (!ftskill::ok(kb::load_given_pkb(*base))) throw CommandError(ftskill::host::kExitFailure, "GVN-PKB does not load");
    return base;
  }
  if (o.image.empty()) throw CommandError(kExitUsage, "IMAGE or --given is required");
  const std::vector<std::uint8_t> bytes = read_file(o.image);
  const kb::ImageError e = base->parse(bytes.data(), bytes.size());
  if (e != kb::ImageError::kOk) {
    throw CommandError(kExitBadInput, o.image + ": image refused: " + kb::to_string(e));
  }
  return base;
}

std::string value_text(Unorm v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", static_cast<double>(v) / 32768.0);
  return b;
}

std::string to_csv(const kb::KnowledgeBase& base) {
  std::string s = "# ftskill knowledge base, format " + std::to_string(kb::kImageVersion) + "\n";
  s += std::string("# kind: ") + kb::to_string(base.kind()) + "\n";
  s += std::string("# source: ") + kb::to_string(base.source()) + "\n";
  s += "fx,fy,fz,mx,my,mz,motion\n";
  for (std::size_t i = 0; i < base.size(); ++i) {
    const kb::Entry& e = base.entry(i);
    for (Unorm v : e.pattern) s += value_text(v) + ",";
    s += std::string(ftskill::to_string(e.motion)) + "\n";
  }
  return s;
}

struct Imported {
  std::vector<kb::Entry> entries;
  std::string kind;
  std::string source;
};

Imported from_csv(const std::string& text, const std::string& name) {
  Imported r;
  std::stringstream in(text);
  std::string line;
  std::size_t number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::string c = trim(t.substr(1));
      if (c.rfind("kind:", 0) == 0) r.kind = trim(c.substr(5));
      if (c.rfind("source:", 0) == 0) r.source = trim(c.substr(7));
      continue;
    }
    const std::string where = name + ": line " + std::to_string(number);
    const std::vector<std::string> f = split(t);
    if (!header_seen && !f.empty() && f[0] == "fx") {
      if (t != "fx,fy,fz,mx,my,mz,motion") throw CommandError(kExitBadInput, where + ": header must be fx,fy,fz,mx,my,mz,motion");
      header_seen = true;
      continue;
    }
    header_seen = true;
    if (f.size() != 7) {
      throw CommandError(kExitBadInput, where + ": expected 7 fields fx,fy,fz,mx,my,mz,motion, found " + std::to_string(f.size()));
    }
    kb::Entry e{};
    for (std::size_t i = 0; i < 6; ++i) {
      const std::string col = where + ", column " + std::to_string(i + 1);
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || end == f[i].c_str() || *end != '\0' || errno == ERANGE) {
        throw CommandError(kExitBadInput, col + ": '" + f[i] + "' is not a number");
      }
      e.pattern[i] = ftskill::host::kb_value(v, col);
    }
    e.motion = ftskill::host::kb_motion(f[6], where + ", column 7");
    r.entries.push_back(e);
  }
  return r;
}

Imported from_json(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw CommandError(kExitBadInput, name + ": not JSON: " + e.what());
  }
  ftskill::host::KbDocument d = ftskill::host::read_kb_json(j, name);
  return Imported{std::move(d.entries), d.kind, d.source};
}

std::string format_of(const std::string& option, const std::string& path) {
  if (!option.empty()) return option;
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0 ? "json" : "csv";
}

int run_show(const KbOptions& o) {
  const auto base = load(o);
  std::printf("knowledge base: %s, kind %s, source %s, %zu entries (capacity %zu), image %zu bytes, format %u\n",
              o.given ? "built-in GVN-PKB" : o.image.c_str(), kb::to_string(base->kind()), kb::to_string(base->source()),
              base->size(), kb::kCapacity, base->image_size(), static_cast<unsigned>(kb::kImageVersion));
  std::printf("%4s %8s %8s %8s %8s %8s %8s  %s\n", "#", "fx", "fy", "fz", "mx", "my", "mz", "motion");
  for (std::size_t i = 0; i < base->size(); ++i) {
    const kb::Entry& e = base->entry(i);
    std::printf("%4zu", i);
    for (Unorm v : e.pattern) std::printf(" %8.4f", static_cast<double>(v) / 32768.0);
    std::printf("  %s\n", ftskill::to_string(e.motion));
  }
  return ftskill::host::kExitOk;
}

int run_export(const KbOptions& o) {
  const auto base = load(o);
  const std::string format = format_of(o.format, o.output);
  const std::string text = format == "json" ? ftskill::host::kb_document_json(*base).dump(2) + "\n" : to_csv(*base);
  if (o.output.empty() || o.output == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    write_file(o.output, text.data(), text.size());
  }
  return ftskill::host::kExitOk;
}

int run_import(const KbOptions& o) {
  const std::vector<std::uint8_t> bytes = read_file(o.input);
  const std::string text(bytes.begin(), bytes.end());
  const Imported in = format_of(o.format, o.input) == "json" ? from_json(text, o.input) : from_csv(text, o.input);
  const std::string kind_name = !o.kind.empty() ? o.kind : (!in.kind.empty() ? in.kind : "acquired");
  const std::string source_name = !o.source.empty() ? o.source : (!in.source.empty() ? in.source : "chamfered");
  kb::Kind kind = kb::Kind::kAcquired;
  kb::Source source = kb::Source::kChamferedRules;
  if (!kb::parse_kind(kind_name.c_str(), kind)) {
    throw CommandError(o.kind.empty() ? kExitBadInput : kExitUsage, "kind '" + kind_name + "' is not given, acquired or enhanced");
  }
  if (!kb::parse_source(source_name.c_str(), source)) {
    throw CommandError(o.source.empty() ? kExitBadInput : kExitUsage,
                       "source '" + source_name + "' is not chamfered, chamferless or hand");
  }
  if (in.entries.size() > kb::kCapacity) {
    throw CommandError(kExitBadInput, o.input + ": " + std::to_string(in.entries.size()) + " entries, the firmware holds at most " +
                                          std::to_string(kb::kCapacity));
  }
  auto base = std::make_unique<kb::KnowledgeBase>();
  if (!ftskill::ok(base->assign(in.entries.data(), in.entries.size(), kind, source))) {
    throw CommandError(kExitBadInput, o.input + ": entries refused by the store");
  }
  std::vector<std::uint8_t> image(base->image_size());
  const ftskill::Result<std::size_t> n = base->serialise(image.data(), image.size());
  if (!n.ok()) throw CommandError(ftskill::host::kExitFailure, "serialise failed");
  write_file(o.output, image.data(), n.value());
  std::printf("wrote %s: %zu entries, kind %s, source %s, %zu bytes\n", o.output.c_str(), base->size(),
              kb::to_string(kind), kb::to_string(source), n.value());
  return ftskill::host::kExitOk;
}

}  // namespace

void register_kb(CLI::App& app) {
  auto opts = std::make_shared<KbOptions>();
  CLI::App* cmd = app.add_subcommand("kb", "Show, export and import knowledge-base images (ACQ-PKB, GVN-PKB, EKB)");
  cmd->require_subcommand(1);

  CLI::App* show = cmd->add_subcommand("show", "Print an image's header and entries");
  show->add_option("image", opts->image, "knowledge-base image file");
  show->add_flag("--given", opts->given, "use the built-in GVN-PKB instead of a file");
  show->callback([opts]() { ftskill::host::run_command("kb show", [&] { return run_show(*opts); }); });

  CLI::App* exp = cmd->add_subcommand("export", "Write an image as CSV or JSON");
  exp->add_option("image", opts->image, "knowledge-base image file");
  exp->add_flag("--given", opts->given, "use the built-in GVN-PKB instead of a file");
  exp->add_option("--format", opts->format, "csv or json (default: from -o's extension, else csv)")
      ->check(CLI::IsMember({"csv", "json"}));
  exp->add_option("-o,--output", opts->output, "output file (default: standard output)");
  exp->callback([opts]() { ftskill::host::run_command("kb export", [&] { return run_export(*opts); }); });

  CLI::App* imp = cmd->add_subcommand("import", "Build an image from CSV or JSON");
  imp->add_option("input", opts->input, "CSV or JSON file")->required();
  imp->add_option("-o,--output", opts->output, "image file to write")->required();
  imp->add_option("--format", opts->format, "csv or json (default: from the extension)")->check(CLI::IsMember({"csv", "json"}));
  imp->add_option("--kind", opts->kind, "given, acquired or enhanced (overrides the file)");
  imp->add_option("--source", opts->source, "chamfered, chamferless or hand (overrides the file)");
  imp->callback([opts]() { ftskill::host::run_command("kb import", [&] { return run_import(*opts); }); });
}
