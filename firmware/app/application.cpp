#include "app/application.hpp"

#include "build_info.hpp"
#include "config/board_config.hpp"
#include "core/text_writer.hpp"
#include "proto/fault_wire.hpp"

namespace ftskill {

namespace {

constexpr bool valid_specs() {
  for (const TaskSpec& s : Application::kTaskSpecs) {
    if (s.name == nullptr || s.period_us == 0 || s.budget_us == 0 || s.budget_us > s.period_us) return false;
  }
  // The safety supervisor must be the one most urgent task.
  for (std::size_t i = 1; i < Application::kTaskCount; ++i) {
    if (Application::kTaskSpecs[i].priority <= Application::kTaskSpecs[0].priority) return false;
  }
  return true;
}
static_assert(valid_specs(), "Application::kTaskSpecs: bad period, budget or priority");

constexpr TaskConfig bind(const TaskSpec& spec, void (*entry)(void*), void* self) {
  return TaskConfig{spec.name, spec.period_us, spec.budget_us, spec.priority, entry, self};
}

// Round-to-nearest float -> integer milli-units, saturated; NaN becomes 0.
std::int32_t to_milli(float v) {
  if (!(v == v)) return 0;
  const float m = v * 1000.0f;
  if (m >= 2147483520.0f) return 2147483647;
  if (m <= -2147483520.0f) return -2147483647;
  return static_cast<std::int32_t>(m >= 0.0f ? m + 0.5f : m - 0.5f);
}

std::uint32_t to_milli_unsigned(float v) {
  if (!(v > 0.0f)) return 0;
  const float m = v * 1000.0f;
  if (m >= 4294967040.0f) return 4294967295u;
  return static_cast<std::uint32_t>(m + 0.5f);
}

proto::BoardMode board_mode(Activity a) {
  switch (a) {
    case Activity::kIdle: return proto::BoardMode::kIdle;
    case Activity::kInserting: return proto::BoardMode::kInserting;
    case Activity::kAcquiring: return proto::BoardMode::kAcquiringKnowledgeBase;
    case Activity::kStopped: return proto::BoardMode::kStopped;
    case Activity::kFault: return proto::BoardMode::kFault;
  }
  return proto::BoardMode::kFault;
}

// The strategy's command for a ROBOT_COMMAND; false for the board's own (tare, monitor).
bool strategy_command(const proto::RobotCommand& c, Command& out) {
  out.option = c.option;
  out.argument = c.argument;
  switch (c.command) {
    case proto::RobotCommandCode::kAcquireKnowledgeBase: out.kind = CommandKind::kAcquire; return true;
    case proto::RobotCommandCode::kInsert: out.kind = CommandKind::kStart; return true;
    case proto::RobotCommandCode::kStop: out.kind = CommandKind::kStop; return true;
    case proto::RobotCommandCode::kClearKnowledgeBase: out.kind = CommandKind::kForget; return true;
    case proto::RobotCommandCode::kRepositionDone: out.kind = CommandKind::kResume; return true;
    case proto::RobotCommandCode::kMonitor:
    case proto::RobotCommandCode::kTare:
    case proto::RobotCommandCode::kSelectStrategy:
    case proto::RobotCommandCode::kMonitors:
    case proto::RobotCommandCode::kIdentify: break;
  }
  return false;
}

// The images this build takes over CAN (docs/board.md, "Images over CAN"): the seed 000 knowledge
// in both forms, the configuration record and the contact-state map, each written and read back.
constexpr ImageRule kImageRules[] = {
    {persist::kKindKnowledgeBase, nnc::kPersistLayoutKbOnly, true, true},
    {persist::kKindKnowledge, nnc::kPersistLayout, true, true},
    {persist::kKindConfiguration, config::kImageFormat, true, true},
    {persist::kKindContactStateMap, som::kImageVersion, true, true},
};
constexpr std::size_t kImageRuleCount = sizeof(kImageRules) / sizeof(kImageRules[0]);

bool is_limit(ft::FtFault f) { return f == ft::FtFault::kForceLimit || f == ft::FtFault::kTorqueLimit; }

// The board's cause of a latched F/T fault: a force or torque over its limit is that limit (error
// recovery), anything else the sensor.
Fault fault_of(ft::FtFault f) {
  if (f == ft::FtFault::kForceLimit) return Fault::kForceLimit;
  if (f == ft::FtFault::kTorqueLimit) return Fault::kTorqueLimit;
  return Fault::kSensorFault;
}

// The board's cause of a link event that stopped motion.
Fault fault_of(proto::LinkEventKind k) {
  switch (k) {
    case proto::LinkEventKind::kMotionFailed: return Fault::kMotionRejected;
    case proto::LinkEventKind::kMotionTimedOut: return Fault::kMotionTimeout;
    case proto::LinkEventKind::kHeartbeatLost: return Fault::kHeartbeatLost;
    default: return Fault::kLinkFault;
  }
}

}  // namespace

ft::FtConfig development_ft_config() {
  ft::FtConfig c{};
  c.calibration.channels = 6;
  for (int axis = 0; axis < 6; ++axis) {
    for (int ch = 0; ch < ft::kMaxChannels; ++ch) c.calibration.matrix[axis][ch] = 0.0f;
    c.calibration.matrix[axis][axis] = axis < 3 ? 0.001f : 0.0001f;
  }
  c.health.stuck_window = 0;
  c.filter.sample_rate_hz = static_cast<float>(Application::kFtRateHz);
  return c;
}

ApplicationConfig::ApplicationConfig() = default;

Application::Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, CanBus& can,
                         FtFrontEnd& front_end, Storage& storage, const ApplicationConfig& config)
    : clock_(clock),
      console_(console),
      watchdog_(watchdog),
      storage_(storage),
      store_(storage),
      report_to_console_(config.report_to_console),
      persist_(config.persist),
      configuration_(config.configuration),
      link_(can, config.link),
      acquisition_(front_end, clock, pipeline_, config.acquisition),
      nnc_(config.nnc),
      contact_monitor_(config.contact_state_monitor),
      images_(store_, *this, kImageRules, kImageRuleCount),
      transfer_(images_, images_, *this, config.transfer),
      configuration_crc_(config.configuration_crc),
      flash_wear_warning_erases_(config.flash_wear_warning_erases),
      throttle_(config.min_save_interval_us),
      tasks_{bind(kTaskSpecs[0], &Application::safety_entry, this),
             bind(kTaskSpecs[1], &Application::ft_entry, this),
             bind(kTaskSpecs[2], &Application::control_entry, this),
             bind(kTaskSpecs[3], &Application::telemetry_entry, this),
             bind(kTaskSpecs[4], &Application::status_entry, this),
             bind(kTaskSpecs[5], &Application::heartbeat_entry, this),
             bind(kTaskSpecs[6], &Application::transfer_entry, this),
             bind(kTaskSpecs[7], &Application::persist_entry, this),
             bind(kTaskSpecs[8], &Application::report_entry, this)},
      scheduler_(clock, tasks_, watchdog) {
  boot_.ft_config = pipeline_.configure(config.ft);
  boot_.load = load();
  boot_.loaded_image = ok(boot_.load);
  knowledge_->boot(boot_.loaded_image);
  load_contact_map();
  announce();
}

