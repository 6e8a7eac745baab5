// firmware/app/application.hpp — the firmware core as both ports run it: F/T acquisition, the CAN
// link, one strategy (core/strategy.hpp: today seed 000's neural network controller, firmware/nnc)
// with the monitors beside it (core/monitor.hpp), and the strategy's persisted knowledge, as tasks
// of one cooperative scheduler.
//
// The composition: the Application owns the strategies it offers (a member each) and runs one of
// them; monitors are attached (attach()). It sees them only through their seams: it maps robot
// commands onto Strategy::on_command, hands every filtered sample to each monitor and then to the
// strategy, and turns each Request into a frame of the link (proto::BoardLink decides what goes on
// the bus) or a save. docs/architecture.md, "Adding a strategy" and "Adding a monitor".
//
// Integration. The composition root (ports/stm32f405/board_main.cpp, ports/linux/commands/run.cpp, the
// simulation) owns the concrete platform objects and builds ONE Application from them:
//
//   static ftskill::Application app(clock, console, &watchdog, can_bus, ft_front_end, storage, config);
//   for (;;) { if (!app.step()) idle_until(app.next_release_us()); }
//
// Everything the board does runs as a task of the scheduler owned here; the task table is constant
// (kTaskSpecs) and checked at compile time. Only the platform interfaces are seen, so the board,
// QEMU and the host run the same code; on the same inputs at the same times (a simulated or
// instruction-counted clock) they send the same CAN frames, byte for byte (integers decide
// everything after the F/T pipeline).
//
// Tasks (priority 0 is the most urgent; all 1 ms tasks are released on the same tick and run in
// priority order, so a frame decided in tick k leaves at the start of tick k+1):
//   safety     1 ms  prio 0  CAN link poll (receive, E2E, robot heartbeat and motion-ack supervision,
//                            transmit in priority order), robot commands, acks and robot state to
//                            the strategy, latched F/T faults to the strategy.
//   ft         1 ms  prio 1  FtAcquisition::step(): newest raw sample through the F/T pipeline.
//   control    1 ms  prio 2  the newest F/T output to every monitor, then to the strategy (safety
//                            screen first, then its behaviour), its requests to the link (FT_MOTION,
//                            FT_STOP, FT_FAULT) or the persist task.
//   telemetry 10 ms  prio 3  FT_WRENCH_FORCE / FT_WRENCH_TORQUE.
//   status   100 ms  prio 3  FT_STATUS (mode, zone, progress, knowledge counts, fault bits) and
//                            FT_PROGRESS (motions, alignment motions, patterns learned, Z- motions
//                            of the task), from StrategyStatus; the pair also follows every FT_STOP.
//   heartbeat 100 ms prio 4  the board's alive count (FT_HEARTBEAT itself is sent by the link).
//   persist  100 ms  prio 5  saves the strategy's knowledge (KB + ARTMAP weights) after it asked
//                            (RequestKind::kSave), only while nothing moves, at most once per
//                            min_save_interval_us (app/save_throttle.hpp).
//                            A save blocks for the erase of one slot (STM32F4: 1-2 s for a 128 KiB
//                            sector); the watchdog is kicked just before it, so the port must start
//                            the watchdog with a timeout longer than one erase.
//   report     1 s   prio 6  task and module counters to the console (when enabled).
//
// Boot (in the constructor, bounded): configure the F/T pipeline (a refused configuration is a
// sensor fault at the first safety run), mount the record store (firmware/persist/record_store:
// the newest record of every image kind, wear-levelled, docs/flash-store.md), load the newer of the
// strategy's knowledge record and a provisioning record into its knowledge
// (persist::KnowledgeImage::read_record) — or, on flash that holds no record, the first firmware's
// two-slot image (read_legacy_image, re-saved as a record at the first idle persist) — and let it set up
// its default when there was none (KnowledgeImage::boot: the NNC loads the GVN-PKB and pre-trains
// on it; nnc_strategy.hpp). A save commits a record only once it is written and verified, so a
// reset during a save loads the previous one.
//
// Robot commands (ROBOT_COMMAND): acquire -> CommandKind::kAcquire; insert -> kStart (option and
// argument passed on); stop -> kStop; clear KB -> kForget; reposition done -> kResume (a sensor
// fault of a pipeline that never configured latches again); tare -> the pipeline's tare; select
// strategy -> select() among the offered ones (kNotSupported for an id it does not offer);
// monitor, monitors, identify -> kNotSupported (no monitor takes commands yet, FT_IDENTITY is not
// sent yet). What each strategy command means for the NNC: nnc_strategy.hpp.
//
// Cost: step() is one scheduler pass plus at most one task; the control task is bounded by the
// monitors' on_percept and the strategy's (the NNC: one ARTMAP prediction and one learning step,
// docs/performance.md). No allocation. Memory: the object holds the strategies (the NNC: ARTMAP of
// kArtaCapacity categories, KB, staging buffer), the pipeline and the link queues; the board
// image's map states the total.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/monitor.hpp"
#include "core/strategy.hpp"
#include "ft/acquisition.hpp"
#include "ft/pipeline.hpp"
#include "nnc/nnc_strategy.hpp"
#include "persist/persist.hpp"
#include "persist/record_store.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/serial_port.hpp"
#include "platform/storage.hpp"
#include "platform/watchdog.hpp"
#include "proto/board_link.hpp"
#include "app/board_images.hpp"
#include "app/save_throttle.hpp"
#include "sched/scheduler.hpp"
#include "transfer/transfer.hpp"

