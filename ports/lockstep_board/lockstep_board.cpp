// ports/lockstep_board/lockstep_board.cpp — see lockstep_board.hpp.
#include "lockstep_board/lockstep_board.hpp"

#include <new>
#include <type_traits>

#include "app/cell_config.hpp"

namespace ftskill::lockstep {

// The Application lives in app_storage_ and is never destroyed (the board runs until reset; the
// host's board ends with the process or its owner): nothing of it needs a destructor.
static_assert(std::is_trivially_destructible<Application>::value, "the lockstep board never destroys its Application");

// The release grid (lockstep_board.hpp): every task is released on it.
constexpr bool tasks_on_release_grid() {
  for (const TaskSpec& t : Application::kTaskSpecs) {
    if (t.period_us % kReleaseGridUs != 0) return false;
  }
  return true;
}
static_assert(tasks_on_release_grid(), "a task period is not a multiple of lockstep::kReleaseGridUs");

LockstepBoard::LockstepBoard(SerialPort& link, SerialPort& console)
    : flash_(flash_bytes_, kFlashBlocks, kFlashBlockSize, kFlashProgramUnit),
      link_(link, &flash_),
      can_(link_.can_port(), link_.clock()),
      console_(console) {}

void LockstepBoard::start() { (void)can_.open(kCanBitrate); }

void LockstepBoard::build(const CellParameters& cell) {
  config_ = cell_application_config(cell);
  app_ = new (app_storage_) Application(link_.clock(), console_, nullptr, can_, link_.front_end(), flash_, config_);
}

LockstepLink::Event LockstepBoard::serve() {
  const LockstepLink::Event e = link_.poll();
  switch (e) {
    case LockstepLink::Event::kCell: {
      CellParameters cell;
      if (app_ != nullptr || !ok(decode_cell_parameters(link_.cell_text(), link_.cell_length(), cell))) {
        link_.refuse(LockstepError::kCellTooLate);
      } else {
        build(cell);
      }
      break;
    }
    case LockstepLink::Event::kTick:
      if (app_ == nullptr) build(CellParameters{});
      for (int i = 0; i < kMaxPassesPerTick && app_->step(); ++i) {
      }
      can_.service();  // the CAN port writes whole lines, so this empties the SLCAN ring
      (void)link_.answer_tick();
      break;
    case LockstepLink::Event::kEnd:
      if (app_ != nullptr) app_->write_report();
      break;
    case LockstepLink::Event::kNone:
      break;
  }
  return e;
}

void LockstepBoard::safe_state(std::uint32_t fault_kind) {
  if (app_ == nullptr) return;
  app_->emergency_stop(fault_kind);
}

}  // namespace ftskill::lockstep
