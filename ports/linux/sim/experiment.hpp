// ports/linux/sim/experiment.hpp — one simulated work cell with the firmware core in the loop:
// the host composition root of `ftskill sim`.
//
//   SimulatedClock ─┬─ Application (firmware/app: the same core as the board image)
//                   │     ├─ FtFrontEnd  = SimFtFrontEnd (raw gauge counts from the cell)
//                   │     ├─ CanBus      = in-process bus endpoint 0 (drivers/can_sim)
//                   │     └─ Storage     = RamFlash (blank flash at every run, or flashed
//                   │                      with a provisioning KB image: ExperimentSettings::kb_image)
//                   ├─ SimRobotController on endpoint 1 (robot side of docs/can-protocol.md)
//                   │     └─ Cell (MuJoCo): the robot, the peg and the hole
//                   └─ capture listener on endpoint 2 (canio::CaptureWriter, optional)
//
// Board targets (ExperimentSettings::board_target): "builtin" is the Application above; "host" and
// "qemu[:IMAGE]" put a lockstep board (drivers/lockstep; sim/lockstep_host.hpp) in its place: each
// tick the robot's frames received on endpoint 0 and the sensor's due sample go to the board over
// the link, the board runs at the tick's time, and the frames it answers are sent on endpoint 0.
// The robot and the cell are the same; what the harness needs to know of the board (mode, KB
// size, insertion counts) it then reads from the board's FT_STATUS / FT_PROGRESS frames.
// Recording (record_path): every sample and frame the board takes in, with the tick it took them,
// and every frame it sends, as a session file (sim/session.hpp) for `ftskill replay-session`.
//
// Lockstep: the clock moves by one physics timestep (0.5 ms) per tick; each tick the robot handles
// its frames and runs the physics up to now, then the board runs every task that is due. The board
// sees the world only through CAN frames and raw gauge samples. Same settings and seed -> the same
// frames at the same times (byte-identical capture).
//
// Board configuration the simulation sets (ApplicationConfig): the sensor's calibration is the
// application's development calibration (the front end inverts it); the tool load is the peg
// (mass, centre of mass, gravity direction from ROBOT_TOOL_ORIENTATION); the tool frame's origin is
// the peg tip (fuzzy rules need moments about the TCP, firmware/fuzzy/fuzzy.hpp); the insertion step
// is 0.3 mm so that the seed's 140 Z- motions are three-quarter depth from the start height.
#pragma once

#include <chrono>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/application.hpp"
#include "app/cell_config.hpp"
#include "platform/ram_flash.hpp"
#include "can_sim/can_sim.hpp"
#include "host/host_clock.hpp"
#include "canio/capture.hpp"
#include "sim/lockstep_host.hpp"
#include "sim/session.hpp"
#include "sim/cell.hpp"
#include "sim/robot_controller.hpp"
#include "sim/sim_ft_front_end.hpp"