void Application::announce() { link_.set_announced(strategy_id_, monitors_running(), configuration_); }

void Application::load_contact_map() {
  std::uint32_t n = 0;
  const std::uint8_t* bytes = images_.stage_record(persist::kKindContactStateMap, n);
  if (bytes == nullptr) return;
  boot_.map_check = contact_monitor_.check_map_image(bytes, n, pipeline_.config().normalisation.full_scale);
  boot_.map_loaded = boot_.map_check.ok() && contact_monitor_.load_map_image(bytes, n) == som::ImageRefusal::kNone;
}

Status Application::attach(Monitor& m) {
  if (monitor_count_ >= kMaxMonitors) return Status::kFull;
  monitors_[monitor_count_++] = &m;
  return Status::kOk;
}

Status Application::select(Strategy& s, proto::StrategyId id) {
  if (moving(strategy_->status().activity)) return Status::kRefused;
  strategy_ = &s;
  strategy_id_ = id;
  motion_pending_ack_ = false;
  announce();
  return Status::kOk;
}

// ---- tasks --------------------------------------------------------------------------------------

void Application::safety_entry(void* self) { static_cast<Application*>(self)->safety(); }
void Application::ft_entry(void* self) { static_cast<Application*>(self)->acquisition_.step(); }
void Application::control_entry(void* self) { static_cast<Application*>(self)->control(); }

