// `ftskill run`: runs the firmware core (the same Application as the board image) in the host
// port, on a simulated clock (default: as fast as the CPU allows, deterministic) or in real time.
//
//   ftskill run [--clock sim|realtime] [--duration SECONDS] [--json FILE] [--quiet]
//               [--can sim|socketcan:IFACE|slcan:DEVICE] [--bitrate N] [--capture FILE]
//               [--ft zero|replay:FILE] [--ft-config FILE] [--storage FILE]
//     --can           sim: the board on an in-process CAN bus of its own (no robot: it sends its
//                     heartbeat and status and waits for commands); socketcan:IFACE or
//                     slcan:DEVICE: a real bus, so a robot controller (or python-can) drives it
//                     (ports/linux/canio)
//     --capture FILE  every frame sent and received, as a candump log (*.log) or pcap (*.pcap)
//     --ft            zero: a quiet sensor, zero load, one sample a millisecond on the run's clock;
//                     replay:FILE: a recorded raw-counts trace (drivers/ft_replay CSV), one
//                     record per 1 ms acquisition period, then data-ready timeouts (a sensor fault)
//     --ft-config     the F/T pipeline configuration (TOML, drivers/ft_config/ft_config.hpp) over
//                     the development calibration (1 count = 1 mN or 0.1 mN·m)
//     --storage FILE  keep the board's records (knowledge base and ARTMAP weights, the
//                     configuration record) in FILE (NOR-flash semantics, 64 KiB, created if
//                     missing); default: a blank in-memory partition. The run boots from the
//                     configuration record it holds, as the board does (then --ft-config over it)
// Prints the board's console (task counters, controller, KB, link and F/T counters) and, with
// --json, writes
//   {"clock": "sim", "duration_s": 2.0, "tasks": [{"name", "runs", "overruns", "skipped",
//    "worst_us", "budget_us", "period_us"}], "passes": N, "idle_passes": N,
//    "controller": {"mode", "zone", "fault", "z_minus_motions", "alignment_motions", "motions",
//                   "patterns_learned", "learn_refused"},
//    "boot": {"given_pkb", "loaded_image", "pretrained_pairs"}, "kb_entries": N,
//    "artmap_categories": N, "can_frames_sent": N}
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/application.hpp"
#include "canio/canio.hpp"
#include "canio/capture.hpp"
#include "app/stored_configuration.hpp"
#include "file_storage/file_storage.hpp"
#include "ft_config/ft_config.hpp"
#include "ft_replay/ft_replay.hpp"
#include "host/exit_code.hpp"
#include "host/names.hpp"
#include "host/host_clock.hpp"
#include "host/stdio_console.hpp"

namespace {

struct RunOptions {
  std::string clock = "sim";
  double duration_s = 2.0;
  std::string json_path;
  bool quiet = false;
  std::string can = "sim";
  std::uint32_t bitrate = 500000;
  std::string capture_path;
  std::string ft = "zero";
  std::string ft_config_path;
  std::string storage_path;
};

// A blank NOR partition in memory: 4 blocks of 16 KiB, 4-byte program unit (the board's layout).
class MemoryStorage final : public ftskill::Storage {
 public:
  std::size_t size() const override { return bytes_.size(); }
  std::size_t block_size() const override { return kBlock; }
  std::size_t program_unit() const override { return 4; }
  ftskill::Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    if (offset > bytes_.size() || len > bytes_.size() - offset) return ftskill::Status::kOutOfRange;
    for (std::size_t i = 0; i < len; ++i) out[i] = bytes_[offset + i];
    return ftskill::Status::kOk;
  }
  ftskill::Status erase(std::size_t block) override {
    if (block >= bytes_.size() / kBlock) return ftskill::Status::kOutOfRange;
    for (std::size_t i = 0; i < kBlock; ++i) bytes_[block * kBlock + i] = 0xFF;
    return ftskill::Status::kOk;
  }
  ftskill::Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    if (offset % 4 != 0 || len % 4 != 0) return ftskill::Status::kInvalidArgument;
    if (offset > bytes_.size() || len > bytes_.size() - offset) return ftskill::Status::kOutOfRange;
    for (std::size_t i = 0; i < len; ++i) bytes_[offset + i] &= data[i];
    return ftskill::Status::kOk;
  }

 private:
  static constexpr std::size_t kBlock = 16 * 1024;
  std::vector<std::uint8_t> bytes_ = std::vector<std::uint8_t>(4 * kBlock, 0xFF);
};

