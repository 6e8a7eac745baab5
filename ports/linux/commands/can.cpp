// `ftskill can`: tools for the CAN protocol (docs/can-protocol.md).
//
//   ftskill can encode MESSAGE [FIELD=VALUE ...] [--node N]
//       prints the frame as candump text, e.g. `ftskill can encode FT_MOTION Primitive=5 Step=100
//       Sequence=7` -> `101#..`. Fields are the DBC signal names, values raw integers; Crc is
//       computed, Counter defaults to 0.
//   ftskill can decode FILE.log [--node N] [--json FILE]
//       reads a candump log and prints one line a frame: time, id, message name, fields; frames
//       that are not ftskill's or do not decode are printed with the reason. Exit 3 with
//       FILE:LINE:COLUMN for a malformed line.
//   ftskill can demo --capture FILE.{log,pcap} [--node N] [--duration-ms MS]
//       writes the deterministic reference session (canio/demo.hpp) to a capture.
//   ftskill can slcan-adapter --link PATH [--mode echo|board] [--bus sim] [--duration S]
//                             [--capture FILE] [--node N]
//       creates a pty whose slave is linked at PATH and serves the Lawicel SLCAN protocol on it
//       (drivers/slcan SlcanAdapter), bridged to the in-process bus. --mode echo sends every frame
//       back; --mode board puts a BoardLink node (board heartbeat, supervision) on the bus.
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "canio/capture.hpp"
#include "capture/candump_reader.hpp"
#include "canio/demo.hpp"
#include "canio/message_fields.hpp"
#include "canio/serial.hpp"
#include "can_sim/can_sim.hpp"
#include "host/exit_code.hpp"
#include "host/host_clock.hpp"
#include "proto/board_link.hpp"
#include "slcan/slcan.hpp"

namespace {

using ftskill::host::CommandError;
namespace canio = ftskill::canio;
namespace capture = ftskill::capture;
namespace proto = ftskill::proto;

struct CanOptions {
  int node = 1;
  std::string message;
  std::vector<std::string> fields;
  std::string file;
  std::string json;
  std::string capture;
  std::uint32_t duration_ms = 1500;
  std::string link;
  std::string mode = "echo";
  double duration_s = 0;
};

std::string frame_text(const ftskill::CanFrame& f) {
  char line[64];
  const std::size_t n = canio::format_candump_line(f, 0, "x", line);
  const std::string s(line, n);
  return s.substr(s.find(' ', s.find(')') + 2) + 1);  // after "(0.000000) x "
}

int encode_command(const CanOptions& o) {
  proto::MessageKind kind;
  if (!canio::kind_from_name(o.message, kind)) {
    throw CommandError(ftskill::host::kExitUsage, "encode: unknown message '" + o.message + "' (see docs/ftskill.dbc)");
  }
  std::vector<std::pair<std::string, std::int64_t>> values;
  for (const std::string& f : o.fields) {
    const std::size_t eq = f.find('=');
    if (eq == std::string::npos || eq == 0) throw CommandError(ftskill::host::kExitUsage, "encode: '" + f + "' is not FIELD=VALUE");
    try {
      std::size_t used = 0;
      const long long v = std::stoll(f.substr(eq + 1), &used, 0);
      if (used != f.size() - eq - 1) throw std::invalid_argument("trailing");
      values.emplace_back(f.substr(0, eq), v);
    } catch (const std::exception&) {
      throw CommandError(ftskill::host::kExitUsage, "encode: '" + f + "': value is not an integer");
    }
  }
  proto::AnyMessage m;
  try {
    m = canio::message_from_fields(kind, values);
  } catch (const std::invalid_argument& e) {
    throw CommandError(ftskill::host::kExitUsage, std::string("encode: ") + e.what());
  }
  ftskill::CanFrame f;
  if (proto::encode_any(m, static_cast<std::uint8_t>(o.node), f) != ftskill::Status::kOk) {
    throw CommandError(ftskill::host::kExitUsage, "encode: a field is outside its range (docs/can-protocol.md)");
  }
  std::printf("%s\n", frame_text(f).c_str());
  return ftskill::host::kExitOk;
}

int decode_command(const CanOptions& o) {
  std::ifstream in(o.file);
  if (!in) throw CommandError(ftskill::host::kExitIoError, "decode: cannot read " + o.file);
  nlohmann::json out = nlohmann::json::array();
  std::string line;
  int line_no = 0;
  std::map<std::string, int> per_message;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = o.file + ":" + std::to_string(line_no) + ": ";
    capture::CaptureFrame cf;
    std::string_view iface;
    capture::CandumpLineError error;
    const capture::CandumpLineResult parsed =
        capture::parse_candump_line(line.data(), line.data() + line.size(), cf, iface, error);
    if (parsed == capture::CandumpLineResult::kBlank) continue;
    if (parsed == capture::CandumpLineResult::kError) {
      throw CommandError(ftskill::host::kExitBadInput, where + "column " + std::to_string(error.column) + ": " + error.what);
    }
    ftskill::CanFrame frame;
    if (!capture::to_can_frame(cf, frame)) {
      throw CommandError(ftskill::host::kExitBadInput,
                         where + (cf.fd ? "a CAN FD frame" : "an error frame") + ": ftskill frames are classic CAN");
    }
    proto::AnyMessage m{};
    const proto::DecodeResult d = proto::decode_any(frame, static_cast<std::uint8_t>(o.node), m);
    // Microseconds, as the log writer prints them (the reader keeps nanoseconds).
    const double t = static_cast<double>(cf.time_ns / 1000) * 1e-6;
    nlohmann::json j{{"time", t}, {"id", frame.id}, {"line", line_no}};
    std::string text;
    if (d != proto::DecodeResult::kOk) {
      text = std::string("- (") + proto::to_string(d) + ")";
      j["error"] = proto::to_string(d);
    } else {
      const char* name = proto::info(m.kind).name;
      ++per_message[name];
      j["message"] = name;
      text = name;
      for (const canio::FieldValue& f : canio::fields_of(m)) {
        text += std::string(" ") + f.name + "=" + (f.text != nullptr ? std::string(f.text) : std::to_string(f.raw));
        j["fields"][f.name] = f.raw;
      }
    }
    std::printf("%.6f %03X %s\n", t, frame.id, text.c_str());
    out.push_back(j);
  }
  if (!o.json.empty()) {
    std::ofstream js(o.json);
    if (!js) throw CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json);
    js << nlohmann::json{{"frames", out}, {"per_message", per_message}}.dump(1) << "\n";
  }
  return ftskill::host::kExitOk;
}