void Application::safety() {
  const std::uint64_t now = clock_.now_us();
  if (!ok(boot_.ft_config) && !sensor_fault_latched_) {
    sensor_fault_latched_ = true;
    strategy_->on_fault(Fault::kSensorFault, now);
    drain_requests(now);
  }
  link_.poll(now);
  proto::LinkEvent e;
  while (link_.next_event(e)) handle(e);
  // A fault the acquisition latched between two control runs is never missed.
  const ft::FtFault f = acquisition_.latched_fault();
  if (f != ft::FtFault::kNone) {
    acquisition_.clear_latched_fault();
    ++counters_.sensor_faults;
    strategy_->on_fault(fault_of(f), now);
    drain_requests(now);
  }
}

void Application::handle(const proto::LinkEvent& e) {
  const std::uint64_t now = e.time_us;
  switch (e.kind) {
    case proto::LinkEventKind::kCommand:
      // A stop command: the link already sent FT_STOP "robot command" when it accepted it; the
      // strategy's own stop in answer is not sent again (one FT_STOP per cause).
      if (e.command.command == proto::RobotCommandCode::kStop) link_reported_ = true;
      command(e.command, now);
      break;
    case proto::LinkEventKind::kMotionAcked:
      // The link has matched the acknowledgement to its motion in flight (one sequence number a
      // motion, the one on the wire); it is the strategy's when the strategy has one out.
      if (motion_pending_ack_) {
        motion_pending_ack_ = false;
        strategy_->on_motion_done(now);
        motion_in_flight_.time_us = now;
        contact_monitor_.on_step(motion_in_flight_);
        for (std::size_t i = 0; i < monitor_count_; ++i) monitors_[i]->on_step(motion_in_flight_);
        drain_monitor_reports();
      }
      break;
    case proto::LinkEventKind::kMotionFailed:
    case proto::LinkEventKind::kMotionTimedOut:
    case proto::LinkEventKind::kHeartbeatLost:
    case proto::LinkEventKind::kBusOff: {
      // The link already sent FT_STOP and FT_FAULT (or cannot, bus-off): the strategy only latches.
      motion_pending_ack_ = false;
      link_reported_ = true;
      strategy_->on_fault(fault_of(e.kind), now);
      break;
    }
    case proto::LinkEventKind::kToolOrientation:
      (void)pipeline_.set_gravity_direction(static_cast<float>(e.orientation.gx) / proto::kGravityQ14,
                                            static_cast<float>(e.orientation.gy) / proto::kGravityQ14,
                                            static_cast<float>(e.orientation.gz) / proto::kGravityQ14);
      break;
    case proto::LinkEventKind::kRobotState:
      strategy_->on_robot_state(static_cast<RobotState>(e.robot_state), now);
      break;
    case proto::LinkEventKind::kPose:
      pose_ = e.pose;
      ++counters_.poses;
      strategy_->on_pose(e.pose);
      break;
    case proto::LinkEventKind::kHeartbeatRestored:
    case proto::LinkEventKind::kBusOffRecovered:
      break;
  }
  drain_requests(now);
  link_reported_ = false;
}

void Application::command(const proto::RobotCommand& c, std::uint64_t now) {
  ++counters_.commands;
  Status s = Status::kOk;
  Command sc;
  if (strategy_command(c, sc)) {
    const bool was_fault = strategy_->status().activity == Activity::kFault;
    s = strategy_->on_command(sc, now);
    if (sc.kind == CommandKind::kResume && was_fault) {
      sensor_fault_latched_ = false;
      if (ok(s) && !ok(boot_.ft_config)) {
        sensor_fault_latched_ = true;  // a pipeline that never configured stays a fault
        strategy_->on_fault(Fault::kSensorFault, now);
      }
    }
  } else if (c.command == proto::RobotCommandCode::kTare) {
    s = pipeline_.request_tare();
  } else if (c.command == proto::RobotCommandCode::kSelectStrategy) {
    s = Status::kNotSupported;  // an id this board does not offer
    for (const Offered& o : offered_) {
      if (static_cast<std::uint8_t>(o.id) == c.option) s = select(*o.strategy, o.id);
    }
  } else if (c.command == proto::RobotCommandCode::kIdentify) {
    identity_rows_pending_ = proto::kIdentityRows;  // the transfer task queues them
    ++counters_.identities;
  } else if (c.command == proto::RobotCommandCode::kMonitors) {
    // Option: the monitors to run (bit 0 the contact-state map, the only one this board has);
    // argument bit 0: stop on an unknown state (else report only).
    if ((c.option & ~1u) != 0) {
      s = Status::kNotSupported;
    } else {
      contact_monitor_.set_enabled((c.option & 1u) != 0);
      contact_monitor_.set_stop_on_unknown((c.argument & 1u) != 0);
      announce();
    }
  } else {
    s = Status::kNotSupported;  // monitor: not on this board yet
  }
  if (!ok(s)) ++counters_.commands_refused;
}

