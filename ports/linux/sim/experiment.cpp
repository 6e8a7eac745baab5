// ports/linux/sim/experiment.cpp — see experiment.hpp.
#include "sim/experiment.hpp"

#include <cmath>
#include <stdexcept>

#include "kb/kb.hpp"

namespace ftskill::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

const char* stop_name(proto::StopReason r) {
  switch (r) {
    case proto::StopReason::kRobotCommand: return "robot command";
    case proto::StopReason::kInsertionComplete: return "insertion complete";
    case proto::StopReason::kFault: return "fault";
    case proto::StopReason::kHeartbeatLost: return "heartbeat lost";
    case proto::StopReason::kAckTimeout: return "ack timeout";
    case proto::StopReason::kOverload: return "overload";
    case proto::StopReason::kSensorFault: return "sensor fault";
    case proto::StopReason::kUnknownContactState: return "unknown contact state";
  }
  return "invalid";
}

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

Experiment::Experiment(const ExperimentSettings& s, CaptureWriter* capture)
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
  if (!s.kb_image.empty()) {  // flash the KB, as a production tool would before the first boot
    auto base = std::make_unique<kb::KnowledgeBase>();
    const kb::ImageError e = base->parse(s.kb_image.data(), s.kb_image.size());
    if (e != kb::ImageError::kOk) throw std::invalid_argument(std::string("knowledge-base image refused: ") + kb::to_string(e));
    if (!ok(write_kb_provisioning_image(storage_, *base))) throw std::runtime_error("cannot flash the knowledge base");
  }
  app_ = std::make_unique<Application>(clock_, console_, nullptr, network_.endpoint(0), *front_end_, storage_, board);
  if (!ok(app_->boot().ft_config)) throw std::runtime_error("the board refused its F/T configuration");
  if (!s.kb_image.empty() && !app_->boot().provisioned) throw std::runtime_error("the board did not boot from the flashed KB");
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
  // Boot: let the board tare in free space (256 samples) and see the robot's heartbeat.
  run_until([] { return false; }, 0.4);
}

void Experiment::tick() {
  clock_.advance_by_us(static_cast<std::uint64_t>(std::lround(settings_.scene.timestep_s * 1e6)));
  const auto t0 = std::chrono::steady_clock::now();
  robot_.advance();
  const auto t1 = std::chrono::steady_clock::now();
  while (app_->step()) {
  }
  const auto t2 = std::chrono::steady_clock::now();
  share_.physics_s += std::chrono::duration<double>(t1 - t0).count();
  share_.firmware_s += std::chrono::duration<double>(t2 - t1).count();
  CanRxFrame rx;
  auto& listener = network_.endpoint(2);
  while (listener.receive(rx)) {
    if (capture_ != nullptr) capture_->write(rx.frame, rx.timestamp_us);
  }
}

bool Experiment::run_until(const std::function<bool()>& done, double timeout_s) {
  const std::uint64_t end = clock_.now_us() + static_cast<std::uint64_t>(timeout_s * 1e6);
  while (clock_.now_us() < end) {
    tick();
    if (done()) return true;
  }
  return false;
}

void Experiment::bring_board_to_idle() {
  const skill::Mode m = app_->controller().status().mode;
  if (m == skill::Mode::kIdle || m == skill::Mode::kDone) return;
  if (m == skill::Mode::kFault) {
    robot_.command(proto::RobotCommandCode::kRepositionDone);
  } else {
    robot_.command(proto::RobotCommandCode::kStop);
  }
  run_until(
      [this] {
        const skill::Mode k = app_->controller().status().mode;
        return k == skill::Mode::kIdle || k == skill::Mode::kDone;
      },
      1.0);
}

AcquisitionOutcome Experiment::acquire_pkb() {
  AcquisitionOutcome out;
  robot_.new_episode();
  cell_.reset({0, 0, 0});
  bring_board_to_idle();
  run_until([] { return false; }, 0.05);
  robot_.new_episode();
  const std::uint64_t t0 = clock_.now_us();
  const std::uint32_t motions0 = robot_.counters().motions_executed;
  trace_ = &out.trace;
  robot_.command(proto::RobotCommandCode::kAcquireKnowledgeBase);
  bool started = false;
  const bool finished = run_until(
      [&] {
        const auto& st = app_->controller().status();
        if (st.mode == skill::Mode::kAcquisition) started = true;
        return started && st.mode != skill::Mode::kAcquisition && !robot_.moving();
      },
      settings_.acquisition_timeout_s);
  trace_ = nullptr;
  const auto& st = app_->controller().status();
  out.pkb_entries = static_cast<int>(app_->knowledge_base().size());
  out.motions = static_cast<int>(robot_.counters().motions_executed - motions0);
  out.sim_time_s = (clock_.now_us() - t0) * 1e-6;
  out.chamfered = st.chamfered;
  out.ok = finished && st.mode == skill::Mode::kDone && out.pkb_entries > 0;
  if (!started) {
    out.message = "the board did not start the acquisition";
  } else if (!finished) {
    out.message = "acquisition did not finish within the time limit";
  } else if (st.mode != skill::Mode::kDone) {
    out.message = std::string("acquisition ended in mode ") + skill::to_string(st.mode) + " (fault " +
                  skill::to_string(st.fault) + ")";
  } else {
    out.message = "ok";
  }
  return out;
}

InsertionOutcome Experiment::insert(const Offset& offset) {
  InsertionOutcome out;
  out.offset = offset;
  // As an operator would: reposition the arm first (free space above the part), then clear the
  // board (stop / reposition done), and let any FT_STOP that answers it pass before starting.
  robot_.new_episode();
  cell_.reset(offset);
  bring_board_to_idle();
  run_until([] { return false; }, 0.05);
  robot_.new_episode();
  trace_ = &out.trace;
  const std::uint64_t t0 = clock_.now_us();
  const std::uint8_t option = settings_.scene.chamfer_mm > 0 ? 1 : 2;  // chamfered / chamferless rules
  // The seed's end condition: 140 Z- motions of 0.3 mm = 42 mm, three-quarter depth (37.5 mm)
  // from the start height plus 0.5 mm for the Z+ corrections and the contact compression.
  const std::uint32_t depth_um = 42000;
  robot_.command(proto::RobotCommandCode::kInsert, option, depth_um);
  run_until([this] { return robot_.has_stop(); }, settings_.insertion_timeout_s);
  trace_ = nullptr;
  const auto& st = app_->controller().status();
  out.completed = robot_.has_stop() && robot_.last_stop().reason == proto::StopReason::kInsertionComplete;
  out.stop = robot_.has_stop() ? stop_name(robot_.last_stop().reason) : "none (time limit)";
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
