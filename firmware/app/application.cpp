#include "app/application.hpp"

#include "core/text_writer.hpp"
#include "kb/given_pkb.hpp"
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

proto::MotionPhase phase_of(skill::MotionPurpose p) {
  switch (p) {
    case skill::MotionPurpose::kInsertion: return proto::MotionPhase::kInsertion;
    case skill::MotionPurpose::kAlignment: return proto::MotionPhase::kAlignment;
    case skill::MotionPurpose::kAcquisitionOffset:
    case skill::MotionPurpose::kAcquisitionDescent:
    case skill::MotionPurpose::kAcquisitionRetreat:
    case skill::MotionPurpose::kAcquisitionReturn: return proto::MotionPhase::kExploration;
  }
  return proto::MotionPhase::kRecovery;
}

proto::BoardMode board_mode(skill::Mode m) {
  switch (m) {
    case skill::Mode::kIdle:
    case skill::Mode::kDone: return proto::BoardMode::kIdle;
    case skill::Mode::kInsertion: return proto::BoardMode::kInserting;
    case skill::Mode::kAcquisition: return proto::BoardMode::kAcquiringKnowledgeBase;
    case skill::Mode::kErrorRecovery: return proto::BoardMode::kStopped;
    case skill::Mode::kFault: return proto::BoardMode::kFault;
  }
  return proto::BoardMode::kFault;
}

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

Application::Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, CanBus& can,
                         FtFrontEnd& front_end, Storage& storage, const ApplicationConfig& config)
    : clock_(clock),
      console_(console),
      watchdog_(watchdog),
      store_(storage),
      config_(config),
      link_(can, config.link),
      acquisition_(front_end, clock, pipeline_, config.acquisition),
      network_(config.artmap),
      controller_(config.controller, network_seam_, rules_seam_, kb_seam_),
      tasks_{bind(kTaskSpecs[0], &Application::safety_entry, this),
             bind(kTaskSpecs[1], &Application::ft_entry, this),
             bind(kTaskSpecs[2], &Application::control_entry, this),
             bind(kTaskSpecs[3], &Application::telemetry_entry, this),
             bind(kTaskSpecs[4], &Application::status_entry, this),
             bind(kTaskSpecs[5], &Application::heartbeat_entry, this),
             bind(kTaskSpecs[6], &Application::persist_entry, this),
             bind(kTaskSpecs[7], &Application::report_entry, this)},
      scheduler_(clock, tasks_, watchdog) {
  boot_.ft_config = pipeline_.configure(config.ft);
  (void)classifier_.configure(config.fuzzy);  // invalid thresholds keep the defaults
  boot_.load = load();
  boot_.loaded_image = ok(boot_.load);
  if (boot_.loaded_image && boot_.provisioned) {
    network_.clear();
    pretrain_from_kb();
  }
  if (!boot_.loaded_image && config.pretrain_given_pkb && ok(kb::load_given_pkb(kb_))) {
    network_.clear();
    pretrain_from_kb();
    boot_.given_pkb = true;
  }
}

// ---- controller seams ---------------------------------------------------------------------------

// ARTb holds one class per primitive (class index = MotionPrimitive code). The seed's ARTb input is
// the 6-component motion vector with rho_b = 0.9, but on that vector a diagonal and its axis motion
// match at 11/12 = 0.917 >= 0.9 and would share one ARTb category (X+Y+ read as X+); one class per
// primitive is what "as selective as possible to cluster all different patterns" asks for.
MotionPrimitive Application::ArtmapNetwork::predict(const NormalisedWrench& p) {
  const artmap::Prediction r = network_.predict(p.v);
  if (!r.found() || !r.familiar || !is_valid_primitive(static_cast<std::uint8_t>(r.category_b))) {
    return MotionPrimitive::kNone;
  }
  return static_cast<MotionPrimitive>(r.category_b);
}

Status Application::ArtmapNetwork::learn(const NormalisedWrench& p, MotionPrimitive m) {
  if (!is_valid_primitive(static_cast<std::uint8_t>(m))) return Status::kInvalidArgument;
  return network_.learn_class(p.v, static_cast<std::uint16_t>(m));
}