void Application::drain_requests(std::uint64_t now) {
  Request r;
  while (strategy_->take_request(r)) {
    switch (r.kind) {
      case RequestKind::kMotion: {
        const std::int32_t amount = r.amount < 0 ? 0 : (r.amount > 65535 ? 65535 : r.amount);
        const Result<std::uint16_t> q = link_.queue_motion(r.primitive, r.phase, static_cast<std::uint16_t>(amount));
        if (q.ok()) {
          ++counters_.motions_queued;
          motion_pending_ack_ = true;
          motion_in_flight_ = CompletedStep{now, r.primitive, r.phase, amount};
        } else {
          // The strategy believes the motion left: it did not. Stop and latch; the stop and fault it
          // asks for are drained by this same loop, under the same link_reported_ as the rest of
          // the event.
          ++counters_.motions_refused;
          strategy_->on_fault(Fault::kLinkFault, now);
        }
        break;
      }
      case RequestKind::kVelocity:
      case RequestKind::kStiffness:
        // No frame of this protocol carries them yet: refused like a motion the link refuses.
        ++counters_.requests_refused;
        strategy_->on_fault(Fault::kLinkFault, now);
        break;
      case RequestKind::kStop:
        motion_pending_ack_ = false;
        if (!link_reported_) {
          ++counters_.stops_queued;
          const proto::FaultOnTheWire& wire = proto::on_the_wire(r.fault);
          if (!ok(link_.queue_stop(wire.stop, wire.code))) ++counters_.frames_refused;
        }
        queue_status_now();  // the final counts of the run it ended, right behind the stop
        break;
      case RequestKind::kFault:
        if (!link_reported_) {
          ++counters_.faults_queued;
          if (!ok(link_.queue_fault(proto::on_the_wire(r.fault).code, static_cast<std::uint32_t>(r.fault)))) {
            ++counters_.frames_refused;
          }
        }
        break;
      case RequestKind::kSave:
        if (r.learned) ++counters_.learned_since_save;
        dirty_ = true;
        break;
      case RequestKind::kFinished: {
        ++counters_.stops_queued;
        const proto::StopReason reason = r.phase == MotionPhase::kExploration ? proto::StopReason::kAcquisitionComplete
                                                                               : proto::StopReason::kInsertionComplete;
        if (!ok(link_.queue_stop(reason, proto::FaultCode::kNone))) ++counters_.frames_refused;
        queue_status_now();  // the final counts of the run, right behind the stop
        break;
      }
    }
  }
}

// The monitor's flags are FT_MONITOR's, bit for bit (the report's flags go on the bus as they are).
static_assert(som::kFlagUnknownSample == proto::kMonitorFlagUnknownSample, "FT_MONITOR flag bit 0");
static_assert(som::kFlagUnknownState == proto::kMonitorFlagUnknownState, "FT_MONITOR flag bit 1");
static_assert(som::kFlagTimingAlarm == proto::kMonitorFlagTimingAlarm, "FT_MONITOR flag bit 2");
static_assert(som::kFlagInContact == proto::kMonitorFlagInContact, "FT_MONITOR flag bit 3");
static_assert(som::kFlagStopAsked == proto::kMonitorFlagStopAsked, "FT_MONITOR flag bit 4");

void Application::drain_monitor_reports() {
  MonitorReport r;
  while (contact_monitor_.take_report(r)) {
    ++counters_.monitor_reports;
    proto::FtMonitor f{};
    f.monitor = 0;
    f.flags = r.flags;
    f.unit_x = static_cast<std::uint8_t>(r.unit & 0xFFu);
    f.unit_y = static_cast<std::uint8_t>(r.unit >> 8);
    f.label = r.state == som::kUnlabelled ? proto::kMonitorNoLabel : static_cast<std::uint8_t>(r.state);
    const std::uint32_t d = (r.distance + 2) / 4;  // LSB (1/16384 full scale) -> 1/4096, rounded
    f.distance = static_cast<std::uint16_t>(d > 0xFFFFu ? 0xFFFFu : d);
    f.sequence = monitor_sequence_++;
    if (ok(link_.queue_monitor(f))) {
      ++counters_.monitor_frames;
    } else {
      ++counters_.frames_refused;
    }
  }
  for (std::size_t i = 0; i < monitor_count_; ++i) {
    while (monitors_[i]->take_report(r)) ++counters_.monitor_reports;  // no frame for these yet
  }
}