#ifndef FTSKILL_FT_RATE_HZ
#define FTSKILL_FT_RATE_HZ 1000
#endif

namespace ftskill {

struct TaskSpec {
  const char* name;
  std::uint32_t period_us;
  std::uint32_t budget_us;
  std::uint8_t priority;
};

// A development calibration: channel i is axis i, 1 count = 1 mN (forces) or 0.1 mN·m (moments),
// zero offsets. The board image boots with it too (its composition root passes a default
// ApplicationConfig): nothing loads a sensor's own matrix yet, so a real transducer reads wrong
// until something does. The host sources (replay, simulation) produce counts on this scale.
// Stuck-signal check off (a simulated sensor may be noise-free).
ft::FtConfig development_ft_config();

struct ApplicationConfig {
  // Every module's defaults and the development calibration. Out of line (application.cpp), so the
  // composition roots that build one share its code instead of each inlining it.
  ApplicationConfig();

  bool report_to_console = true;
  proto::BoardLinkConfig link{};
  ft::FtConfig ft = development_ft_config();
  ft::AcquisitionConfig acquisition{};  // of F/T samples (firmware/ft); the KB's is the NNC's
  nnc::NncConfig nnc{};                 // the seed 000 strategy
  bool persist = true;                  // save the strategy's knowledge when it asks
  // At most one save per this interval (app/save_throttle.hpp): 15 min gives the board's flash
  // sectors more than 10 years at one insertion a minute, 16 h a day (docs/flash-store.md, "Wear");
  // a power cut loses at most this much learning. 0: save at the first idle period after a change.
  std::uint64_t min_save_interval_us = 15ull * 60u * 1000000u;
  // Whether this is a configuration (a stored record, app/stored_configuration.hpp, or the
  // simulation's cell record) or the development defaults; FT_HEARTBEAT says which, and FT_STATUS
  // sets kFaultBitConfigurationDefault for the defaults.
  proto::ConfigurationState configuration = proto::ConfigurationState::kDevelopmentDefaults;
  // The configuration record's own CRC-32 (its last four bytes) the board runs (FT_IDENTITY); 0
  // when it runs none (the
  // development defaults, or a composition root's own configuration such as the simulation's).
  std::uint32_t configuration_crc = 0;
  // FT_STATUS sets kFaultBitFlashWear once a sector of the image store was erased this often: 80 %
  // of the STM32F4's 10,000 guaranteed cycles (docs/board.md, "Flash that lasts").
  std::uint32_t flash_wear_warning_erases = 8000;
  // Images over CAN (firmware/transfer): the timeouts of an open transfer.
  transfer::TransferSettings transfer{};
  // The contact-state monitor (seed 003, firmware/som): its reaction, debounce, report rate and
  // contact threshold. It runs once a map is on the board (image kind 4), unless the robot turns
  // it off (ROBOT_COMMAND monitors).
  som::MonitorSettings contact_state_monitor{};
};

// What the constructor found.
struct BootReport {
  Status ft_config = Status::kOk;
  bool loaded_image = false;       // the strategy's knowledge came from storage
  Status load = Status::kEmpty;    // why not (kEmpty: storage blank; kCorrupt: no valid record)
  // The knowledge came from the first firmware's two-slot image (persist.hpp): the first save
  // (at the first idle persist period) writes it as a record of the RecordStore.
  bool legacy_image = false;
  // The contact-state map from the store: loaded, or why not (its check against this board's
  // configuration: a map trained with other full scales is not used).
  bool map_loaded = false;
  som::MapCheck map_check{};
};

struct ApplicationCounters {
  std::uint32_t percepts = 0;           // F/T outputs given to the controller
  std::uint32_t motions_queued = 0;
  std::uint32_t motions_refused = 0;    // the link refused a motion (inhibited, busy, full)
  std::uint32_t stops_queued = 0;
  std::uint32_t faults_queued = 0;
  std::uint32_t frames_refused = 0;     // stop/fault/status/wrench the link could not queue
  std::uint32_t commands = 0;
  std::uint32_t commands_refused = 0;   // refused by the controller in its current mode
  std::uint32_t saves = 0;
  std::uint32_t save_failures = 0;
  std::uint32_t learned_since_save = 0;
  std::uint32_t sensor_faults = 0;      // latched F/T faults seen by the safety task
  std::uint32_t monitor_stops = 0;      // samples a monitor asked to stop on
  std::uint32_t monitor_vetoes = 0;     // samples a monitor vetoed learning from
  std::uint32_t monitor_reports = 0;    // reports of the monitors (no frame carries them yet)
  std::uint32_t requests_refused = 0;   // velocity / stiffness requests: no frame carries them yet
  std::uint32_t poses = 0;              // robot poses handed to the strategy
  std::uint32_t identities = 0;         // ROBOT_COMMAND identify answered
  std::uint32_t images_applied = 0;     // images committed over CAN and applied (or pending a reset)
  std::uint32_t monitor_frames = 0;     // FT_MONITOR frames queued
};

class Application final : private ImageOwner, private transfer::BusyPredicate {
 public:
  // F/T acquisition rate (1 kHz default, up to 8 kHz). A build setting, because the task
  // table is constant: -DFTSKILL_FT_RATE_HZ=1000|2000|4000|8000. development_ft_config() sets the
  // low-pass sample rate to match; the board's ADS131M06 runs at the same rate
  // (ports/stm32f405/board_main.cpp).
  static constexpr std::uint32_t kFtRateHz = FTSKILL_FT_RATE_HZ;
  static constexpr std::uint32_t kFtPeriodUs = 1000000u / kFtRateHz;
  static_assert(kFtRateHz == 1000 || kFtRateHz == 2000 || kFtRateHz == 4000 || kFtRateHz == 8000,
                "FTSKILL_FT_RATE_HZ must be 1000, 2000, 4000 or 8000");