MotionPrimitive Application::FuzzyRuleBook::classify(const NormalisedWrench& p, bool chamfered) {
  return classifier_.classify(p, chamfered ? fuzzy::RuleSet::kChamfered : fuzzy::RuleSet::kChamferless)
      .motion;
}

bool Application::FuzzyRuleBook::chamfered(const NormalisedWrench& p) {
  const fuzzy::ChamferDecision d = fuzzy::decide_chamfer(p, chamfer_);
  return !d.conclusive || d.rules == fuzzy::RuleSet::kChamfered;
}

Status Application::KnowledgeBaseSeam::store(const NormalisedWrench& p, MotionPrimitive m,
                                             skill::KnowledgeOrigin origin) {
  const Status s = kb_.add(p, m);
  if (ok(s) && origin == skill::KnowledgeOrigin::kEnhanced) kb_.set_origin(kb::Kind::kEnhanced, kb_.source());
  return s;
}

bool Application::KnowledgeBaseSeam::pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& m) {
  if (i >= kb_.size()) return false;
  const kb::Entry& e = kb_.entry(i);
  p = e.pattern;
  m = e.motion;
  return true;
}

void Application::pretrain_from_kb() {
  skill::PretrainReport r;
  const auto epochs = static_cast<std::uint8_t>(config_.artmap.epochs > 255 ? 255 : config_.artmap.epochs);
  (void)skill::pretrain(network_seam_, kb_seam_, epochs, r);
  boot_.pretrained_pairs = r.learned;
}

// ---- tasks --------------------------------------------------------------------------------------

void Application::safety_entry(void* self) { static_cast<Application*>(self)->safety(); }
void Application::ft_entry(void* self) { static_cast<Application*>(self)->acquisition_.step(); }
void Application::control_entry(void* self) { static_cast<Application*>(self)->control(); }

void Application::safety() {
  const std::uint64_t now = clock_.now_us();
  if (!ok(boot_.ft_config) && !sensor_fault_latched_) {
    sensor_fault_latched_ = true;
    controller_.on_fault(Fault::kSensorFault, now);
    drain_actions(now);
  }
  link_.poll(now);
  proto::LinkEvent e;
  while (link_.next_event(e)) handle(e);
  // A fault the acquisition latched between two control runs is never missed.
  const ft::FtFault f = acquisition_.latched_fault();
  if (f != ft::FtFault::kNone) {
    acquisition_.clear_latched_fault();
    ++counters_.sensor_faults;
    controller_.on_fault(fault_of(f),
                         now);
    drain_actions(now);
  }
}

void Application::handle(const proto::LinkEvent& e) {
  const std::uint64_t now = e.time_us;
  switch (e.kind) {
    case proto::LinkEventKind::kCommand:
      command(e.command, now);
      break;
    case proto::LinkEventKind::kMotionAcked:
      // The link has matched the acknowledgement to its motion in flight (one sequence number a
      // motion, the one on the wire); it is the controller's when the controller has one out.
      if (motion_pending_ack_) {
        motion_pending_ack_ = false;
        controller_.on_motion_ack(true, now);
      }
      break;
    case proto::LinkEventKind::kMotionFailed:
    case proto::LinkEventKind::kMotionTimedOut:
    case proto::LinkEventKind::kHeartbeatLost:
    case proto::LinkEventKind::kBusOff: {
      // The link already sent FT_STOP and FT_FAULT (or cannot, bus-off): the controller only latches.
      motion_pending_ack_ = false;
      link_reported_ = true;
      controller_.on_fault(fault_of(e.kind), now);
      break;
    }
    case proto::LinkEventKind::kToolOrientation:
      (void)pipeline_.set_gravity_direction(static_cast<float>(e.orientation.gx) / proto::kGravityQ14,
                                            static_cast<float>(e.orientation.gy) / proto::kGravityQ14,
                                            static_cast<float>(e.orientation.gz) / proto::kGravityQ14);
      break;
    case proto::LinkEventKind::kHeartbeatRestored:
    case proto::LinkEventKind::kBusOffRecovered:
      break;
  }
  drain_actions(now);
  link_reported_ = false;
}

