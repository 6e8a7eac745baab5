// firmware/app/application.hpp — the firmware core as both ports run it: F/T acquisition, the CAN
// link, the neural network controller with its Fuzzy ARTMAP, fuzzy rules and knowledge base, and
// their persistence, as tasks of one cooperative scheduler.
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
//                            transmit in priority order), robot commands and acks to the controller,
//                            latched F/T faults to the controller.
//   ft         1 ms  prio 1  FtAcquisition::step(): newest raw sample through the F/T pipeline.
//   control    1 ms  prio 2  the newest F/T output to the controller (safety screen first, then
//                            Fig. 3 / acquisition), its actions to the link (FT_MOTION, FT_STOP,
//                            FT_FAULT).
//   telemetry 10 ms  prio 3  FT_WRENCH_FORCE / FT_WRENCH_TORQUE.
//   status   100 ms  prio 3  FT_STATUS (mode, zone, progress, KB and ARTMAP counts, fault bits)
//                            and FT_PROGRESS (motions, alignment motions, patterns learned, Z-
//                            motions of the insertion); the pair also follows every FT_STOP.
//   heartbeat 100 ms prio 4  the board's alive count (FT_HEARTBEAT itself is sent by the link).
//   persist  100 ms  prio 5  saves KB + ARTMAP weights after learning, only while nothing moves.
//                            A save blocks for the erase of one slot (STM32F4: 1-2 s for a 128 KiB
//                            sector); the watchdog is kicked just before it, so the port must start
//                            the watchdog with a timeout longer than one erase.
//   report     1 s   prio 6  task and module counters to the console (when enabled).
//
// Boot (in the constructor, bounded): configure the F/T pipeline (a refused configuration is a
// sensor fault at the first safety run), mount the two-slot image store (firmware/persist) and
// load the newest valid image (KB + weights, layout kPersistLayout; or a provisioning image, the KB
// alone, layout kPersistLayoutKbOnly: pre-train the ARTMAP on it); if there is none (blank,
// corrupt, another layout, or a Storage without room), load the GVN-PKB and pre-train the ARTMAP
// on it (seed 000: 2 epochs). Saves go to the other slot and become current only when verified,
// so a reset during a save loads the previous image.
//
// Robot commands (ROBOT_COMMAND): acquire -> clear the KB, run the ACQ-PKB acquisition, then
// re-train the ARTMAP on the acquired base (2 epochs) and save; insert (option 0 detect / 1
// chamfered / 2 chamferless, argument depth in um -> end condition) -> insertion; stop -> stop;
// tare -> request a tare; clear KB -> empty KB and ARTMAP (idle only); reposition done -> leave
// error recovery (resume the insertion) or clear a latched fault (back to idle).
//
// Cost: step() is one scheduler pass plus at most one task; the control task is bounded by one
// ARTMAP prediction and one learning step (docs/performance.md). No allocation. Memory: the
// object holds the ARTMAP (kArtaCapacity categories), the KB, the pipeline, the link queues and a
// persistence staging buffer; the board image's map states the total.
#pragma once

#include <cstddef>
#include <cstdint>

#include "artmap/artmap.hpp"
#include "ft/acquisition.hpp"
#include "ft/pipeline.hpp"
#include "fuzzy/fuzzy.hpp"
#include "kb/kb.hpp"
#include "persist/persist.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/serial_port.hpp"
#include "platform/storage.hpp"
#include "platform/watchdog.hpp"
#include "proto/board_link.hpp"
#include "sched/scheduler.hpp"
#include "skill/controller.hpp"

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

constexpr int kArtaCapacity = 256;  // the memory budgets hold with 256 ARTa categories (docs/performance.md, "Memory budgets of the board image")
constexpr int kArtbCapacity = 16;   // 12 primitives fit with room
// Layout id of the persisted payload: u32 KB image length, the KB image (firmware/kb format), then
// the ARTMAP weights (FuzzyArtmap::export_weights). A new payload layout gets a new id.
constexpr std::uint16_t kPersistLayout = 0x0601;
// Layout id of a provisioning image: u32 KB image length and the KB image, no weights. This is how a
// board gets a knowledge base it did not acquire (the ACQ-PKB of another part, a hand-made base): a
// production or host tool writes it into the erased partition, as one flashes any image, with
// write_kb_provisioning_image(). At boot the board loads the KB from it and pre-trains the ARTMAP on
// it (the configured epochs, as after an acquisition; BootReport::provisioned); its first save
// replaces it with a kPersistLayout image in the other slot.
constexpr std::uint16_t kPersistLayoutKbOnly = 0x0602;
using ControllerNetwork = artmap::FuzzyArtmap<6, kArtaCapacity, kArtbCapacity, 6>;

