// platform/watchdog.hpp — an independent watchdog: once started it cannot be stopped, and it
// resets the board unless kick() is called within the timeout.
#pragma once

#include <cstdint>

#include "platform/status.hpp"

namespace ftskill {

class Watchdog {
 public:
  // Start with a timeout in milliseconds. kInvalidArgument when the device cannot do it.
  virtual Status start(std::uint32_t timeout_ms) = 0;
  virtual void kick() = 0;

 protected:
  ~Watchdog() = default;
};

}  // namespace ftskill