void Application::command(const proto::RobotCommand& c, std::uint64_t now) {
  ++counters_.commands;
  Status s = Status::kOk;
  switch (c.command) {
    case proto::RobotCommandCode::kAcquireKnowledgeBase:
      if (controller_.status().mode != skill::Mode::kIdle && controller_.status().mode != skill::Mode::kDone) {
        s = Status::kRefused;
        break;
      }
      kb_.clear();
      kb_.set_origin(kb::Kind::kAcquired, kb::Source::kChamferedRules);
      s = controller_.start_acquisition(now, config_.exploration);
      break;
    case proto::RobotCommandCode::kInsert: {
      skill::InsertionRequest r;
      r.rules = c.option == 1 ? skill::RuleChoice::kChamfered
                              : (c.option == 2 ? skill::RuleChoice::kChamferless : skill::RuleChoice::kDetect);
      if (c.argument != 0) {
        const auto step = static_cast<std::uint32_t>(config_.controller.insertion_step_um);
        const std::uint32_t steps = (c.argument + step - 1) / step;
        r.end_z_minus_motions = static_cast<std::uint16_t>(steps > 65535u ? 65535u : steps);
      }
      s = controller_.start_insertion(now, r);
      break;
    }
    case proto::RobotCommandCode::kMonitor:
      s = Status::kNotSupported;  // the contact-state monitor (seed 003) is not part of this core yet
      break;
    case proto::RobotCommandCode::kStop:
      controller_.stop(now);
      break;
    case proto::RobotCommandCode::kTare:
      s = pipeline_.request_tare();
      break;
    case proto::RobotCommandCode::kClearKnowledgeBase:
      if (controller_.status().mode != skill::Mode::kIdle && controller_.status().mode != skill::Mode::kDone) {
        s = Status::kRefused;
        break;
      }
      kb_.clear();
      network_.clear();
      dirty_ = true;
      break;
    case proto::RobotCommandCode::kRepositionDone:
      if (controller_.status().mode == skill::Mode::kErrorRecovery) {
        s = controller_.reposition_done(now);
      } else if (controller_.status().mode == skill::Mode::kFault) {
        s = controller_.clear_fault(now);
        sensor_fault_latched_ = false;
        if (ok(s) && !ok(boot_.ft_config)) {
          sensor_fault_latched_ = true;  // a pipeline that never configured stays a fault
          controller_.on_fault(Fault::kSensorFault, now);
        }
      }
      break;
  }
  if (!ok(s)) ++counters_.commands_refused;
}

void Application::drain_actions(std::uint64_t now) {
  skill::Action a;
  while (controller_.take_action(a)) {
    switch (a.kind) {
      case skill::ActionKind::kMotion: {
        const std::int32_t amount = a.amount < 0 ? 0 : (a.amount > 65535 ? 65535 : a.amount);
        const Result<std::uint16_t> r =
            link_.queue_motion(a.primitive, phase_of(a.purpose), static_cast<std::uint16_t>(amount));
        if (r.ok()) {
          ++counters_.motions_queued;
          motion_pending_ack_ = true;
        } else {
          // The controller believes the motion left: it did not. Stop and latch (the outbox is
          // empty again by now, so this cannot overflow it). The stop and fault it queues are
          // drained by this same loop, under the same link_reported_ as the rest of the event.
          ++counters_.motions_refused;
          controller_.on_fault(Fault::kLinkFault, now);
        }
        break;
      }
      case skill::ActionKind::kStop:
        motion_pending_ack_ = false;
        if (!link_reported_) {
          ++counters_.stops_queued;
          const proto::FaultOnTheWire& wire = proto::on_the_wire(a.fault);
          if (!ok(link_.queue_stop(wire.stop, wire.code))) ++counters_.frames_refused;
        }
        queue_status_now();  // the final counts of the run it ended, right behind the stop
        break;
      case skill::ActionKind::kFault:
        if (!link_reported_) {
          ++counters_.faults_queued;
          if (!ok(link_.queue_fault(proto::on_the_wire(a.fault).code, static_cast<std::uint32_t>(a.fault)))) {
            ++counters_.frames_refused;
          }
        }
        break;
      case skill::ActionKind::kLearned:
        ++counters_.learned_since_save;
        dirty_ = true;
        break;
      case skill::ActionKind::kFinished:
        if (a.mode == skill::Mode::kAcquisition) {
          after_acquisition();
        } else {
          ++counters_.stops_queued;
          if (!ok(link_.queue_stop(proto::StopReason::kInsertionComplete, proto::FaultCode::kNone))) {
            ++counters_.frames_refused;
          }
          queue_status_now();  // the final counts of the insertion, right behind the stop
        }
        dirty_ = true;
        break;
    }
  }
}

