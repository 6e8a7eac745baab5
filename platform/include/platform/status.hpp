// platform/status.hpp — the one status type and the one result type of ftskill.
//
// Every operation that can fail for a reason the caller may recover from returns a Status or a
// Result<T>. Both are [[nodiscard]]: ignoring one is a compile error under -Werror. Broken
// contracts (a bug, not a condition) do not come back as a Status: they go to the port's single
// safe-state handler (firmware/core/contract.hpp).
//
// Cost: a Status is one byte; a Result<T> is a T plus one byte. No allocation, no exceptions.
#pragma once

#include <cstdint>

namespace ftskill {

enum class [[nodiscard]] Status : std::uint8_t {
  kOk = 0,
  kInvalidArgument,  // a value outside its documented range; nothing was changed
  kOutOfRange,       // an index or address past the end of the object
  kFull,             // a bounded container is at capacity; nothing was overwritten
  kEmpty,            // nothing to read
  kBusy,             // the device or resource is in use; try again later
  kTimeout,          // the device did not answer within its bound
  kCrcError,         // a checksum did not match; the data was dropped
  kIoError,          // the device or OS reported an error
  kNotSupported,     // this port or device cannot do that
  kRefused,          // the request is valid but refused in the current state (e.g. tare while moving)
  kCorrupt,          // stored data failed validation; the previous state was kept
  kBusOff,           // CAN controller is bus-off
};

// Human-readable name of a status, for consoles and logs. Never returns null.
constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kOutOfRange: return "out of range";
    case Status::kFull: return "full";
    case Status::kEmpty: return "empty";
    case Status::kBusy: return "busy";
    case Status::kTimeout: return "timeout";
    case Status::kCrcError: return "crc error";
    case Status::kIoError: return "i/o error";
    case Status::kNotSupported: return "not supported";
    case Status::kRefused: return "refused";
    case Status::kCorrupt: return "corrupt";
    case Status::kBusOff: return "bus off";
  }
  return "unknown";
}

constexpr bool ok(Status s) { return s == Status::kOk; }

// A value or the reason there is none. T must be default-constructible and trivially copyable
// enough to live in a register or on the stack. value() is not checked: on a failed result it
// returns a default-constructed T (platform/ cannot reach the contract handler), so check ok()
// first or use value_or().
template <typename T>
class [[nodiscard]] Result {
 public:
  constexpr Result(T value) : value_(value), status_(Status::kOk) {}  // NOLINT: implicit by design
  constexpr Result(Status status) : value_(), status_(status) {}       // NOLINT: implicit by design

  constexpr bool ok() const { return status_ == Status::kOk; }
  constexpr Status status() const { return status_; }
  constexpr const T& value() const { return value_; }
  constexpr T value_or(T fallback) const { return ok() ? value_ : fallback; }

 private:
  T value_;
  Status status_;
};

}  // namespace ftskill