int demo_command(const CanOptions& o) {
  std::unique_ptr<canio::CaptureWriter> cap;
  try {
    cap = canio::open_capture(o.capture, "can0");
  } catch (const std::invalid_argument& e) {
    throw CommandError(ftskill::host::kExitUsage, e.what());
  } catch (const std::exception& e) {
    throw CommandError(ftskill::host::kExitIoError, e.what());
  }
  canio::DemoOptions d;
  d.node_id = static_cast<std::uint8_t>(o.node);
  d.duration_ms = o.duration_ms;
  const canio::DemoResult r = canio::run_demo(*cap, d);
  std::printf("demo frames=%llu motions_acked=%u retries=%u heartbeat_loss=%s capture=%s\n",
              static_cast<unsigned long long>(r.frames), r.motions_acked, r.retries,
              r.heartbeat_loss_seen ? "yes" : "no", o.capture.c_str());
  return ftskill::host::kExitOk;
}

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// Endpoint 1 of the sim bus: sends back every frame it receives.
void echo(ftskill::can_sim::SimCanEndpoint& ep) {
  ftskill::CanRxFrame rx;
  while (ep.receive(rx)) (void)ep.send(rx.frame);
}

int adapter_command(const CanOptions& o) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  ftskill::host::MonotonicClock clock;
  ftskill::can_sim::SimCanNetwork net(clock);
  canio::PtyEndpoint pty;
  try {
    pty.link_to(o.link);
  } catch (const std::exception& e) {
    throw CommandError(ftskill::host::kExitIoError, e.what());
  }
  std::unique_ptr<canio::CaptureWriter> cap;
  std::unique_ptr<canio::CapturingCanBus> tap;
  ftskill::CanBus* adapter_bus = &net.endpoint(0);
  if (!o.capture.empty()) {
    try {
      cap = canio::open_capture(o.capture, "slcan0");
    } catch (const std::exception& e) {
      throw CommandError(ftskill::host::kExitUsage, e.what());
    }
    const std::uint64_t epoch = static_cast<std::uint64_t>(std::time(nullptr)) * 1000000u;
    tap = std::make_unique<canio::CapturingCanBus>(net.endpoint(0), *cap, clock, epoch);
    adapter_bus = tap.get();
  }
  ftskill::slcan::SlcanAdapter adapter(pty, *adapter_bus);
  std::unique_ptr<proto::BoardLink> board;
  if (o.mode == "board") {
    proto::BoardLinkConfig c;
    c.node_id = static_cast<std::uint8_t>(o.node);
    board = std::make_unique<proto::BoardLink>(net.endpoint(1), c);
  }
  std::printf("slcan-adapter pty=%s link=%s mode=%s\n", pty.slave_path().c_str(), o.link.c_str(), o.mode.c_str());
  std::fflush(stdout);
  const std::uint64_t end_us = o.duration_s > 0 ? static_cast<std::uint64_t>(o.duration_s * 1e6) : UINT64_MAX;
  while (g_stop == 0 && clock.now_us() < end_us) {
    adapter.poll();
    if (board) {
      board->poll(clock.now_us());
      proto::LinkEvent e;
      while (board->next_event(e)) {
      }
    } else {
      echo(net.endpoint(1));
    }
    adapter.poll();
    clock.sleep_until_us(clock.now_us() + 500);
  }
  if (cap) cap->flush();
  std::printf("slcan-adapter commands=%u refused=%u frames_to_bus=%u frames_to_serial=%u\n", adapter.commands(),
              adapter.refused_commands(), adapter.frames_to_bus(), adapter.frames_to_serial());
  return ftskill::host::kExitOk;
}

}  // namespace