// A development calibration: channel i is axis i, 1 count = 1 mN (forces) or 0.1 mN·m (moments),
// zero offsets. The board image boots with it too (its composition root passes a default
// ApplicationConfig): nothing loads a sensor's own matrix yet, so a real transducer reads wrong
// until something does. The host sources (replay, simulation) produce counts on this scale.
// Stuck-signal check off (a simulated sensor may be noise-free).
ft::FtConfig development_ft_config();

struct ApplicationConfig {
  bool report_to_console = true;
  proto::BoardLinkConfig link{};
  ft::FtConfig ft = development_ft_config();
  ft::AcquisitionConfig acquisition{};
  skill::ControllerSettings controller{};
  skill::AcquisitionSettings exploration{};
  artmap::Config artmap{};
  fuzzy::Thresholds fuzzy = fuzzy::kDefaultThresholds;
  fuzzy::ChamferDecisionConfig chamfer = fuzzy::kDefaultChamferDecision;
  bool pretrain_given_pkb = true;  // no persisted image at boot: GVN-PKB + pre-training
  bool persist = true;             // save after learning and acquisition
};

// What the constructor found.
struct BootReport {
  Status ft_config = Status::kOk;
  bool loaded_image = false;       // KB + weights came from storage
  Status load = Status::kEmpty;    // why not (kEmpty: storage blank; kCorrupt: no valid slot)
  bool given_pkb = false;          // GVN-PKB loaded and pre-trained
  std::uint32_t pretrained_pairs = 0;
  bool provisioned = false;        // the image was a kPersistLayoutKbOnly KB: pre-trained on it
};

// Writes `base` as a provisioning image (kPersistLayoutKbOnly) into `storage`, as the newest image
// of the two-slot store (firmware/persist): what flashing a KB does. For a production or host tool
// before the board boots; not while an Application uses the same storage. kOk, or the store's error
// (kFull when the partition is too small; nothing becomes current then). Cost: one slot erase and
// O(image) programming; kb::kMaxImageSize bytes of stack for the serialised KB.
[[nodiscard]] Status write_kb_provisioning_image(Storage& storage, const kb::KnowledgeBase& base);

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
};