  static constexpr TaskSpec kTaskSpecs[] = {
      {"safety", 1000, 200, 0},   {"ft", kFtPeriodUs, kFtPeriodUs < 200 ? kFtPeriodUs : 200, 1},
      {"control", 1000, 400, 2},
      {"telemetry", 10000, 200, 3}, {"status", 100000, 200, 3},   {"heartbeat", 100000, 100, 4},
      {"transfer", 1000, 300, 5}, {"persist", 100000, 100000, 5}, {"report", 1000000, 2000, 6},
  };
  static constexpr std::size_t kTaskCount = sizeof(kTaskSpecs) / sizeof(kTaskSpecs[0]);
  static constexpr std::size_t kMaxMonitors = 4;

  Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, CanBus& can, FtFrontEnd& front_end,
              Storage& storage, const ApplicationConfig& config);

  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // One scheduler pass. Returns true when a task ran, false when the caller may idle until
  // next_release_us().
  bool step() { return scheduler_.run_once(); }
  std::uint64_t next_release_us() const { return scheduler_.next_release_us(); }

  // Adds m to the monitors that see every filtered sample, after the board's own (the contact-state
  // map, monitor 0) and those attached before. kFull when kMaxMonitors are attached (nothing
  // changes). m must outlive the Application. O(1).
  [[nodiscard]] Status attach(Monitor& m);
  // Runs s as the strategy from now on, instead of the current one, announced as `id` in
  // FT_HEARTBEAT; its knowledge is not persisted (only the NNC's is, today). kRefused while the
  // current strategy moves (nothing changes). s must outlive the Application. O(1). The robot
  // selects among the strategies the board offers (kOffered) with ROBOT_COMMAND select strategy.
  [[nodiscard]] Status select(Strategy& s, proto::StrategyId id);

