// ports/linux/sim/experiment.cpp — see experiment.hpp.
#include "sim/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "board/can_transfer_port.hpp"
#include "board/transfer_client.hpp"
#include "core/bytes.hpp"
#include "nnc/nnc_strategy.hpp"
#include "persist/record_store.hpp"
#include "som/som_image.hpp"
#include "kb/kb.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep_board/lockstep_board.hpp"

namespace ftskill::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double norm3(double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); }

}  // namespace

CellParameters simulation_cell_parameters(const ExperimentSettings& s) {
  CellParameters c;
  c.peg_mass_kg = static_cast<float>(peg_mass_kg(s.scene));
  c.peg_length_m = static_cast<float>(s.scene.peg_length_mm * 1e-3);
  // The seed's 140 Z- motions are three-quarter depth from the start height.
  c.insertion_step_um = 300;
  // Exploration (ACQ-PKB): descents in the same 0.3 mm steps, deep enough to reach the hole's
  // floor, where the centred peg meets the straight-down contact of Z+.
  c.descent_step_um = 300;
  c.max_descent_steps = static_cast<std::uint16_t>((s.scene.start_height_mm + s.scene.hole_depth_mm) / 0.3 + 20);
  c.full_scale_n = static_cast<float>(s.full_scale_n);
  c.full_scale_nm = static_cast<float>(s.full_scale_nm);
  c.full_scale_mz_nm = static_cast<float>(s.full_scale_mz_nm);
  c.online_learning = s.learning;  // seed 000 Table III: L_on / L_off
  return c;
}

ApplicationConfig simulation_board_config(const ExperimentSettings& s) {
  return cell_application_config(simulation_cell_parameters(s));
}

