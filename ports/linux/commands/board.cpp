// `ftskill board`: a board's images over CAN, as the robot's side of the transfer
// (ports/linux/board, docs/can-protocol.md "Images over CAN (v2)"; docs/board-tool.md is the
// user's page). A contract: keep names, options and formats stable.
//
//   ftskill board push --can SPEC [--node N] --kind KIND [--layout N] [--raw] FILE
//   ftskill board pull --can SPEC [--node N] --kind KIND --out FILE [--raw]
//   ftskill board list --can SPEC [--node N] [--json]
//   ftskill board config get  --can SPEC [--node N] [NAME ...] [--json]
//   ftskill board config set  --can SPEC [--node N] [--from-defaults] NAME=VALUE ...
//   ftskill board config load --can SPEC [--node N] [--from-defaults] FILE
//   ftskill board info        --can SPEC [--node N] [--json]
//       ROBOT_COMMAND identify, the four FT_IDENTITY rows (firmware and commit, protocol version,
//       strategy, monitors, configuration, store), then the transfer's list
// Every subcommand also takes --bitrate B (SLCAN), --timeout-ms MS (one answer's wait) and
// --retries N (asks before a timeout). SPEC is socketcan:IFACE or slcan:DEVICE (ports/linux/canio).
// KIND is a name or a number: kb (1), kb-network (2), config (3), som-map (4), skill (5),
// quality-rules (6), policy (7), key (8). Kind 1 goes on the bus in the provisioning form the board
// keeps (the KB image's length, then the image: firmware/nnc, layout 0x0602): push takes the KB
// image `ftskill kb import` writes and wraps it, pull unwraps it (--raw: the bytes as they are).
//
// Exit status: 0 done; 1 the board refused (the reason's name and its detail explained), or what it
// sent back does not check (CRC); 2 bad command line (a kind, a field name, NAME=VALUE); 3 a bad
// file or value (a field out of its range: the field and its range named; a record the board's own
// rules would refuse; a file that is not an image of its kind); 4 the bus cannot be opened, or the
// board did not answer (timeout). Nothing is pushed after any error: `config set` and `config load`
// check every value and the whole record (config::validate) before the transfer begins.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "board/can_transfer_port.hpp"
#include "board/identity.hpp"
#include "board/image_kinds.hpp"
#include "board/transfer_client.hpp"
#include "canio/canio.hpp"
#include "config/board_config.hpp"
#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "host/host_clock.hpp"
#include "host/names.hpp"
#include "kb/kb.hpp"
#include "nnc/nnc_strategy.hpp"
#include "proto/messages.hpp"

namespace {

namespace board = ftskill::board;
namespace canio = ftskill::canio;
namespace config = ftskill::config;
using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitFailure;
using ftskill::host::kExitIoError;
using ftskill::host::kExitOk;
using ftskill::host::kExitUsage;
using Bytes = std::vector<std::uint8_t>;
using ftskill::CanBus;
using ftskill::Clock;

struct BoardOptions {
  std::string can;
  int node = ftskill::proto::kDefaultNodeId;
  std::uint32_t bitrate = 500000;
  int timeout_ms = 200;
  int retries = 5;
  std::string kind;
  int layout = -1;  // push: -1 = the kind's (default_layout)
  std::string file;
  std::string out;
  bool json = false;
  bool from_defaults = false;
  bool raw = false;  // push/pull: the file's bytes are the bytes on the bus
  std::vector<std::string> words;  // config get: names; config set: NAME=VALUE
};

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(kExitIoError, "cannot read " + path);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  if (out) out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!out) throw CommandError(kExitIoError, "cannot write " + path);
}

std::uint8_t kind_of(const std::string& text) {
  const std::optional<std::uint8_t> k = board::parse_kind(text);
  if (!k) throw CommandError(kExitUsage, "--kind '" + text + "' is not a kind: " + board::kind_choices() + ", or 1..255");
  return *k;
}