// Zero load: counts 0 on six channels, one sample a millisecond of the given clock.
class QuietFrontEnd final : public ftskill::FtFrontEnd {
 public:
  explicit QuietFrontEnd(const ftskill::Clock& clock) : clock_(clock) {}
  bool data_ready() const override { return clock_.now_us() >= next_us_; }
  ftskill::Status read(ftskill::RawGaugeSample& out) override {
    if (!data_ready()) return ftskill::Status::kEmpty;
    out = ftskill::RawGaugeSample{};
    out.timestamp_us = clock_.now_us();
    out.channels = 6;
    out.sequence = sequence_++;
    next_us_ = (clock_.now_us() / 1000 + 1) * 1000;
    return ftskill::Status::kOk;
  }

 private:
  const ftskill::Clock& clock_;
  std::uint64_t next_us_ = 0;
  std::uint32_t sequence_ = 0;
};

void write_json(const RunOptions& o, const ftskill::Application& app, std::uint64_t frames_sent) {
  nlohmann::json j;
  j["clock"] = o.clock;
  j["duration_s"] = o.duration_s;
  j["passes"] = app.scheduler().counters().passes;
  j["idle_passes"] = app.scheduler().counters().idle_passes;
  j["tasks"] = nlohmann::json::array();
  for (std::size_t i = 0; i < app.scheduler().task_count(); ++i) {
    const auto& c = app.scheduler().config(i);
    const auto& s = app.scheduler().status(i);
    j["tasks"].push_back({{"name", c.name}, {"runs", s.runs}, {"overruns", s.overruns}, {"skipped", s.skipped},
                          {"worst_us", s.worst_run_us}, {"budget_us", c.budget_us}, {"period_us", c.period_us}});
  }
  const auto& s = app.nnc().controller().status();
  j["controller"] = {{"mode", ftskill::skill::to_string(s.mode)},
                     {"zone", ftskill::host::token(ftskill::proto::to_string(s.last_zone))},
                     {"fault", ftskill::to_string(s.fault)},
                     {"z_minus_motions", s.z_minus_motions},
                     {"alignment_motions", s.alignment_motions},
                     {"motions", s.motions},
                     {"patterns_learned", s.patterns_learned_total},
                     {"learn_refused", s.learn_refused}};
  j["boot"] = {{"given_pkb", app.nnc().boot_report().given_pkb},
               {"loaded_image", app.boot().loaded_image},
               {"pretrained_pairs", app.nnc().boot_report().pretrained_pairs}};
  j["kb_entries"] = app.nnc().knowledge_base().size();
  j["artmap_categories"] = app.nnc().network().categories_a();
  j["can_frames_sent"] = frames_sent;
  std::ofstream out(o.json_path);
  if (!out) throw ftskill::host::CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json_path);
  out << j.dump(2) << "\n";
}