void Application::after_acquisition() {
  // The acquired base replaces what the network knew (seed 000 §4.2.2 -> §3: the NNC starts
  // from the ACQ-PKB), pre-trained for the configured epochs.
  kb_.set_origin(kb::Kind::kAcquired,
                 controller_.status().chamfered ? kb::Source::kChamferedRules : kb::Source::kChamferlessRules);
  network_.clear();
  pretrain_from_kb();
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
      skill::Percept p;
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
      controller_.on_percept(p);
    } else {
      controller_.on_tick(now);
    }
  } else {
    controller_.on_tick(now);
  }
  drain_actions(now);
  pipeline_.set_robot_state(controller_.status().motion_in_flight, controller_.status().in_contact);
}

void Application::telemetry_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  const ft::FtOutput& o = app->acquisition_.latest();
  if (!o.tared) return;
  if (!ok(app->link_.queue_wrench(o.wrench, app->wrench_sample_++))) ++app->counters_.frames_refused;
}

proto::FtStatus Application::status_frame() const {
  const skill::ControllerStatus& s = controller_.status();
  proto::FtStatus f{};
  f.mode = board_mode(s.mode);
  f.zone = static_cast<proto::Zone>(static_cast<std::uint8_t>(s.last_zone));
  std::uint32_t progress = 0;
  if (s.mode == skill::Mode::kAcquisition) {
    progress = static_cast<std::uint32_t>(s.acquisition_index) * 200u / kMotionPrimitiveCount;
  } else if (s.end_z_minus_motions != 0) {
    progress = static_cast<std::uint32_t>(s.z_minus_progress) * 200u / s.end_z_minus_motions;
  }
  f.progress_half_percent = static_cast<std::uint8_t>(progress > 200 ? 200 : progress);
  f.pkb_count = static_cast<std::uint8_t>(kb_.size() > 255 ? 255 : kb_.size());
  f.ekb_count = network_.categories_a();
  std::uint16_t bits = 0;
  if (s.learn_refused > 0 || network_.diagnostics().refused > 0) bits |= proto::kFaultBitArtmapFull;
  bits |= proto::on_the_wire(s.fault).status_bit;
  if (!boot_.loaded_image && ok(boot_.load) == false && boot_.load == Status::kCorrupt) {
    bits |= proto::kFaultBitKnowledgeBaseCorrupt;
  }
  f.fault_bits = bits;
  return f;
}

proto::FtProgress Application::progress_frame() const {
  const skill::ControllerStatus& s = controller_.status();
  proto::FtProgress f{};
  f.motions = s.motions;
  f.alignment_motions = s.alignment_motions;
  f.patterns_learned = s.patterns_learned;
  f.z_minus_motions = s.z_minus_motions;
  return f;
}

void Application::queue_status_now() {
  link_.set_mode(board_mode(controller_.status().mode));
  if (!ok(link_.queue_status(status_frame(), progress_frame()))) ++counters_.frames_refused;
}

void Application::status_entry(void* self) { static_cast<Application*>(self)->queue_status_now(); }

void Application::heartbeat_entry(void* self) { ++static_cast<Application*>(self)->heartbeats_; }