std::string describe(const config::FieldError& e, const std::string& name = {}) {
  char text[160];
  (void)config::describe(e, text, sizeof text, name.empty() ? nullptr : name.c_str());
  return text;
}

// ---- the bus and the client --------------------------------------------------------------------

class Session {
 public:
  explicit Session(const BoardOptions& o) : node_(o.node) {
    if (o.node < ftskill::proto::kMinNodeId || o.node > ftskill::proto::kMaxNodeId) {
      throw CommandError(kExitUsage, "--node must be 1..15, not " + std::to_string(o.node));
    }
    if (o.timeout_ms < 1 || o.retries < 0) throw CommandError(kExitUsage, "--timeout-ms must be >= 1 and --retries >= 0");
    const canio::CanSpec spec = canio::parse_can_spec(o.can);
    if (spec.kind == canio::CanSpec::Kind::kSim) {
      throw CommandError(kExitUsage, "--can sim is an in-process bus with no board on it: use socketcan:IFACE or slcan:DEVICE");
    }
    can_ = canio::open_can(spec, clock_, o.bitrate);
    where_ = can_->describe();
    port_ = std::make_unique<board::CanTransferPort>(can_->bus(), static_cast<std::uint8_t>(o.node),
                                                     [this] { can_->service(); });
    settings_.answer_timeout_us = static_cast<std::uint32_t>(o.timeout_ms) * 1000u;
    settings_.max_retries = static_cast<std::uint32_t>(o.retries);
    client_ = std::make_unique<board::TransferClient>(*port_, clock_, settings_);
  }

  board::TransferClient& client() { return *client_; }
  CanBus& bus() { return can_->bus(); }
  void wait() { port_->wait(); }
  const board::ClientSettings& settings() const { return settings_; }

  // Throws the outcome's failure with its exit status; `what` says what was being done.
  void check(const board::Outcome& r, const std::string& what) const {
    if (r.ok()) return;
    const bool unanswered = r.failure == board::Failure::kTimeout || r.failure == board::Failure::kTransport;
    std::string m = what + ": " + r.message;
    if (r.failure == board::Failure::kTimeout) m += "; is a board at node " + std::to_string(node_) + " on " + where_ + "?";
    throw CommandError(unanswered ? kExitIoError : kExitFailure, m);
  }

  const std::string& where() const { return where_; }
  const Clock& clock() const { return clock_; }

 private:
  ftskill::host::MonotonicClock clock_;
  int node_;
  std::string where_;
  board::ClientSettings settings_;
  std::unique_ptr<canio::OpenCan> can_;
  std::unique_ptr<board::CanTransferPort> port_;
  std::unique_ptr<board::TransferClient> client_;
};

// ---- push, pull, list ----------------------------------------------------------------------------

// The layout version the board's rules name for each kind this tool knows the form of
// (docs/board.md, "Images over CAN"): the knowledge base's two record layouts (firmware/nnc) and the
// configuration record's format.
std::optional<std::uint16_t> default_layout(std::uint8_t kind) {
  switch (kind) {
    case board::kKindKb: return ftskill::nnc::kPersistLayoutKbOnly;
    case board::kKindKbNetwork: return ftskill::nnc::kPersistLayout;
    case board::kKindConfig: return config::kImageFormat;
    default: return std::nullopt;
  }
}

std::uint16_t layout_of(std::uint8_t kind, int option) {
  if (option >= 0) {
    if (option > 0xFFFF) throw CommandError(kExitUsage, "--layout must be 0..65535 (0x0000..0xFFFF)");
    return static_cast<std::uint16_t>(option);
  }
  if (const std::optional<std::uint16_t> l = default_layout(kind)) return *l;
  throw CommandError(kExitUsage, "--layout is required for " + board::kind_label(kind) +
                                     " (this tool does not know its layout version)");
}

std::string kb_problem(const std::uint8_t* bytes, std::size_t n) {
  auto base = std::make_unique<ftskill::kb::KnowledgeBase>();
  const ftskill::kb::ImageError e = base->parse(bytes, n);
  return e == ftskill::kb::ImageError::kOk ? std::string() : ftskill::kb::to_string(e);
}

