// `ftskill replay-session`: plays a board session recorded by `ftskill sim --record` into a
// lockstep board and writes the frames that board sends (replay equivalence, docs/experiments.md, "Against the board image").
//
//   ftskill replay-session SESSION --target host|qemu[:IMAGE]|recorded --frames OUT [--console FILE]
//                          [--json FILE]
//
// Targets: host (the firmware core behind the lockstep link, in this process), qemu or qemu:IMAGE
// (the QEMU lockstep image; default image as `ftskill sim --target qemu`), recorded (no board: the
// frames the recording board sent, from the session's '=' records). OUT: one frame a line,
// "TIME_US ID#DATA" (the tick's board time, candump-style id and data), so two targets' files
// compare byte for byte. stdout: a summary, and what the frames show:
//   frames: N sent; acquisition yes|no (FT_STATUS mode acquiring, PKB entries P); patterns learned L
//   (largest FT_PROGRESS count); stops: REASON=N ... (FT_STOP reason bytes)
// Exit 0 when the session played to its end, 1 when the board failed (link error, refused line,
// no answer), 3 bad session file or board image, 4 unwritable output.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "host/exit_code.hpp"
#include "host/names.hpp"
#include "proto/messages.hpp"
#include "sim/lockstep_host.hpp"
#include "sim/session.hpp"

namespace {

using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitFailure;
using ftskill::host::kExitIoError;

struct ReplayOptions {
  std::string session;
  std::string target = "host";
  std::string frames_path;
  std::string console_path;
  std::string json_path;
};

// What the board's frames show: acquisition, learning, stops.
struct FrameFacts {
  std::uint64_t frames = 0;
  bool acquisition = false;
  int pkb_entries = 0;
  int patterns_learned = 0;
  std::map<std::string, int> stops;

  void see(const ftskill::CanFrame& f) {
    using namespace ftskill::proto;
    ++frames;
    AnyMessage m{};
    if (decode_any(f, kDefaultNodeId, m) != DecodeResult::kOk) return;
    if (m.kind == MessageKind::kFtStatus) {
      if (m.status.mode == BoardMode::kAcquiringKnowledgeBase) acquisition = true;
      if (m.status.pkb_count > pkb_entries) pkb_entries = m.status.pkb_count;
    } else if (m.kind == MessageKind::kFtProgress) {
      if (m.progress.patterns_learned > patterns_learned) patterns_learned = m.progress.patterns_learned;
    } else if (m.kind == MessageKind::kFtStop) {
      ++stops[ftskill::host::json_key(ftskill::proto::to_string(m.stop.reason))];
    }
  }
};

int run_replay(const ReplayOptions& o) {
  using namespace ftskill::sim;
  Session session;
  try {
    session = read_session(o.session);
  } catch (const std::runtime_error& e) {
    throw CommandError(kExitBadInput, e.what());
  }
  std::ofstream out(o.frames_path);
  if (!out) throw CommandError(kExitIoError, "--frames: cannot write " + o.frames_path);

  FrameFacts facts;
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<BoardStream> board;
  std::unique_ptr<LockstepHost> host;
  if (o.target != "recorded") {
    try {
      board = make_board(o.target);
    } catch (const std::exception& e) {
      throw CommandError(kExitBadInput, "--target " + o.target + ": " + e.what());
    }
    host = std::make_unique<LockstepHost>(*board);
  }
  std::string failure;
  std::uint64_t ticks = 0;
  try {
    // The flash the recording board booted from (a flashed KB), before the K line builds the board.
    if (host != nullptr) {
      for (const FlashRun& run : session.flash) host->flash(run.offset, run.bytes.data(), run.bytes.size());
    }
    for (const SessionTick& t : session.ticks) {
      if (host == nullptr) {
        for (const ftskill::CanFrame& f : t.recorded) {
          out << format_board_frame(t.time_us, f) << '\n';
          facts.see(f);
        }
        ++ticks;
        continue;
      }
      for (const std::string& line : t.lines) host->send_line(line);
      for (const ftskill::CanFrame& f : host->tick(t.time_us)) {
        out << format_board_frame(t.time_us, f) << '\n';
        facts.see(f);
      }
      ++ticks;
    }
    if (host != nullptr) host->end();
  } catch (const std::runtime_error& e) {
    failure = e.what();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.close();
  if (!out) throw CommandError(kExitIoError, "--frames: cannot write " + o.frames_path);
  if (!o.console_path.empty() && board != nullptr) {
    std::ofstream c(o.console_path);
    if (!c) throw CommandError(kExitIoError, "--console: cannot write " + o.console_path);
    c << board->console();
  }

  std::printf("replay-session: %s into %s: %llu of %zu ticks, %.2f s wall, %.0f ticks/s\n", o.session.c_str(),
              o.target.c_str(), static_cast<unsigned long long>(ticks), session.ticks.size(), wall,
              wall > 0 ? ticks / wall : 0.0);
  std::string stops;
  for (const auto& [reason, n] : facts.stops) stops += " " + reason + "=" + std::to_string(n);
  std::printf("frames: %llu sent; acquisition %s (PKB entries %d); patterns learned %d; stops:%s\n",
              static_cast<unsigned long long>(facts.frames), facts.acquisition ? "yes" : "no", facts.pkb_entries,
              facts.patterns_learned, stops.empty() ? " none" : stops.c_str());
  if (!o.json_path.empty()) {
    nlohmann::json j = {{"session", o.session},
                        {"target", o.target},
                        {"ticks", ticks},
                        {"session_ticks", session.ticks.size()},
                        {"wall_s", wall},
                        {"ticks_per_s", wall > 0 ? ticks / wall : 0.0},
                        {"frames", facts.frames},
                        {"acquisition", facts.acquisition},
                        {"pkb_entries", facts.pkb_entries},
                        {"patterns_learned", facts.patterns_learned},
                        {"stops", facts.stops},
                        {"error", failure}};
    std::ofstream jf(o.json_path);
    if (!jf) throw CommandError(kExitIoError, "--json: cannot write " + o.json_path);
    jf << j.dump(2) << '\n';
  }
  if (!failure.empty()) throw CommandError(kExitFailure, failure);
  return ftskill::host::kExitOk;
}

}  // namespace

void register_replay_session(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay-session", "Play a recorded board session into a lockstep board");
  cmd->add_option("SESSION", o->session, "session file (ftskill sim --record)")->required();
  cmd->add_option("--target", o->target, "host, qemu, qemu:IMAGE or recorded")
      ->check([](const std::string& t) {
        if (t == "host" || t == "qemu" || t == "recorded" || (t.rfind("qemu:", 0) == 0 && t.size() > 5)) return std::string();
        return std::string("--target: host, qemu, qemu:IMAGE or recorded, not '") + t + "'";
      })
      ->capture_default_str();
  cmd->add_option("--frames", o->frames_path, "write the board's frames, 'TIME_US ID#DATA' a line")->required();
  cmd->add_option("--console", o->console_path, "write what the board printed on its console");
  cmd->add_option("--json", o->json_path, "write the summary as JSON");
  cmd->callback([o]() { ftskill::host::run_command("replay-session", [&] { return run_replay(*o); }); });
}