void Application::persist_entry(void* self) {
  auto* app = static_cast<Application*>(self);
  const skill::Mode m = app->controller_.status().mode;
  // Never while the robot moves under our control: a flash erase stalls the CPU.
  if (!app->dirty_ || !app->config_.persist || m == skill::Mode::kInsertion || m == skill::Mode::kAcquisition) return;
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
  if (app->config_.report_to_console) app->write_report();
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
  const skill::ControllerStatus& s = controller_.status();
  w.clear();
  w.str("skill mode=").str(skill::to_string(s.mode)).str(" zone=").token(proto::to_string(s.last_zone))
      .str(" fault=").str(to_string(s.fault)).str(" z_minus=").u64(s.z_minus_motions)
      .str(" alignment=").u64(s.alignment_motions).str(" motions=").u64(s.motions)
      .str(" learned=").u64(s.patterns_learned).str(" learned_total=").u64(s.patterns_learned_total)
      .str(" refused=").u64(s.learn_refused).str(" insertions=").u64(s.insertions_completed)
      .str(" acquired=").u64(s.acquired_pairs).str(" chamfered=").u64(s.chamfered ? 1 : 0).ch('\n');
  write_line(w.c_str(), w.length());
  const artmap::Diagnostics d = network_.diagnostics();
  w.clear();
  w.str("kb entries=").u64(kb_.size()).str(" kind=").str(kb::to_string(kb_.kind())).str(" artmap categories_a=")
      .u64(d.used_a).str(" categories_b=").u64(d.used_b).str(" refused=").u64(d.refused)
      .str(" saves=").u64(counters_.saves).str(" save_failures=").u64(counters_.save_failures)
      .str(" loaded=").u64(boot_.loaded_image ? 1 : 0).str(" given=").u64(boot_.given_pkb ? 1 : 0).ch('\n');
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
  const Result<std::size_t> n = kb_.serialise(kb_image_, sizeof kb_image_);
  if (!n.ok()) return n.status();
  return store_.save(kPersistLayout, [&](persist::ImageWriter& w) {
    std::uint8_t length[4];
    put_le32(length, static_cast<std::uint32_t>(n.value()));
    Status s = w.write(length, sizeof length);
    if (ok(s)) s = w.write(kb_image_, n.value());
    if (ok(s)) s = network_.export_weights(w);
    return s;
  });
}

Status Application::load() {
  const Status m = store_.mount();
  if (!ok(m)) return m;
  return store_.load([&](persist::ImageReader& r, const persist::ImageInfo& info) {
    if (info.layout != kPersistLayout && info.layout != kPersistLayoutKbOnly) return Status::kCorrupt;
    std::uint8_t length[4];
    Status s = r.read(length, sizeof length);
    if (!ok(s)) return s;
    const std::uint32_t n = get_le32(length);
    if (n > sizeof kb_image_) return Status::kCorrupt;
    s = r.read(kb_image_, n);
    if (!ok(s)) return s;
    if (kb_.parse(kb_image_, n) != kb::ImageError::kOk) return Status::kCorrupt;
    if (info.layout == kPersistLayoutKbOnly) {  // no weights: the constructor pre-trains on the KB
      if (info.length != sizeof length + n) {
        kb_.clear();
        return Status::kCorrupt;
      }
      boot_.provisioned = true;
      return Status::kOk;
    }
    s = network_.import_weights(r);
    if (!ok(s)) {
      kb_.clear();
      network_.clear();
    }
    return s;
  });
}

Status write_kb_provisioning_image(Storage& storage, const kb::KnowledgeBase& base) {
  std::uint8_t image[kb::kMaxImageSize];
  const Result<std::size_t> n = base.serialise(image, sizeof image);
  if (!n.ok()) return n.status();
  persist::FlashImageStore store(storage);
  const Status m = store.mount();
  if (!ok(m) && m != Status::kEmpty) return m;
  return store.save(kPersistLayoutKbOnly, [&](persist::ImageWriter& w) {
    std::uint8_t length[4];
    put_le32(length, static_cast<std::uint32_t>(n.value()));
    const Status s = w.write(length, sizeof length);
    return ok(s) ? w.write(image, n.value()) : s;
  });
}

}  // namespace ftskill