// The knowledge base's record forms (firmware/nnc): u32 length of the KB image, the KB image, then
// (kind 2 only) the ARTMAP weights. True when image is one, with a KB image that parses.
bool is_knowledge_record(const Bytes& image, bool weights_follow) {
  if (image.size() < 4) return false;
  const std::uint32_t n = ftskill::get_le32(image.data());
  if (n > image.size() - 4 || (!weights_follow && n != image.size() - 4)) return false;
  return kb_problem(image.data() + 4, n).empty();
}

// What goes on the bus for a file: kind 1 takes a KB image (what `ftskill kb import` writes) and
// sends it in the provisioning form the board keeps (its length, then the image), or a file already
// in that form; kinds 2 and 3 are checked as the board would read them. Anything else is sent as
// it is. Nothing goes on the bus for a file that is not an image of its kind (exit 3).
Bytes payload_of(std::uint8_t kind, const Bytes& file, const std::string& path, bool raw) {
  if (file.empty()) throw CommandError(kExitBadInput, path + ": empty file");
  if (raw) return file;
  if (kind == board::kKindKb) {
    if (is_knowledge_record(file, false)) return file;
    const std::string problem = kb_problem(file.data(), file.size());
    if (!problem.empty()) throw CommandError(kExitBadInput, path + ": not a knowledge-base image: " + problem);
    Bytes out(4);
    ftskill::put_le32(out.data(), static_cast<std::uint32_t>(file.size()));
    out.insert(out.end(), file.begin(), file.end());
    return out;
  }
  if (kind == board::kKindKbNetwork && !is_knowledge_record(file, true)) {
    throw CommandError(kExitBadInput, path + ": not a knowledge record (its length, a knowledge-base image, the weights)");
  }
  if (kind == board::kKindConfig) {
    config::BoardConfig c;
    const config::ImageResult r = config::parse(file.data(), file.size(), c);
    if (!r.ok()) {
      std::string why = config::to_string(r.check);
      if (r.check == config::ImageCheck::kBadField) why += ": " + describe(r.field);
      throw CommandError(kExitBadInput, path + ": not a configuration image: " + why);
    }
  }
  return file;
}

void push(Session& s, std::uint8_t kind, std::uint16_t layout, const Bytes& image, const std::string& what) {
  s.check(s.client().write(kind, layout, image.data(), image.size()), "push " + board::kind_label(kind));
  const board::ClientCounters& n = s.client().counters();
  std::printf("pushed %s as %s, layout %s: %zu bytes, CRC-32 %s (%u frames, %u segments resent)\n", what.c_str(),
              board::kind_label(kind).c_str(), board::layout_text(layout).c_str(), image.size(),
              board::hex32(ftskill::crc32(image.data(), image.size())).c_str(), n.frames_sent, n.segments_resent);
}

int run_push(const BoardOptions& o) {
  const std::uint8_t kind = kind_of(o.kind);
  const Bytes image = payload_of(kind, read_file(o.file), o.file, o.raw);
  const std::uint16_t layout = layout_of(kind, o.layout);
  Session s(o);
  push(s, kind, layout, image, o.file);
  return kExitOk;
}

int run_pull(const BoardOptions& o) {
  const std::uint8_t kind = kind_of(o.kind);
  Session s(o);
  board::Image image;
  s.check(s.client().read(kind, image), "pull " + board::kind_label(kind));
  std::printf("pulled %s, layout %s: %zu bytes, CRC-32 %s\n", board::kind_label(kind).c_str(),
              board::layout_text(image.layout).c_str(), image.bytes.size(), board::hex32(image.crc).c_str());
  if (kind == board::kKindKb && !o.raw && is_knowledge_record(image.bytes, false)) {
    // The provisioning form: the KB image alone goes to the file, as `ftskill kb` reads it.
    write_file(o.out, Bytes(image.bytes.begin() + 4, image.bytes.end()));
    std::printf("wrote the knowledge-base image (%zu bytes) to %s\n", image.bytes.size() - 4, o.out.c_str());
    return kExitOk;
  }
  write_file(o.out, image.bytes);
  std::printf("wrote %s\n", o.out.c_str());
  return kExitOk;
}