void Application::perceive(Percept& p) {
  Fault stop = Fault::kNone;
  for (std::size_t i = 0; i <= monitor_count_; ++i) {
    Monitor& m = i == 0 ? static_cast<Monitor&>(contact_monitor_) : *monitors_[i - 1];
    const MonitorVerdict v = m.on_percept(p);
    if (v.veto_learning) {
      p.learning_vetoed = true;
      ++counters_.monitor_vetoes;
    }
    if (v.stop != Fault::kNone && stop == Fault::kNone) stop = v.stop;
  }
  drain_monitor_reports();
  if (stop != Fault::kNone) {
    ++counters_.monitor_stops;
    strategy_->on_fault(stop, p.time_us);  // the stop before the sample: nothing moves on it
  }
  strategy_->on_percept(p);
}

void Application::control() {
  const std::uint64_t now = clock_.now_us();
  const std::uint32_t outputs = acquisition_.counters().outputs;
  if (outputs != last_outputs_) {
    last_outputs_ = outputs;
    const ft::FtOutput& o = acquisition_.latest();
    // Before the first tare nothing is valid and nothing is wrong: wait. Force and torque over
    // their limits reach the controller as values (error recovery); any other fault as a fault.
    if (o.tared || o.fault != ft::FtFault::kNone) {
      Percept p;
      p.time_us = o.wrench.timestamp_us;
      p.pattern = o.normalised;
      p.merit_milli = to_milli_unsigned(o.merit);
      p.force_mN[0] = to_milli(o.wrench.fx);
      p.force_mN[1] = to_milli(o.wrench.fy);
      p.force_mN[2] = to_milli(o.wrench.fz);
      p.moment_mNm[0] = to_milli(o.wrench.mx);
      p.moment_mNm[1] = to_milli(o.wrench.my);
      p.moment_mNm[2] = to_milli(o.wrench.mz);
      p.sensor_ok = o.valid || (o.tared && is_limit(o.fault));
      ++counters_.percepts;
      perceive(p);
    } else {
      strategy_->on_tick(now);
    }
  } else {
    strategy_->on_tick(now);
  }
  drain_requests(now);
  const StrategyStatus s = strategy_->status();
  pipeline_.set_robot_state(s.motion_in_flight, s.in_contact);
}

void Application::telemetry_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  const ft::FtOutput& o = app->acquisition_.latest();
  if (!o.tared) return;
  if (!ok(app->link_.queue_wrench(o.wrench, app->wrench_sample_++))) ++app->counters_.frames_refused;
}

proto::FtStatus Application::status_frame() const { return status_frame(strategy_->status()); }

proto::FtProgress Application::progress_frame() const { return progress_frame(strategy_->status()); }

proto::FtStatus Application::status_frame(const StrategyStatus& s) const {
  proto::FtStatus f{};
  f.mode = board_mode(s.activity);
  f.zone = s.zone;
  f.progress_half_percent = s.progress_half_percent;
  f.pkb_count = s.knowledge_entries;
  f.ekb_count = s.learned_categories;
  std::uint16_t bits = 0;
  if (s.learning_refused) bits |= proto::kFaultBitArtmapFull;
  bits |= proto::on_the_wire(s.fault).status_bit;
  if (!boot_.loaded_image && boot_.load == Status::kCorrupt) bits |= proto::kFaultBitKnowledgeBaseCorrupt;
  if (configuration_ == proto::ConfigurationState::kDevelopmentDefaults) bits |= proto::kFaultBitConfigurationDefault;
  if (images_.last_refused()) bits |= proto::kFaultBitImageRefused;
  if (contact_monitor_.unknown_state()) bits |= proto::kFaultBitMonitorUnknownState;
  if (store_.max_sector_erases() >= flash_wear_warning_erases_) bits |= proto::kFaultBitFlashWear;
  f.fault_bits = bits;
  return f;
}