Experiment::Experiment(const ExperimentSettings& s, canio::CaptureWriter* capture)
    : settings_(s),
      capture_(capture),
      cell_(s.scene),
      robot_(cell_, network_.endpoint(1), clock_, s.robot) {
  const ApplicationConfig board = simulation_board_config(s);
  SensorModelConfig sensor;
  sensor.calibration = board.ft.calibration;  // the front end inverts the board's calibration
  // Noise in counts of that calibration (diagonal: N or N·m per count on each axis).
  const double force_lsb = board.ft.calibration.matrix[0][0], moment_lsb = board.ft.calibration.matrix[3][3];
  sensor.noise_counts = 0.0;
  if (force_lsb > 0 && moment_lsb > 0) {
    // One sigma in counts for all channels: the larger of the two requests, so neither is understated.
    sensor.noise_counts = std::fmax(s.noise_n / force_lsb, s.noise_nm / moment_lsb);
  }
  sensor.seed = s.seed;
  sensor.include_tool_load = true;
  cell_.reset({0, 0, 0});
  front_end_ = std::make_unique<SimFtFrontEnd>(cell_, clock_, sensor);
  // The KB to flash (`--kb FILE`), parsed as the board's parser would, before any board starts.
  std::unique_ptr<kb::KnowledgeBase> base;
  if (!s.kb_image.empty()) {
    base = std::make_unique<kb::KnowledgeBase>();
    const kb::ImageError e = base->parse(s.kb_image.data(), s.kb_image.size());
    if (e != kb::ImageError::kOk) throw std::invalid_argument(std::string("knowledge-base image refused: ") + kb::to_string(e));
  }
  // The board boots on blank flash; the KB goes onto it over CAN after boot (push_knowledge_base).
  // A session records the transfer's frames with the rest, so a replay takes the KB the same way.
  if (!s.record_path.empty()) {
    recorder_ = std::make_unique<SessionRecorder>(s.record_path, simulation_cell_parameters(s),
                                                  "ftskill sim, board " + s.board_target, std::vector<std::uint8_t>{});
  }
  if (s.board_target == "builtin") {
    FtFrontEnd* front_end = front_end_.get();
    CanBus* bus = &network_.endpoint(0);
    if (recorder_ != nullptr) {
      recording_front_end_ = std::make_unique<RecordingFrontEnd>(*front_end_, *recorder_);
      recording_bus_ = std::make_unique<RecordingCanBus>(network_.endpoint(0), *recorder_);
      front_end = recording_front_end_.get();
      bus = recording_bus_.get();
    }
    app_ = std::make_unique<Application>(clock_, console_, nullptr, *bus, *front_end, storage_, board);
    if (!ok(app_->boot().ft_config)) throw std::runtime_error("the board refused its F/T configuration");
  } else {
    remote_stream_ = make_board(s.board_target);
    remote_ = std::make_unique<LockstepHost>(*remote_stream_);
    remote_->send_cell(simulation_cell_parameters(s));
    remote_state_.chamfered = s.scene.chamfer_mm > 0;
    network_.endpoint(0);  // the bridge to the lockstep board
  }
  network_.endpoint(2);  // the capture listener
  robot_.on_move([this](const MoveRecord& m) {
    if (trace_ == nullptr) return;
    MotionSample sample;
    sample.primitive = m.primitive;
    sample.x_mm = m.pose_after.x_m * 1e3;
    sample.y_mm = m.pose_after.y_m * 1e3;
    sample.rz_deg = m.pose_after.rz_rad * kRadToDeg;
    sample.depth_mm = m.depth_after_m * 1e3;
    sample.force_n = norm3(m.wrench_after.fx, m.wrench_after.fy, m.wrench_after.fz);
    sample.torque_nm = norm3(m.wrench_after.mx, m.wrench_after.my, m.wrench_after.mz);
    sample.wrench = m.wrench_after;
    trace_->push_back(sample);
  });
  // Boot: let the board tare in free space (256 samples) and see the robot's heartbeat; a KB
  // (`--kb FILE`) goes onto it over CAN meanwhile, as `ftskill board push` puts one on a real board.
  const std::uint64_t boot_end_us = clock_.now_us() + 400000;
  if (base != nullptr) push_knowledge_base(*base);
  if (!s.map_image.empty()) push_map(s.map_image, s.monitor_stop);
  if (clock_.now_us() >= boot_end_us) throw std::runtime_error("the knowledge-base transfer outlasted the board's boot");
  run_until([] { return false; }, static_cast<double>(boot_end_us - clock_.now_us()) * 1e-6);
  // The board tells what it took over CAN: its FT_STATUS must count the pushed KB.
  if (base != nullptr && board_state().pkb_entries != static_cast<int>(base->size())) {
    throw std::runtime_error("the board did not take the pushed KB: it reports " +
                             std::to_string(board_state().pkb_entries) + " KB entries, the KB has " +
                             std::to_string(base->size()));
  }
}

void Experiment::push_knowledge_base(const kb::KnowledgeBase& base) {
  // The provisioning form the board stores (kind 1, nnc::kPersistLayoutKbOnly): u32 length + image.
  std::vector<std::uint8_t> image(kb::kMaxImageSize);
  const Result<std::size_t> n = base.serialise(image.data(), image.size());
  if (!n.ok()) throw std::invalid_argument("knowledge-base image refused: it does not serialise");
  std::vector<std::uint8_t> payload(4 + n.value());
  put_le32(payload.data(), static_cast<std::uint32_t>(n.value()));
  std::copy(image.begin(), image.begin() + static_cast<std::ptrdiff_t>(n.value()), payload.begin() + 4);
  push_image(persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, payload, "knowledge base");
}

void Experiment::push_image(std::uint8_t kind, std::uint16_t layout, const std::vector<std::uint8_t>& bytes,
                            const char* what) {
  // The integrator's tool on the cell's bus: an endpoint of its own; time passes one tick a wait.
  board::CanTransferPort port(network_.endpoint(kToolEndpoint), settings_.robot.node_id, [this] { tick(); }, 0);
  board::TransferClient client(port, clock_);
  const board::Outcome r = client.write(kind, layout, bytes.data(), bytes.size());
  if (!r.ok()) throw ImageRefused(kind, std::string("the board refused the pushed ") + what + ": " + r.message);
}

void Experiment::push_map(const std::vector<std::uint8_t>& image, bool stop_on_unknown) {
  push_image(persist::kKindContactStateMap, som::kImageVersion, image, "contact-state map");
  robot_.command(proto::RobotCommandCode::kMonitors, 1, stop_on_unknown ? 1u : 0u);
}