nlohmann::json images_json(const std::vector<board::ListedImage>& images) {
  nlohmann::json a = nlohmann::json::array();
  for (const board::ListedImage& e : images) {
    const char* name = board::kind_name(e.kind);
    a.push_back({{"kind", e.kind},
                 {"name", name != nullptr ? nlohmann::json(name) : nlohmann::json(nullptr)},
                 {"layout", e.layout},
                 {"length", e.length},
                 {"crc32", board::hex32(e.crc)}});
  }
  return a;
}

void print_images(const std::vector<board::ListedImage>& images, int node) {
  std::printf("%-5s %-14s %-7s %-8s %s\n", "kind", "name", "layout", "length", "crc32");
  for (const board::ListedImage& e : images) {
    const char* name = board::kind_name(e.kind);
    std::printf("%-5u %-14s %-7s %-8u %s\n", e.kind, name != nullptr ? name : "-", board::layout_text(e.layout).c_str(),
                e.length, board::hex32(e.crc).c_str());
  }
  std::printf("%zu image%s on node %d\n", images.size(), images.size() == 1 ? "" : "s", node);
}

int run_list(const BoardOptions& o) {
  Session s(o);
  std::vector<board::ListedImage> images;
  s.check(s.client().list(images), "list");
  if (o.json) {
    nlohmann::json j;
    j["node"] = o.node;
    j["images"] = images_json(images);
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  print_images(images, o.node);
  return kExitOk;
}

// ---- config ---------------------------------------------------------------------------------------

struct Assignment {
  std::string name;
  std::string value;
  std::string where;  // "FILE:LINE" for messages; empty on the command line
};

// NAME=VALUE; spaces around either are dropped.
std::optional<Assignment> split_assignment(const std::string& text, const std::string& where) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) return std::nullopt;
  Assignment a{ftskill::host::trim(text.substr(0, eq)), ftskill::host::trim(text.substr(eq + 1)), where};
  if (a.name.empty() || a.value.empty()) return std::nullopt;
  return a;
}

// Sets one field; an unknown name is a usage error (2), a bad value a bad input (3).
void assign(config::BoardConfig& c, const Assignment& a) {
  const config::FieldError e = config::parse_field(c, a.name.data(), a.name.size(), a.value.data(), a.value.size());
  if (e.ok()) return;
  const std::string text = describe(e, a.name);
  const std::string at = a.where.empty() ? "" : a.where + ": ";
  if (e.problem == config::FieldProblem::kUnknownName) throw CommandError(kExitUsage, at + text);
  throw CommandError(kExitBadInput, at + a.name + "=" + a.value + " refused: " + text);
}

// The board's configuration record; nothing when it holds none (it runs the development defaults).
std::optional<config::BoardConfig> pull_config(Session& s, board::Image& image) {
  const board::Outcome r = s.client().read(board::kKindConfig, image);
  if (!r.ok() && r.failure == board::Failure::kRefused && r.reason == ftskill::proto::TransferRefusal::kSize) {
    return std::nullopt;
  }
  s.check(r, "pull the configuration");
  config::BoardConfig c;
  const config::ImageResult p = config::parse(image.bytes.data(), image.bytes.size(), c);
  if (!p.ok()) {
    std::string why = config::to_string(p.check);
    if (p.check == config::ImageCheck::kBadField) why += ": " + describe(p.field);
    throw CommandError(kExitBadInput, "the board's configuration record does not read: " + why);
  }
  return c;
}