  // Console report, one line per task and per module:
  //   uptime_ms=N passes=N idle=N
  //   task NAME runs=N overruns=N skipped=N worst_us=N budget_us=N period_us=N
  //   the strategy's lines (the NNC: "skill mode=M ...", "kb entries=N ..."), each monitor's lines
  //   store saves=N save_failures=N loaded=0|1 erases=N (the most a flash sector was erased) records=N
  //   link tx=N rx=N rx_rejected=N heartbeat_losses=N motion_timeouts=N motions=N motions_refused=N
  //   ft samples=N valid=N faulted=N tares=N
  void write_report();

  const SchedulerCore& scheduler() const { return scheduler_; }
  std::uint32_t heartbeats() const { return heartbeats_; }
  const BootReport& boot() const { return boot_; }
  const ApplicationCounters& counters() const { return counters_; }
  // The seed 000 strategy (controller, knowledge base, ARTMAP, boot report), for hosts and tests.
  const nnc::NncStrategy& nnc() const { return nnc_; }
  const Strategy& strategy() const { return *strategy_; }
  const proto::BoardLink& link() const { return link_; }
  // The safe-state path of the ports (contract violation, CPU fault): FT_STOP and FT_FAULT with
  // kContractViolation go to the bus at once, then motion stays inhibited. See
  // proto::BoardLink::emergency_stop().
  void emergency_stop(std::uint32_t data) { link_.emergency_stop(proto::FaultCode::kContractViolation, data, clock_.now_us()); }
  const ft::FtAcquisition& acquisition() const { return acquisition_; }
  // The FT_STATUS this board would send now (also what the status task queues).
  proto::FtStatus status_frame() const;
  // The FT_PROGRESS the status task queues with it: the strategy's counts of the current (or
  // last) task.
  proto::FtProgress progress_frame() const;
  // FT_IDENTITY row 0..3 as the board answers ROBOT_COMMAND identify now.
  proto::FtIdentity identity_frame(std::uint8_t row) const;
  // Images over CAN: the transfer engine's counters, what the store holds, the last pose.
  const transfer::ImageTransfer& transfer() const { return transfer_; }
  const BoardImages& images() const { return images_; }
  const persist::RecordStore& store() const { return store_; }
  const RobotPose& pose() const { return pose_; }
  // The contact-state monitor (seed 003): its map, counters and state.
  const som::ContactStateMonitor& contact_monitor() const { return contact_monitor_; }
  // FT_HEARTBEAT's and FT_IDENTITY's monitor bits: bit 0 while the contact-state map runs.
  std::uint8_t monitors_running() const { return contact_monitor_.running() ? 1 : 0; }
  // A configuration committed over CAN waits for the next reset.
  bool configuration_pending() const { return configuration_pending_; }

 private:
  static void safety_entry(void* self);
  static void ft_entry(void* self);
  static void control_entry(void* self);
  static void telemetry_entry(void* self);
  static void status_entry(void* self);
  static void heartbeat_entry(void* self);
  static void transfer_entry(void* self);
  static void persist_entry(void* self);
  static void report_entry(void* self);