namespace ftskill::sim {

struct ExperimentSettings {
  SceneParams scene;
  double noise_n = 0.02;          // sensor noise, sigma on each force axis (N)
  double noise_nm = 0.002;        // on each moment axis (N·m)
  std::uint64_t seed = 1;
  bool learning = true;
  // Normalisation full scale given to the board (seed 000 §4.2.2: "normalizing to the maximum
  // experienced contact force"); 0 keeps the firmware's default (40 N, 2 N·m).
  double full_scale_n = 0.0;
  double full_scale_nm = 0.0;
  double full_scale_mz_nm = 0.0;  // Mz's own full scale; 0: full_scale_nm
  // A knowledge-base image (firmware/kb format) pushed onto the board over CAN while it boots
  // (docs/can-protocol.md, "Images over CAN": kind 1, the provisioning form, as `ftskill board
  // push` sends it), from a tool on an endpoint of its own: the board takes it and pre-trains on
  // it instead of the GVN-PKB. Empty: the GVN-PKB.
  std::vector<std::uint8_t> kb_image;
  // A contact-state map (firmware/som board image, `ftskill som export --board`) pushed onto the
  // board over CAN after the KB (kind 4), then the monitor switched on with ROBOT_COMMAND
  // monitors: report only, or stop on an unknown state. Empty: no map, the monitor stays off.
  std::vector<std::uint8_t> map_image;
  bool monitor_stop = false;
  double insertion_timeout_s = 120.0;  // simulated time an insertion may take
  double acquisition_timeout_s = 600.0;
  RobotControllerConfig robot{};
  std::string board_target = "builtin";  // builtin | host | qemu | qemu:IMAGE (see above)
  std::string record_path;               // write the board's session here ("" = none)
};

// What the harness knows of the board's controller: from the Application itself (builtin) or from
// the board's frames (lockstep targets: FT_STATUS mode and PKB count, FT_PROGRESS counts).
struct BoardState {
  skill::Mode mode = skill::Mode::kIdle;
  int pkb_entries = 0;
  int patterns_learned = 0;
  int alignment_motions = 0;
  int motions = 0;
  bool chamfered = true;
};

struct MotionSample {
  MotionPrimitive primitive = MotionPrimitive::kNone;
  double x_mm = 0, y_mm = 0, rz_deg = 0, depth_mm = 0;
  double force_n = 0, torque_nm = 0;  // total (seed 000 Eqs. 3, 4), settled, on the peg
  Wrench wrench;                      // the settled contact wrench, sensor frame (Cell conventions)
};

// The board refused an image the harness pushed (`--kb FILE`, `--monitor som:MAP`): what it was
// and the board's refusal in words. A bad input, not a failure of the run.
struct ImageRefused : std::runtime_error {
  ImageRefused(std::uint8_t image_kind, const std::string& what) : std::runtime_error(what), kind(image_kind) {}
  std::uint8_t kind;  // the record kind (persist/record_store.hpp)
};

struct InsertionOutcome {
  Offset offset;
  bool success = false;      // the board reported completion AND the peg is at three-quarter depth
  bool completed = false;    // FT_STOP reason "insertion complete" received
  bool inserted = false;     // ground truth from the physics
  std::string stop;          // the stop reason the robot received ("none" if none)
  int new_patterns = 0;
  int alignment_motions = 0;
  int total_motions = 0;
  double peak_force_n = 0, peak_torque_nm = 0;
  double sim_time_s = 0;
  double final_xy_error_mm = 0;  // |x| + |y| at the end (seed 000 Fig. 13)
  double final_rz_deg = 0;       // residual angle at the end (seed 000 Fig. 12)
  std::vector<MotionSample> trace;
  // What the contact-state monitor reported during the insertion (its FT_MONITOR frames, read off
  // the bus as a robot would): the reports, the unknown samples and states among them, and the
  // winner trace (the units the reports named, consecutive repeats once: seed 003 §3.3).
  struct Monitor {
    int reports = 0;
    int in_contact = 0;
    int unknown = 0;          // reports of an unknown sample
    int unknown_states = 0;   // reports that began an unknown state
    std::vector<std::array<int, 3>> trace;  // unit x, unit y, label (-1 unlabelled)
  } monitor;
};

struct AcquisitionOutcome {
  bool ok = false;
  std::string message;
  int pkb_entries = 0;
  int motions = 0;
  double sim_time_s = 0;
  bool chamfered = true;
  std::vector<MotionSample> trace;
};

struct TimeShare {
  double physics_s = 0;   // wall time in the robot controller and the physics
  double firmware_s = 0;  // wall time in the firmware core (Application::step)
};

// The board's console in the simulation: discarded (the report goes to JSON instead).
class NullConsole final : public SerialPort {
 public:
  std::size_t write(const std::uint8_t*, std::size_t len) override { return len; }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }
};

class Experiment {
 public:
  // Throws std::invalid_argument for bad scene parameters, board target, or a KB image the board's
  // parser refuses (the message names the reason), std::runtime_error when the board does not boot
  // (F/T configuration refused, not booted from the flashed KB, QEMU or its image missing, a link
  // error).
  // Captures are stamped with the simulated clock plus this fixed epoch, so the same run writes the
  // same bytes.
  static constexpr std::uint64_t kCaptureEpochUs = 1700000000ull * 1000000ull;
  Experiment(const ExperimentSettings& settings, canio::CaptureWriter* capture);
  ~Experiment();