// Applies the assignments to the board's record (or, with from_defaults or when it holds none, to
// the development defaults), checks the whole record and pushes it. Every value was checked on
// its own before the bus was opened; the record's own rules are checked here, before the push.
int set_and_push(const BoardOptions& o, const std::vector<Assignment>& assignments) {
  {
    config::BoardConfig probe;  // each value against its field's range, before the bus is opened
    for (const Assignment& a : assignments) assign(probe, a);
  }
  Session s(o);
  config::BoardConfig c;
  board::Image before;
  bool stored = false;
  if (!o.from_defaults) {
    const std::optional<config::BoardConfig> pulled = pull_config(s, before);
    stored = pulled.has_value();
    if (pulled) c = *pulled;
    if (!pulled) std::fprintf(stderr, "ftskill board config: the board holds no configuration record; starting from the development defaults\n");
  }
  const config::BoardConfig old = c;
  for (const Assignment& a : assignments) assign(c, a);
  const config::FieldError e = config::validate(c);
  if (!e.ok()) throw CommandError(kExitBadInput, "the record would be refused, nothing pushed: " + describe(e));
  if (stored && c == old) {
    std::printf("no change: the board's configuration already holds these values\n");
    return kExitOk;
  }
  Bytes image(config::kImageSize);
  if (config::serialise(c, image.data(), image.size()) != config::kImageSize) {
    throw CommandError(kExitFailure, "the configuration does not serialise");
  }
  push(s, board::kKindConfig, config::kImageFormat, image, "the configuration");
  return kExitOk;
}

int run_config_get(const BoardOptions& o) {
  std::vector<std::size_t> fields;
  for (const std::string& name : o.words) {
    const std::size_t i = config::find_field(name.data(), name.size());
    if (i == config::kNoField) {
      throw CommandError(kExitUsage, describe(config::field_error(0, config::FieldProblem::kUnknownName), name));
    }
    fields.push_back(i);
  }
  if (fields.empty()) {
    for (std::size_t i = 0; i < config::kFieldCount; ++i) fields.push_back(i);
  }
  Session s(o);
  board::Image image;
  const std::optional<config::BoardConfig> pulled = pull_config(s, image);
  if (!pulled) {
    throw CommandError(kExitFailure, "the board holds no configuration record (it runs the development defaults)");
  }
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t i : fields) {
    const config::FieldRow& row = config::field(i);
    char text[config::kFieldTextCapacity];
    (void)config::format_field(*pulled, i, text, sizeof text);
    if (o.json) {
      if (row.kind == config::FieldKind::kBool) {
        values[row.name] = text[0] == '1';
      } else if (row.kind == config::FieldKind::kF32) {
        values[row.name] = std::strtod(text, nullptr);
      } else {
        values[row.name] = std::strtoll(text, nullptr, 10);
      }
      continue;
    }
    char range[64];
    (void)config::format_range(row, range, sizeof range);
    const std::string line = std::string(row.name) + "=" + text;
    std::printf("%-40s # %s%s%s\n", line.c_str(), range, row.unit[0] != '\0' ? " " : "", row.unit);
  }
  if (o.json) {
    nlohmann::json j;
    j["node"] = o.node;
    j["layout"] = image.layout;
    // The record's own CRC-32 (its last four bytes): the transfer's CRC over a record that ends in
    // its own CRC is the same for every record (the CRC-32 residue), so it names none.
    j["record_crc32"] = board::hex32(ftskill::get_le32(image.bytes.data() + image.bytes.size() - 4));
    j["fields"] = values;
    std::printf("%s\n", j.dump(2).c_str());
  }
  return kExitOk;
}

int run_config_set(const BoardOptions& o) {
  std::vector<Assignment> assignments;
  for (const std::string& w : o.words) {
    const std::optional<Assignment> a = split_assignment(w, "");
    if (!a) throw CommandError(kExitUsage, "expected NAME=VALUE, not '" + w + "'");
    assignments.push_back(*a);
  }
  if (assignments.empty()) throw CommandError(kExitUsage, "give at least one NAME=VALUE");
  return set_and_push(o, assignments);
}