void Experiment::listen(const CanFrame& f) {
  if (monitor_ == nullptr) return;
  proto::FtMonitor m{};
  if (proto::decode(f, settings_.robot.node_id, m) != proto::DecodeResult::kOk || m.monitor != 0) return;
  ++monitor_->reports;
  if ((m.flags & proto::kMonitorFlagInContact) != 0) ++monitor_->in_contact;
  if ((m.flags & proto::kMonitorFlagUnknownSample) != 0) ++monitor_->unknown;
  const bool state = (m.flags & proto::kMonitorFlagUnknownState) != 0;
  if (state && !unknown_state_) ++monitor_->unknown_states;
  unknown_state_ = state;
  if ((m.flags & proto::kMonitorFlagInContact) == 0) return;  // the trace is of contacts
  const std::array<int, 3> unit{m.unit_x, m.unit_y, m.label == proto::kMonitorNoLabel ? -1 : m.label};
  if (monitor_->trace.empty() || monitor_->trace.back() != unit) monitor_->trace.push_back(unit);
}

Experiment::~Experiment() {
  try {
    finish();
  } catch (const std::exception&) {
    // A destructor cannot report; finish() is the place that does.
  }
}

void Experiment::finish() {
  if (remote_ != nullptr && !remote_->ended()) remote_->end();
  if (recorder_ != nullptr) recorder_->finish();
}

void Experiment::tick() {
  clock_.advance_by_us(static_cast<std::uint64_t>(std::lround(settings_.scene.timestep_s * 1e6)));
  const auto t0 = std::chrono::steady_clock::now();
  robot_.advance();
  if (press_m_ > 0 && robot_.moving()) {
    // collide(): the jog lands inside the move the robot just started, so the physics runs it.
    cell_.command_increment(0, 0, -press_m_, 0);
    press_m_ = 0;
  }
  const auto t1 = std::chrono::steady_clock::now();
  bool idle = true;
  if (app_ != nullptr) {
    while (app_->step()) idle = false;
  } else {
    idle = !remote_tick(clock_.now_us());
  }
  if (recorder_ != nullptr) recorder_->end_tick(clock_.now_us(), idle);
  const auto t2 = std::chrono::steady_clock::now();
  share_.physics_s += std::chrono::duration<double>(t1 - t0).count();
  share_.firmware_s += std::chrono::duration<double>(t2 - t1).count();
  CanRxFrame rx;
  auto& listener = network_.endpoint(2);
  while (listener.receive(rx)) {
    if (capture_ != nullptr) capture_->write(rx.frame, kCaptureEpochUs + rx.timestamp_us);
    listen(rx.frame);
  }
}

// The lockstep board's tick: what the robot sent since the last tick and the sensor's due sample
// go over the link; the board's answer goes onto the bus from its endpoint. After the first tick
// only ticks on the lockstep board's release grid (lockstep::kReleaseGridUs) are sent: the board runs
// nothing in the others, so what arrives in them waits for the next one, as the built-in board
// reads it then too; and QEMU's one-byte USART makes every line count (see session.hpp). Returns
// false for a tick not sent.
bool Experiment::remote_tick(std::uint64_t now) {
  if (remote_->counters().ticks > 0 && now % lockstep::kReleaseGridUs != 0) return false;
  auto& bridge = network_.endpoint(0);
  CanRxFrame rx;
  while (bridge.receive(rx)) {
    remote_->queue_frame(rx.frame);
    if (recorder_ != nullptr) recorder_->frame_in(rx.frame);
  }
  RawGaugeSample sample;
  if (front_end_->data_ready() && ok(front_end_->read(sample))) {
    remote_->queue_sample(sample);
    if (recorder_ != nullptr) recorder_->sample_in(sample);
  }
  const std::vector<CanFrame>& answer = remote_->tick(now);
  for (const CanFrame& f : answer) {
    observe(f);
    if (recorder_ != nullptr) recorder_->frame_out(f);
    if (bridge.send(f) != CanSendResult::kSent) {
      throw std::runtime_error("the simulated bus refused a frame of the lockstep board");
    }
  }
  return true;
}