void register_can(CLI::App& app) {
  auto o = std::make_shared<CanOptions>();
  CLI::App* can = app.add_subcommand("can", "CAN protocol tools: encode, decode, demo capture, SLCAN adapter");
  can->require_subcommand(1);

  CLI::App* enc = can->add_subcommand("encode", "Encode one ftskill frame from DBC field names");
  enc->add_option("message", o->message, "message name, e.g. FT_MOTION")->required();
  enc->add_option("fields", o->fields, "FIELD=VALUE (raw integers)");
  enc->add_option("--node", o->node, "node id 1..15")->check(CLI::Range(1, 15))->capture_default_str();
  enc->callback([o]() { ftskill::host::run_command("can encode", [&] { return encode_command(*o); }); });

  CLI::App* dec = can->add_subcommand("decode", "Decode a candump log frame by frame");
  dec->add_option("file", o->file, "candump log")->required();
  dec->add_option("--node", o->node, "node id 1..15")->check(CLI::Range(1, 15))->capture_default_str();
  dec->add_option("--json", o->json, "write the decoded frames as JSON to FILE");
  dec->callback([o]() { ftskill::host::run_command("can decode", [&] { return decode_command(*o); }); });

  CLI::App* demo = can->add_subcommand("demo", "Write the reference board/robot session to a capture");
  demo->add_option("--capture", o->capture, "FILE.log (candump) or FILE.pcap (LINKTYPE_CAN_SOCKETCAN)")->required();
  demo->add_option("--node", o->node, "node id 1..15")->check(CLI::Range(1, 15))->capture_default_str();
  demo->add_option("--duration-ms", o->duration_ms, "session length")->check(CLI::Range(400, 600000))->capture_default_str();
  demo->callback([o]() { ftskill::host::run_command("can demo", [&] { return demo_command(*o); }); });

  CLI::App* ad = can->add_subcommand("slcan-adapter", "Serve SLCAN on a pty, bridged to the in-process bus");
  ad->add_option("--link", o->link, "path of the symlink to the pty slave")->required();
  ad->add_option("--mode", o->mode, "echo (frames come back) or board (a BoardLink node)")
      ->check(CLI::IsMember({"echo", "board"}))->capture_default_str();
  ad->add_option("--capture", o->capture, "also write the bus traffic to FILE.log or FILE.pcap");
  ad->add_option("--duration", o->duration_s, "seconds to run (default: until SIGTERM/SIGINT)");
  ad->add_option("--node", o->node, "node id 1..15")->check(CLI::Range(1, 15))->capture_default_str();
  ad->callback([o]() { ftskill::host::run_command("can slcan-adapter", [&] { return adapter_command(*o); }); });
}