// A file of NAME=VALUE lines; '#' starts a comment (what `config get` prints loads back).
std::vector<Assignment> read_config_text(const std::string& path) {
  const Bytes bytes = read_file(path);
  const std::string text(bytes.begin(), bytes.end());
  std::vector<Assignment> out;
  std::map<std::string, std::size_t> first_line;
  std::size_t number = 0, start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = ftskill::host::trim(line);
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    const std::optional<Assignment> a = split_assignment(line, where);
    if (!a) throw CommandError(kExitBadInput, where + ": expected NAME=VALUE, not '" + line + "'");
    const auto seen = first_line.emplace(a->name, number);
    if (!seen.second) {
      throw CommandError(kExitBadInput, where + ": " + a->name + " is set again (first at line " +
                                            std::to_string(seen.first->second) + ")");
    }
    out.push_back(*a);
  }
  if (out.empty()) throw CommandError(kExitBadInput, path + ": no NAME=VALUE line");
  return out;
}

int run_config_load(const BoardOptions& o) {
  std::vector<Assignment> assignments = read_config_text(o.file);
  for (Assignment& a : assignments) {
    // An unknown name in a file is a bad file (3), not a bad command line.
    if (config::find_field(a.name.data(), a.name.size()) == config::kNoField) {
      throw CommandError(kExitBadInput, a.where + ": " +
                                            describe(config::field_error(0, config::FieldProblem::kUnknownName), a.name));
    }
  }
  return set_and_push(o, assignments);
}

// ROBOT_COMMAND identify, the four FT_IDENTITY rows, then the transfer's list.
int run_info(const BoardOptions& o) {
  Session s(o);
  board::Identity id;
  const board::IdentityOutcome r =
      board::read_identity(s.bus(), static_cast<std::uint8_t>(o.node), s.clock(), [&s] { s.wait(); }, s.settings(), id);
  if (!r.ok) {
    throw CommandError(kExitIoError, "identify: " + r.message + "; is a board at node " + std::to_string(o.node) +
                                         " on " + s.where() + "?");
  }
  std::vector<board::ListedImage> images;
  s.check(s.client().list(images), "list");
  const std::string strategy = ftskill::proto::to_string(id.strategy);
  if (o.json) {
    nlohmann::json j;
    j["node"] = o.node;
    j["firmware"] = {{"version", id.firmware_text()}, {"commit", id.commit_text()}};
    j["protocol_version"] = id.protocol_version;
    j["node_id"] = id.node_id;
    j["strategy"] = {{"id", static_cast<int>(id.strategy)}, {"name", ftskill::host::token(strategy.c_str())}};
    j["monitors"] = id.monitors;
    j["configuration"] = {{"configured", id.configured()},
                          {"pending", id.configuration_pending()},
                          {"layout", id.configuration_layout},
                          {"crc32", board::hex32(id.configuration_crc)}};
    j["store"] = {{"images", id.image_count}, {"max_sector_erases", id.max_sector_erases}};
    j["images"] = images_json(images);
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("firmware %s, commit %s, protocol version %u, node %u\n", id.firmware_text().c_str(),
              id.commit_text().c_str(), id.protocol_version, id.node_id);
  std::printf("strategy %u (%s), monitors 0x%02X\n", static_cast<unsigned>(id.strategy), strategy.c_str(), id.monitors);
  std::printf("configuration: %s%s, format %s, CRC-32 %s\n",
              id.configured() ? "configured" : "the development defaults",
              id.configuration_pending() ? " (a newer record takes effect at the next reset)" : "",
              board::layout_text(id.configuration_layout).c_str(), board::hex32(id.configuration_crc).c_str());
  std::printf("store: %u image%s, most erases of a sector %u\n", id.image_count, id.image_count == 1 ? "" : "s",
              id.max_sector_erases);
  print_images(images, o.node);
  return kExitOk;
}

// ---- registration ---------------------------------------------------------------------------------

void add_bus_options(CLI::App* cmd, BoardOptions& o) {
  cmd->add_option("--can", o.can, "CAN transport: socketcan:IFACE or slcan:DEVICE")->required();
  cmd->add_option("--node", o.node, "the board's node id, 1..15")->capture_default_str();
  cmd->add_option("--bitrate", o.bitrate, "CAN bit rate (slcan)")->capture_default_str();
  cmd->add_option("--timeout-ms", o.timeout_ms, "wait this long for each answer before asking again")
      ->capture_default_str();
  cmd->add_option("--retries", o.retries, "asks without an answer before giving up")->capture_default_str();
}

template <typename F>
void on_run(CLI::App* cmd, const char* name, std::shared_ptr<BoardOptions> o, F run) {
  cmd->callback([o, name, run]() { ftskill::host::run_command(name, [&] { return run(*o); }); });
}

}  // namespace