proto::FtProgress Application::progress_frame(const StrategyStatus& s) {
  proto::FtProgress f{};
  f.motions = s.motions;
  f.alignment_motions = s.alignment_motions;
  f.patterns_learned = s.patterns_learned;
  f.z_minus_motions = s.z_minus_motions;
  return f;
}

void Application::queue_status_now() {
  const StrategyStatus s = strategy_->status();  // once: the strategy builds it on each call
  link_.set_mode(board_mode(s.activity));
  if (!ok(link_.queue_status(status_frame(s), progress_frame(s)))) ++counters_.frames_refused;
}

void Application::status_entry(void* self) { static_cast<Application*>(self)->queue_status_now(); }

void Application::heartbeat_entry(void* self) { ++static_cast<Application*>(self)->heartbeats_; }

// ---- images over CAN ----------------------------------------------------------------------------

void Application::transfer_entry(void* self) { static_cast<Application*>(self)->serve_transfer(); }

void Application::serve_transfer() {
  const std::uint64_t now = clock_.now_us();
  proto::RobotTransfer m;
  while (link_.next_transfer(m)) {
    // A commit saves to flash (at most one sector erase, up to 2 s): only while nothing moves.
    if (m.command == proto::RobotTransferCommand::kEndWrite && watchdog_ != nullptr) watchdog_->kick();
    transfer_.on_robot(m, now);
    flush_service();
  }
  transfer_.poll(now);
  flush_service();
}

void Application::flush_service() {
  while (identity_rows_pending_ > 0 && link_.service_slots() > 0) {
    const auto row = static_cast<std::uint8_t>(proto::kIdentityRows - identity_rows_pending_);
    if (!ok(link_.queue_service(identity_frame(row)))) ++counters_.frames_refused;
    --identity_rows_pending_;
  }
  proto::FtTransfer a;
  while (link_.service_slots() > 0 && transfer_.take_answer(a)) {
    if (!ok(link_.queue_service(a))) ++counters_.frames_refused;
  }
}

bool Application::robot_moving() const { return motion_pending_ack_ || moving(strategy_->status().activity); }

transfer::Verdict Application::check_image(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                           std::size_t n) const {
  using transfer::TransferRefusal;
  if (kind == persist::kKindContactStateMap) return check_map(bytes, n);
  if (kind == persist::kKindConfiguration) {
    config::BoardConfig c;
    const config::ImageResult r = config::parse(bytes, n, c);
    if (r.ok()) return transfer::accept();
    if (r.check == config::ImageCheck::kBadField) {
      // The field's index and the rule it breaks (config::FieldProblem): the host names both.
      return transfer::refuse(TransferRefusal::kConfigurationMismatch, config::refusal_detail(r.field));
    }
    return transfer::refuse(TransferRefusal::kLayoutVersion, config::kImageFormat);
  }
  // The knowledge in either form: a payload the strategy would not read is refused as a layout it
  // does not read (detail: the layout it reads for that kind).
  if (ok(knowledge_->check_record(kind, layout, bytes, n))) return transfer::accept();
  return transfer::refuse(TransferRefusal::kLayoutVersion,
                          kind == knowledge_->kind() ? knowledge_->layout() : nnc::kPersistLayoutKbOnly);
}

void Application::image_stored(std::uint8_t kind) {
  ++counters_.images_applied;
  if (kind == persist::kKindContactStateMap) {
    // Checked by check_image() a moment ago: it loads, and the monitor runs from now on.
    boot_.map_loaded = contact_monitor_.load_map_image(images_.staged(), images_.staged_length()) ==
                       som::ImageRefusal::kNone;
    announce();
    return;
  }
  if (kind == persist::kKindConfiguration) {
    configuration_pending_ = true;  // the pipeline, the link and the limits are set up at boot
    return;
  }
  // The knowledge: as at boot, the newest of the strategy's own and the provisioning record (the
  // one just stored). Unsaved learning is replaced, not saved over it.
  boot_.load = load();
  boot_.loaded_image = ok(boot_.load);
  knowledge_->boot(boot_.loaded_image);
  dirty_ = false;
}