template <typename ClockT, typename Idle>
void run_on(const RunOptions& o, ClockT& clock, Idle idle) {
  using namespace ftskill;
  host::StdioConsole console(stdout);
  const canio::CanSpec spec = canio::parse_can_spec(o.can);

  // Options are checked before anything is opened: bad input fails with nothing started.
  ApplicationConfig config;
  config.report_to_console = !o.quiet;
  if (!o.ft_config_path.empty()) {
    try {
      config.ft = host::read_ft_config_file(o.ft_config_path, config.ft);
    } catch (const std::exception& e) {
      throw host::CommandError(host::kExitBadInput, std::string("--ft-config: ") + e.what());
    }
  }
  std::unique_ptr<ft_replay::Trace> trace;
  if (o.ft.rfind("replay:", 0) == 0) {
    try {
      trace = std::make_unique<ft_replay::Trace>(ft_replay::read_trace_file(o.ft.substr(7)));
    } catch (const ft_replay::TraceError& e) {
      throw host::CommandError(host::kExitBadInput, std::string("--ft: ") + e.what());
    }
    if (trace->kind != ft_replay::TraceKind::kCounts) {
      throw host::CommandError(host::kExitBadInput, "--ft: " + o.ft.substr(7) +
                                                        " is a wrench trace; replay needs raw gauge counts");
    }
  } else if (o.ft != "zero") {
    throw host::CommandError(host::kExitUsage, "--ft: expected zero or replay:FILE, got '" + o.ft + "'");
  }
  QuietFrontEnd quiet(clock);
  std::unique_ptr<ft_replay::ReplaySource> replay;
  if (trace) replay = std::make_unique<ft_replay::ReplaySource>(*trace);
  FtFrontEnd& front_end = replay ? static_cast<FtFrontEnd&>(*replay) : static_cast<FtFrontEnd&>(quiet);

  MemoryStorage memory;
  FileStorage file(4, 16 * 1024, 4);
  Storage* storage = &memory;
  if (!o.storage_path.empty()) {
    const Status s = file.open(o.storage_path);
    if (!ok(s)) {
      throw host::CommandError(host::kExitIoError,
                               "--storage: cannot use " + o.storage_path + ": " + to_string(s) +
                                   " (a new file is created; an existing one must be 64 KiB)");
    }
    storage = &file;
  }

  // As the board boots: the configuration record of the storage, when it holds one (what
  // `ftskill board config set|load` writes), then --ft-config over it.
  const ConfigurationBoot stored = load_stored_configuration(*storage, config);
  if (stored.stored && !o.ft_config_path.empty()) config.ft = host::read_ft_config_file(o.ft_config_path, config.ft);
  if (!o.quiet) {
    std::printf("configuration: %s\n", stored.stored ? "the stored record"
                                          : stored.image.check != config::ImageCheck::kOk
                                              ? (std::string("the development defaults (the stored record was refused: ") +
                                                 config::to_string(stored.image.check) + ")").c_str()
                                              : "the development defaults");
  }

  auto opened = canio::open_can(spec, clock, o.bitrate);
  std::unique_ptr<canio::CaptureWriter> capture;
  std::unique_ptr<canio::CapturingCanBus> tap;
  if (!o.capture_path.empty()) {
    capture = canio::open_capture(o.capture_path, opened->capture_interface());
    tap = std::make_unique<canio::CapturingCanBus>(opened->bus(), *capture, clock);
  }
  CanBus& can = tap ? static_cast<CanBus&>(*tap) : opened->bus();

  auto app = std::make_unique<Application>(clock, console, nullptr, can, front_end, *storage, config);
  const auto end_us = static_cast<std::uint64_t>(o.duration_s * 1e6);
  while (clock.now_us() < end_us) {
    opened->service();
    if (!app->step()) idle(app->next_release_us());
  }
  app->write_report();
  if (capture) capture->flush();
  if (!o.json_path.empty()) write_json(o, *app, can.counters().tx_frames);
}

int run(const RunOptions& o) {
  using namespace ftskill;
  if (o.clock == "sim") {
    host::SimulatedClock clock;
    run_on(o, clock, [&](std::uint64_t t) { clock.advance_to_us(t); });
  } else {
    host::MonotonicClock clock;
    run_on(o, clock, [&](std::uint64_t t) { clock.sleep_until_us(t); });
  }
  return host::kExitOk;
}

}  // namespace

void register_run(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the firmware core on a simulated or real-time clock");
  cmd->add_option("--clock", opts->clock, "sim (deterministic, as fast as possible) or realtime")
      ->check(CLI::IsMember({"sim", "realtime"}))->capture_default_str();
  cmd->add_option("--duration", opts->duration_s, "seconds of firmware time to run")
      ->check(CLI::Range(0.001, 86400.0))->capture_default_str();
  cmd->add_option("--json", opts->json_path, "write the counters as JSON to FILE");
  cmd->add_flag("--quiet", opts->quiet, "print only the final report");
  cmd->add_option("--can", opts->can, "CAN transport: sim, socketcan:IFACE or slcan:DEVICE")->capture_default_str();
  cmd->add_option("--bitrate", opts->bitrate, "CAN bit rate (slcan)")->capture_default_str();
  cmd->add_option("--capture", opts->capture_path, "capture every frame to FILE (*.log candump, *.pcap)");
  cmd->add_option("--ft", opts->ft, "F/T source: zero (a quiet sensor) or replay:FILE (raw counts CSV)")
      ->capture_default_str();
  cmd->add_option("--ft-config", opts->ft_config_path, "F/T pipeline configuration (TOML)");
  cmd->add_option("--storage", opts->storage_path, "keep the KB and ARTMAP weights in FILE (64 KiB, NOR semantics)");
  cmd->callback([opts]() { ftskill::host::run_command("run", [&] { return run(*opts); }); });
}