void register_board(CLI::App& app) {
  auto o = std::make_shared<BoardOptions>();
  CLI::App* cmd = app.add_subcommand("board", "A board's images over CAN: push, pull, list, configuration");
  cmd->require_subcommand(1);
  const std::string kinds = "image kind: " + board::kind_choices() + " (or a number)";

  CLI::App* push_cmd = cmd->add_subcommand("push", "Write an image to the board (committed only when whole and CRC-checked)");
  add_bus_options(push_cmd, *o);
  push_cmd->add_option("--kind", o->kind, kinds)->required();
  push_cmd->add_option("--layout", o->layout, "layout version to announce (default: the board's for kinds 1-3)");
  push_cmd->add_flag("--raw", o->raw, "send the file's bytes as they are (kb: no provisioning form around it)");
  push_cmd->add_option("file", o->file, "the image file")->required();
  on_run(push_cmd, "board push", o, run_push);

  CLI::App* pull_cmd = cmd->add_subcommand("pull", "Read an image back from the board (CRC-checked)");
  add_bus_options(pull_cmd, *o);
  pull_cmd->add_option("--kind", o->kind, kinds)->required();
  pull_cmd->add_option("--out", o->out, "file to write the image to")->required();
  pull_cmd->add_flag("--raw", o->raw, "write the board's bytes as they are (kb: the provisioning form)");
  on_run(pull_cmd, "board pull", o, run_pull);

  CLI::App* list_cmd = cmd->add_subcommand("list", "The images the board holds: kind, layout, length, CRC-32");
  add_bus_options(list_cmd, *o);
  list_cmd->add_flag("--json", o->json, "print JSON instead of the table");
  on_run(list_cmd, "board list", o, run_list);

  CLI::App* config_cmd = cmd->add_subcommand("config", "The board's configuration record (image kind 3)");
  config_cmd->require_subcommand(1);
  CLI::App* get = config_cmd->add_subcommand("get", "Print fields as NAME=VALUE lines (all when none is named)");
  add_bus_options(get, *o);
  get->add_option("names", o->words, "field names (docs/config.md)");
  get->add_flag("--json", o->json, "print JSON instead of the lines");
  on_run(get, "board config get", o, run_config_get);

  CLI::App* set = config_cmd->add_subcommand("set", "Change fields: pull, check every value and the record, push");
  add_bus_options(set, *o);
  set->add_option("assignments", o->words, "NAME=VALUE ...")->required();
  set->add_flag("--from-defaults", o->from_defaults, "start from the development defaults, not from the board's record");
  on_run(set, "board config set", o, run_config_set);

  CLI::App* load = config_cmd->add_subcommand("load", "Set the fields a file of NAME=VALUE lines names ('#' comments)");
  add_bus_options(load, *o);
  load->add_option("file", o->file, "the text file")->required();
  load->add_flag("--from-defaults", o->from_defaults,
                 "start from the development defaults, not from the board's record");
  on_run(load, "board config load", o, run_config_load);

  CLI::App* info = cmd->add_subcommand("info", "The board's identity (FT_IDENTITY after identify) and its images");
  add_bus_options(info, *o);
  info->add_flag("--json", o->json, "print JSON");
  on_run(info, "board info", o, run_info);
}