void Experiment::observe(const CanFrame& f) {
  proto::AnyMessage m{};
  if (proto::decode_any(f, settings_.robot.node_id, m) != proto::DecodeResult::kOk) return;
  if (m.kind == proto::MessageKind::kFtStatus) {
    switch (m.status.mode) {
      case proto::BoardMode::kAcquiringKnowledgeBase: remote_state_.mode = skill::Mode::kAcquisition; break;
      case proto::BoardMode::kInserting: remote_state_.mode = skill::Mode::kInsertion; break;
      case proto::BoardMode::kStopped: remote_state_.mode = skill::Mode::kErrorRecovery; break;
      case proto::BoardMode::kFault: remote_state_.mode = skill::Mode::kFault; break;
      default: remote_state_.mode = skill::Mode::kIdle; break;
    }
    remote_state_.pkb_entries = m.status.pkb_count;
  } else if (m.kind == proto::MessageKind::kFtProgress) {
    remote_state_.patterns_learned = m.progress.patterns_learned;
    remote_state_.alignment_motions = m.progress.alignment_motions;
    remote_state_.motions = m.progress.motions;
    progress_since_stop_ = true;
  } else if (m.kind == proto::MessageKind::kFtStop) {
    progress_since_stop_ = false;
  }
}

BoardState Experiment::board_state() const {
  if (app_ == nullptr) return remote_state_;
  const skill::ControllerStatus& st = app_->nnc().controller().status();
  BoardState b;
  b.mode = st.mode;
  b.pkb_entries = static_cast<int>(app_->nnc().knowledge_base().size());
  b.patterns_learned = st.patterns_learned;
  b.alignment_motions = st.alignment_motions;
  b.motions = st.motions;
  b.chamfered = st.chamfered;
  return b;
}

bool Experiment::run_until(const std::function<bool()>& done, double timeout_s) {
  const std::uint64_t end = clock_.now_us() + static_cast<std::uint64_t>(timeout_s * 1e6);
  while (clock_.now_us() < end) {
    tick();
    if (done()) return true;
  }
  return false;
}

bool Experiment::bring_board_to_idle() {
  auto idle = [this] {
    const skill::Mode k = board_state().mode;
    return k == skill::Mode::kIdle || k == skill::Mode::kDone;
  };
  if (idle()) return true;
  // As an operator would: the arm was just moved away; let the sensor settle first, or the filtered
  // wrench of the fault's contact still reads over the limit and trips the board again (a limit
  // trips an idle board, too). Then clear it: reposition done for a fault, stop otherwise.
  for (int attempt = 0; attempt < 3; ++attempt) {
    run_until([] { return false; }, 0.1);
    robot_.command(board_state().mode == skill::Mode::kFault ? proto::RobotCommandCode::kRepositionDone
                                                             : proto::RobotCommandCode::kStop);
    if (run_until(idle, 1.0)) return true;
  }
  return false;
}

AcquisitionOutcome Experiment::acquire_pkb() {
  AcquisitionOutcome out;
  robot_.new_episode();
  cell_.reset({0, 0, 0});
  if (!bring_board_to_idle()) {
    out.message = std::string("the board did not return to idle (mode ") + skill::to_string(board_state().mode) + ")";
    return out;
  }
  run_until([] { return false; }, 0.05);
  robot_.new_episode();
  const std::uint64_t t0 = clock_.now_us();
  const std::uint32_t motions0 = robot_.counters().motions_executed;
  trace_ = &out.trace;
  robot_.command(proto::RobotCommandCode::kAcquireKnowledgeBase);
  bool started = false;
  const bool finished = run_until(
      [&] {
        const skill::Mode mode = board_state().mode;
        if (mode == skill::Mode::kAcquisition) started = true;
        return started && mode != skill::Mode::kAcquisition && !robot_.moving();
      },
      settings_.acquisition_timeout_s);
  trace_ = nullptr;
  monitor_ = nullptr;
  const BoardState st = board_state();
  out.pkb_entries = st.pkb_entries;
  out.motions = static_cast<int>(robot_.counters().motions_executed - motions0);
  out.sim_time_s = (clock_.now_us() - t0) * 1e-6;
  out.chamfered = st.chamfered;
  // A lockstep board reports kDone as idle (FT_STATUS has no "done").
  const bool done = st.mode == skill::Mode::kDone || (app_ == nullptr && st.mode == skill::Mode::kIdle);
  out.ok = finished && done && out.pkb_entries > 0;
  if (!started) {
    out.message = "the board did not start the acquisition";
  } else if (!finished) {
    out.message = "acquisition did not finish within the time limit";
  } else if (st.mode != skill::Mode::kDone && !(app_ == nullptr && st.mode == skill::Mode::kIdle)) {
    out.message = std::string("acquisition ended in mode ") + skill::to_string(st.mode);
    if (app_ != nullptr) out.message += std::string(" (fault ") + to_string(app_->nnc().controller().status().fault) + ")";
  } else {
    out.message = "ok";
  }
  return out;
}