// A map that does not fit the board: the image's own refusal as the transfer's reason, or (a map
// trained for another board) configuration mismatch with som::refusal_detail's word.
transfer::Verdict Application::check_map(const std::uint8_t* bytes, std::size_t n) const {
  using transfer::TransferRefusal;
  const float* full_scale = pipeline_.config().normalisation.full_scale;
  const som::MapCheck c = contact_monitor_.check_map_image(bytes, n, full_scale);
  switch (c.fit) {
    case som::MapFit::kFits: return transfer::accept();
    case som::MapFit::kImage:
      switch (c.image) {
        case som::ImageRefusal::kCrc: return transfer::refuse(TransferRefusal::kCrc, 0);
        case som::ImageRefusal::kTooShort:
        case som::ImageRefusal::kSize:
        case som::ImageRefusal::kCapacity:
          return transfer::refuse(TransferRefusal::kSize, static_cast<std::uint32_t>(BoardImages::kMaxMapImageSize));
        default: return transfer::refuse(TransferRefusal::kLayoutVersion, som::kImageVersion);
      }
    case som::MapFit::kInputs:
    case som::MapFit::kScaling:
    case som::MapFit::kFullScaleMismatch: {
      const std::uint32_t fs = static_cast<std::uint32_t>(full_scale[c.axis] * 1000.0f + 0.5f);
      return transfer::refuse(TransferRefusal::kConfigurationMismatch,
                              som::refusal_detail(som::MapMismatch{c.fit, c.axis, fs}));
    }
  }
  return transfer::refuse(TransferRefusal::kLayoutVersion, som::kImageVersion);
}

proto::FtIdentity Application::identity_frame(std::uint8_t row) const {
  proto::FtIdentity f{};
  f.row = row;
  switch (row) {
    case 0:
      f.firmware_major = build_info::kVersionMajor;
      f.firmware_minor = build_info::kVersionMinor;
      f.firmware_patch = build_info::kVersionPatch;
      f.protocol_version = proto::kProtocolVersion;
      f.node_id = link_.node_id();
      f.strategy = strategy_id_;
      f.monitors = monitors_running();
      break;
    case 1:
      for (std::size_t i = 0; i < proto::kCommitBytes; ++i) f.commit[i] = build_info::kCommit[i];
      break;
    case 2:
      f.configuration_flags = static_cast<std::uint8_t>(
          (configuration_ == proto::ConfigurationState::kConfigured ? proto::kConfigurationFlagConfigured : 0) |
          (configuration_pending_ ? proto::kConfigurationFlagPending : 0));
      f.configuration_layout = config::kImageFormat;
      f.configuration_crc = configuration_crc_;
      break;
    default:
      f.image_count = static_cast<std::uint8_t>(store_.kind_count());
      f.max_sector_erases = store_.max_sector_erases();
      break;
  }
  return f;
}

void Application::persist_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  // Never while the robot moves under our control (a flash erase stalls the CPU), and throttled.
  const std::uint64_t now = app->clock_.now_us();
  if (!app->persist_ || !app->throttle_.due(now, app->dirty_, moving(app->strategy_->status().activity))) return;
  app->throttle_.saved(now);
  app->dirty_ = false;
  if (app->watchdog_ != nullptr) app->watchdog_->kick();
  if (ok(app->save())) {
    ++app->counters_.saves;
    app->counters_.learned_since_save = 0;
  } else {
    ++app->counters_.save_failures;
  }
}

void Application::report_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  if (app->report_to_console_) app->write_report();
}

void Application::write_line(const char* text, std::size_t len) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text);
  std::size_t sent = 0;
  // Bounded: a console that accepts nothing for 64 attempts loses the rest of the line.
  for (int attempts = 0; sent < len && attempts < 64; ++attempts) {
    sent += console_.write(bytes + sent, len - sent);
  }
}