class Application {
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
      {"persist", 100000, 100000, 5}, {"report", 1000000, 2000, 6},
  };
  static constexpr std::size_t kTaskCount = sizeof(kTaskSpecs) / sizeof(kTaskSpecs[0]);

  Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, CanBus& can, FtFrontEnd& front_end,
              Storage& storage, const ApplicationConfig& config);

  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // One scheduler pass. Returns true when a task ran, false when the caller may idle until
  // next_release_us().
  bool step() { return scheduler_.run_once(); }
  std::uint64_t next_release_us() const { return scheduler_.next_release_us(); }

  // Console report, one line per task and per module:
  //   uptime_ms=N passes=N idle=N
  //   task NAME runs=N overruns=N skipped=N worst_us=N budget_us=N period_us=N
  //   skill mode=M zone=Z fault=F z_minus=N alignment=N motions=N learned=N learned_total=N ...
  //   kb entries=N kind=K artmap categories_a=N categories_b=N refused=N
  //   link tx=N rx=N rx_rejected=N heartbeat_losses=N motion_timeouts=N
  //   ft samples=N valid=N faulted=N
  void write_report();

  const SchedulerCore& scheduler() const { return scheduler_; }
  std::uint32_t heartbeats() const { return heartbeats_; }
  const BootReport& boot() const { return boot_; }
  const ApplicationCounters& counters() const { return counters_; }
  const skill::NeuralNetworkController& controller() const { return controller_; }
  const proto::BoardLink& link() const { return link_; }
  // The safe-state path of the ports (contract violation, CPU fault): FT_STOP and FT_FAULT with
  // kContractViolation go to the bus at once, then motion stays inhibited. See
  // proto::BoardLink::emergency_stop().
  void emergency_stop(std::uint32_t data) { link_.emergency_stop(proto::FaultCode::kContractViolation, data, clock_.now_us()); }
  const ft::FtAcquisition& acquisition() const { return acquisition_; }
  const kb::KnowledgeBase& knowledge_base() const { return kb_; }
  const ControllerNetwork& network() const { return network_; }
  // The FT_STATUS this board would send now (also what the status task queues).
  proto::FtStatus status_frame() const;
  // The FT_PROGRESS the status task queues with it: the controller's counts of the current (or
  // last) insertion.
  proto::FtProgress progress_frame() const;

 private:
  static void safety_entry(void* self);
  static void ft_entry(void* self);
  static void control_entry(void* self);
  static void telemetry_entry(void* self);
  static void status_entry(void* self);
  static void heartbeat_entry(void* self);
  static void persist_entry(void* self);
  static void report_entry(void* self);

  void safety();
  void control();
  void handle(const proto::LinkEvent& e);
  void command(const proto::RobotCommand& c, std::uint64_t now_us);
  void drain_actions(std::uint64_t now_us);
  // FT_STATUS + FT_PROGRESS now: every status period, and once more when a stop or the end of an
  // insertion is queued, so the robot (and a capture) gets the final counts of every run.
  void queue_status_now();
  void after_acquisition();
  void pretrain_from_kb();
  [[nodiscard]] Status save();
  [[nodiscard]] Status load();
  void write_line(const char* text, std::size_t len);

  // Seams of the controller onto the modules (skill/seams.hpp).
  class ArtmapNetwork final : public skill::Network {
   public:
    explicit ArtmapNetwork(ControllerNetwork& network) : network_(network) {}
    MotionPrimitive predict(const NormalisedWrench& p) override;
    [[nodiscard]] Status learn(const NormalisedWrench& p, MotionPrimitive m) override;

   private:
    ControllerNetwork& network_;
  };
  class FuzzyRuleBook final : public skill::RuleBook {
   public:
    FuzzyRuleBook(const fuzzy::Classifier& classifier, const fuzzy::ChamferDecisionConfig& chamfer)
        : classifier_(classifier), chamfer_(chamfer) {}
    MotionPrimitive classify(const NormalisedWrench& p, bool chamfered) override;
    bool chamfered(const NormalisedWrench& p) override;

   private:
    const fuzzy::Classifier& classifier_;
    const fuzzy::ChamferDecisionConfig& chamfer_;
  };
  class KnowledgeBaseSeam final : public skill::KnowledgeSink, public skill::KnowledgeSource {
   public:
    explicit KnowledgeBaseSeam(kb::KnowledgeBase& base) : kb_(base) {}
    [[nodiscard]] Status store(const NormalisedWrench& p, MotionPrimitive m, skill::KnowledgeOrigin origin) override;
    bool pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& m) override;

   private:
    kb::KnowledgeBase& kb_;
  };

  const Clock& clock_;
  SerialPort& console_;
  Watchdog* watchdog_;
  persist::FlashImageStore store_;
  ApplicationConfig config_;
  proto::BoardLink link_;
  ft::FtPipeline pipeline_;
  ft::FtAcquisition acquisition_;
  fuzzy::Classifier classifier_;
  kb::KnowledgeBase kb_;
  ControllerNetwork network_;
  ArtmapNetwork network_seam_{network_};
  FuzzyRuleBook rules_seam_{classifier_, config_.chamfer};
  KnowledgeBaseSeam kb_seam_{kb_};
  skill::NeuralNetworkController controller_;

  BootReport boot_;
  ApplicationCounters counters_;
  std::uint32_t heartbeats_ = 0;
  std::uint32_t last_outputs_ = 0;
  std::uint16_t wrench_sample_ = 0;
  bool motion_pending_ack_ = false;  // the controller's motion is in flight on the link
  bool link_reported_ = false;  // the link already sent FT_STOP + FT_FAULT for the current event
  bool dirty_ = false;          // learning not yet saved
  bool sensor_fault_latched_ = false;
  std::uint8_t kb_image_[kb::kMaxImageSize] = {};  // staging for the KB part of a save or load

  TaskConfig tasks_[kTaskCount];
  Scheduler<kTaskCount> scheduler_;
};

}  // namespace ftskill