  // ACQ-PKB from scratch (seed 000 §4.2.2): the peg at the insertion centre, ROBOT_COMMAND acquire;
  // runs until the board's controller is done (or faults, or the time limit).
  AcquisitionOutcome acquire_pkb();
  // One insertion from the offset: reset the cell, ROBOT_COMMAND insert, run to FT_STOP.
  InsertionOutcome insert(const Offset& offset);
  // A collision (the force-limit stop): the peg off the hole by offset, ROBOT_COMMAND insert, and
  // once the board is inserting the arm is jogged press_mm down into the part by hand (outside the
  // board's control), as an operator's mistake would. The board must stop with "overload".
  InsertionOutcome collide(const Offset& offset, double press_mm);
  // Ends the session: the lockstep board's X, the session file's X. Throws on a write or link error.
  void finish();

  // The Application (builtin target only; nullptr otherwise).
  const Application* builtin_board() const { return app_.get(); }
  BoardState board_state() const;
  // The lockstep driver (host / qemu targets only; nullptr otherwise).
  const LockstepHost* lockstep() const { return remote_.get(); }
  const SimRobotController& robot() const { return robot_; }
  const Cell& cell() const { return cell_; }
  const TimeShare& time_share() const { return share_; }
  std::uint64_t now_us() const { return clock_.now_us(); }

 private:
  void tick();
  bool run_until(const std::function<bool()>& done, double timeout_s);
  // Settles the sensor and clears the board (up to three tries, about 3.3 s at most) when it is
  // not idle; false if it stays in another mode.
  bool bring_board_to_idle();
  InsertionOutcome run_insertion(const Offset& offset, double press_mm);
  bool remote_tick(std::uint64_t now);
  void observe(const CanFrame& f);
  // `--kb FILE`: the KB onto the board over CAN (kind 1), from the tool's endpoint, the board's
  // transfer protocol end to end; throws with the board's refusal in words.
  void push_knowledge_base(const kb::KnowledgeBase& base);
  // --monitor som:MAP: the map onto the board over CAN (kind 4), then ROBOT_COMMAND monitors.
  void push_map(const std::vector<std::uint8_t>& image, bool stop_on_unknown);
  void push_image(std::uint8_t kind, std::uint16_t layout, const std::vector<std::uint8_t>& bytes, const char* what);
  // Every frame on the bus passes here (the capture listener's): the monitor's reports.
  void listen(const CanFrame& f);
  InsertionOutcome::Monitor* monitor_ = nullptr;  // the insertion's, while one runs
  bool unknown_state_ = false;
  // The simulated bus: 0 the board (or the bridge to a lockstep board), 1 the robot controller,
  // 2 the capture listener, 3 an integrator's tool (`ftskill board`'s place on a real cell).
  static constexpr int kToolEndpoint = 3;

  ExperimentSettings settings_;
  canio::CaptureWriter* capture_;
  host::SimulatedClock clock_;
  can_sim::SimCanNetwork network_{clock_};
  Cell cell_;
  std::unique_ptr<SimFtFrontEnd> front_end_;
  std::vector<std::uint8_t> flash_bytes_ = std::vector<std::uint8_t>(4 * 16384);  // before storage_
  RamFlash storage_{flash_bytes_.data(), 4, 16384, 4};  // the geometry `ftskill run` uses
  NullConsole console_;
  std::unique_ptr<SessionRecorder> recorder_;
  std::unique_ptr<RecordingFrontEnd> recording_front_end_;
  std::unique_ptr<RecordingCanBus> recording_bus_;
  std::unique_ptr<Application> app_;
  std::unique_ptr<BoardStream> remote_stream_;
  std::unique_ptr<LockstepHost> remote_;
  BoardState remote_state_;
  bool progress_since_stop_ = false;  // an FT_PROGRESS came after the last FT_STOP (lockstep)
  double press_m_ = 0;                // collide(): the jog still to apply
  SimRobotController robot_;
  std::vector<MotionSample>* trace_ = nullptr;
  TimeShare share_;
};

// The cell record of these settings (firmware/app/cell_config: also what the QEMU lockstep image
// receives) and the board configuration built from it.
CellParameters simulation_cell_parameters(const ExperimentSettings& s);
ApplicationConfig simulation_board_config(const ExperimentSettings& s);

}  // namespace ftskill::sim