void Application::write_report() {
  char buffer[200];
  TextWriter w(buffer, sizeof buffer);
  w.str("uptime_ms=").u64(clock_.now_us() / 1000).str(" passes=").u64(scheduler_.counters().passes)
      .str(" idle=").u64(scheduler_.counters().idle_passes).ch('\n');
  write_line(w.c_str(), w.length());
  for (std::size_t i = 0; i < scheduler_.task_count(); ++i) {
    const TaskConfig& c = scheduler_.config(i);
    const TaskStatus& s = scheduler_.status(i);
    w.clear();
    w.str("task ").str(c.name).str(" runs=").u64(s.runs).str(" overruns=").u64(s.overruns)
        .str(" skipped=").u64(s.skipped).str(" worst_us=").u64(s.worst_run_us)
        .str(" budget_us=").u64(c.budget_us).str(" period_us=").u64(c.period_us).ch('\n');
    write_line(w.c_str(), w.length());
  }
  for (std::size_t line = 0;; ++line) {
    w.clear();
    if (!strategy_->write_report_line(line, w)) break;
    write_line(w.c_str(), w.length());
  }
  for (std::size_t i = 0; i <= monitor_count_; ++i) {
    const Monitor& m = i == 0 ? static_cast<const Monitor&>(contact_monitor_) : *monitors_[i - 1];
    for (std::size_t line = 0;; ++line) {
      w.clear();
      if (!m.write_report_line(line, w)) break;
      write_line(w.c_str(), w.length());
    }
  }
  w.clear();
  w.str("store saves=").u64(counters_.saves).str(" save_failures=").u64(counters_.save_failures)
      .str(" loaded=").u64(boot_.loaded_image ? 1 : 0).str(" erases=").u64(store_.max_sector_erases())
      .str(" records=").u64(store_.kind_count()).ch('\n');
  write_line(w.c_str(), w.length());
  const transfer::TransferCounters& t = transfer_.counters();
  std::uint32_t refused = 0;
  for (const std::uint32_t n : t.refused) refused += n;
  w.clear();
  w.str("transfer writes=").u64(t.writes_committed).str(" reads=").u64(t.reads_completed).str(" lists=").u64(t.lists)
      .str(" refused=").u64(refused).str(" timeouts=").u64(t.timeouts).str(" resends=").u64(t.read_resends)
      .str(" applied=").u64(counters_.images_applied).ch('\n');
  write_line(w.c_str(), w.length());
  const proto::LinkCounters& l = link_.counters();
  w.clear();
  w.str("link tx=").u64(l.tx_sent).str(" rx=").u64(l.rx_accepted).str(" rx_rejected=").u64(l.rx_rejected())
      .str(" heartbeat_losses=").u64(l.heartbeat_losses).str(" motion_timeouts=").u64(l.motion_timeouts)
      .str(" motions=").u64(counters_.motions_queued).str(" motions_refused=").u64(counters_.motions_refused)
      .ch('\n');
  write_line(w.c_str(), w.length());
  const ft::FtCounters& f = pipeline_.counters();
  w.clear();
  w.str("ft samples=").u64(f.samples).str(" valid=").u64(f.valid).str(" faulted=").u64(f.faulted_samples)
      .str(" tares=").u64(f.tares).ch('\n');
  write_line(w.c_str(), w.length());
}

// ---- persistence --------------------------------------------------------------------------------

Status Application::save() {
  return store_.save(knowledge_->kind(), knowledge_->layout(),
                     [&](persist::RecordWriter& w) { return knowledge_->write_record(w); });
}

Status Application::load() {
  const Status m = store_.mount();
  if (m == Status::kEmpty) {
    // No record: blank flash, the first firmware's image, or records that no longer check.
    const Status legacy = load_legacy();
    const persist::RecordStoreCounters& c = store_.counters();
    if (!ok(legacy) && c.corrupt_records + c.torn_records > 0) return Status::kCorrupt;
    return legacy;
  }
  if (!ok(m)) return m;
  // The newer of the strategy's own record and a provisioning record (a KB flashed or sent later).
  std::uint8_t kind = knowledge_->kind();
  const std::uint8_t provisioning = knowledge_->provisioning_kind();
  if (provisioning != 0 && store_.has(provisioning)) {
    const Result<persist::RecordInfo> own = store_.info(kind);
    const Result<persist::RecordInfo> flashed = store_.info(provisioning);
    // Serial-number order: the store's sequence numbers wrap.
    if (!own.ok() || static_cast<std::int32_t>(flashed.value().sequence - own.value().sequence) > 0) kind = provisioning;
  }
  if (!store_.has(kind)) return Status::kEmpty;
  return store_.load(kind, [&](persist::RecordReader& r, const persist::RecordInfo& info) {
    return knowledge_->read_record(r, info);
  });
}

Status Application::load_legacy() {
  persist::FlashImageStore legacy(storage_);
  const Status m = legacy.mount();
  if (!ok(m)) return m;
  const Status s = legacy.load(
      [&](persist::ImageReader& r, const persist::ImageInfo& info) { return knowledge_->read_legacy_image(r, info); });
  if (ok(s)) {
    boot_.legacy_image = true;
    dirty_ = true;  // becomes a record at the first idle persist period
  }
  return s;
}

}  // namespace ftskill