  void safety();
  void control();
  void handle(const proto::LinkEvent& e);
  void command(const proto::RobotCommand& c, std::uint64_t now_us);
  // Every monitor sees p (their stops go to the strategy first), then the strategy does.
  void perceive(Percept& p);
  void drain_requests(std::uint64_t now_us);
  void drain_monitor_reports();
  void announce();  // what FT_HEARTBEAT says: strategy, monitors, configuration
  void load_contact_map();
  // FT_STATUS + FT_PROGRESS now: every status period, and once more when a stop or the end of an
  // insertion is queued, so the robot (and a capture) gets the final counts of every run.
  void queue_status_now();
  proto::FtStatus status_frame(const StrategyStatus& s) const;
  static proto::FtProgress progress_frame(const StrategyStatus& s);
  // The transfer task: the robot's transfer messages into the engine, its answers and the identity
  // rows onto the link's service class as it has room.
  void serve_transfer();
  void flush_service();
  // ImageOwner (app/board_images.hpp) and BusyPredicate (transfer/transfer.hpp).
  transfer::Verdict check_image(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                std::size_t n) const override;
  void image_stored(std::uint8_t kind) override;
  transfer::Verdict check_map(const std::uint8_t* bytes, std::size_t n) const;
  bool robot_moving() const override;
  [[nodiscard]] Status save();
  [[nodiscard]] Status load();
  [[nodiscard]] Status load_legacy();
  void write_line(const char* text, std::size_t len);

  const Clock& clock_;
  SerialPort& console_;
  Watchdog* watchdog_;
  Storage& storage_;
  persist::RecordStore store_;  // every kind of image the board keeps (persist/record_store.hpp)
  const bool report_to_console_;  // ApplicationConfig's; the rest of it lives in the parts it configures
  const bool persist_;
  const proto::ConfigurationState configuration_;
  proto::BoardLink link_;
  ft::FtPipeline pipeline_;
  ft::FtAcquisition acquisition_;
  nnc::NncStrategy nnc_;
  // The strategies this board offers, by their wire id: adding a strategy adds its member above
  // and a row here.
  struct Offered {
    proto::StrategyId id;
    Strategy* strategy;
  };
  Offered offered_[1] = {{proto::StrategyId::kNeuralNetwork, &nnc_}};
  Strategy* strategy_ = &nnc_;                    // the one that runs
  proto::StrategyId strategy_id_ = proto::StrategyId::kNeuralNetwork;
  persist::KnowledgeImage* knowledge_ = &nnc_;    // the one that is persisted
  som::ContactStateMonitor contact_monitor_;  // the board's own monitor, before the attached ones
  std::uint8_t monitor_sequence_ = 0;         // FT_MONITOR's
  Monitor* monitors_[kMaxMonitors] = {};
  std::size_t monitor_count_ = 0;

  // Images over CAN: the kinds this build takes (application.cpp), the store's records as images,
  // the engine.
  BoardImages images_;
  transfer::ImageTransfer transfer_;
  const std::uint32_t configuration_crc_;
  const std::uint32_t flash_wear_warning_erases_;
  bool configuration_pending_ = false;
  std::uint8_t identity_rows_pending_ = 0;  // rows of an identify answer not queued yet
  RobotPose pose_{};

  BootReport boot_;
  ApplicationCounters counters_;
  std::uint32_t heartbeats_ = 0;
  std::uint32_t last_outputs_ = 0;
  std::uint16_t wrench_sample_ = 0;
  bool motion_pending_ack_ = false;  // the strategy's motion is in flight on the link
  CompletedStep motion_in_flight_;   // what it was (for the monitors when it is acknowledged)
  bool link_reported_ = false;  // the link already sent FT_STOP + FT_FAULT for the current event
  bool dirty_ = false;          // the strategy's knowledge changed and is not saved yet
  SaveThrottle throttle_;
  bool sensor_fault_latched_ = false;

  TaskConfig tasks_[kTaskCount];
  Scheduler<kTaskCount> scheduler_;
};

}  // namespace ftskill