InsertionOutcome Experiment::insert(const Offset& offset) { return run_insertion(offset, 0.0); }

InsertionOutcome Experiment::collide(const Offset& offset, double press_mm) {
  return run_insertion(offset, press_mm > 0 ? press_mm : 0.0);
}

InsertionOutcome Experiment::run_insertion(const Offset& offset, double press_mm) {
  InsertionOutcome out;
  out.offset = offset;
  // As an operator would: reposition the arm first (free space above the part), then clear the
  // board (stop / reposition done), and let any FT_STOP that answers it pass before starting.
  robot_.new_episode();
  cell_.reset(offset);
  if (!bring_board_to_idle()) {
    out.stop = std::string("none (the board did not return to idle: mode ") + skill::to_string(board_state().mode) + ")";
    return out;
  }
  run_until([] { return false; }, 0.05);
  robot_.new_episode();
  trace_ = &out.trace;
  monitor_ = &out.monitor;
  unknown_state_ = false;
  const std::uint64_t t0 = clock_.now_us();
  const std::uint8_t option = settings_.scene.chamfer_mm > 0 ? 1 : 2;  // chamfered / chamferless rules
  // The seed's end condition: 140 Z- motions of 0.3 mm = 42 mm, three-quarter depth (37.5 mm)
  // from the start height plus 0.5 mm for the Z+ corrections and the contact compression.
  const std::uint32_t depth_um = 42000;
  // collide(): down through the start height and press_mm into the part, in the board's first move.
  if (press_mm > 0) press_m_ = (settings_.scene.start_height_mm + press_mm) * 1e-3;
  robot_.command(proto::RobotCommandCode::kInsert, option, depth_um);
  run_until([this] { return robot_.has_stop(); }, settings_.insertion_timeout_s);
  press_m_ = 0;
  // A lockstep board's counts come in the FT_PROGRESS behind its FT_STOP (the same or the next tick).
  // (Usually already there: then no extra tick, and the run keeps the built-in board's timeline.)
  if (app_ == nullptr && robot_.has_stop() && !progress_since_stop_) {
    run_until([this] { return progress_since_stop_; }, 0.2);
  }
  trace_ = nullptr;
  monitor_ = nullptr;
  const BoardState st = board_state();
  out.completed = robot_.has_stop() && robot_.last_stop().reason == proto::StopReason::kInsertionComplete;
  out.stop = robot_.has_stop() ? proto::to_string(robot_.last_stop().reason) : "none (time limit)";
  out.inserted = cell_.inserted();
  out.success = out.completed && out.inserted;
  out.new_patterns = st.patterns_learned;
  out.alignment_motions = st.alignment_motions;
  out.total_motions = st.motions;
  out.sim_time_s = (clock_.now_us() - t0) * 1e-6;
  for (const MotionSample& m : out.trace) {
    out.peak_force_n = std::fmax(out.peak_force_n, m.force_n);
    out.peak_torque_nm = std::fmax(out.peak_torque_nm, m.torque_nm);
  }
  const Pose p = cell_.pose();
  out.final_xy_error_mm = (std::fabs(p.x_m) + std::fabs(p.y_m)) * 1e3;
  out.final_rz_deg = p.rz_rad * kRadToDeg;
  return out;
}

}  // namespace ftskill::sim
