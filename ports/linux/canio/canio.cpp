#include "canio/canio.hpp"

#include <stdexcept>

#include "canio/serial.hpp"
#include "host/exit_code.hpp"
#include "slcan/slcan.hpp"
#include "socketcan/socketcan.hpp"

namespace ftskill::canio {
namespace {

using host::CommandError;

class SocketCanOpen final : public OpenCan {
 public:
  explicit SocketCanOpen(const std::string& iface) : bus_(iface) {}
  CanBus& bus() override { return bus_; }
  std::string describe() const override { return "socketcan:" + bus_.interface(); }
  std::string capture_interface() const override { return bus_.interface(); }

 private:
  socketcan::SocketCanBus bus_;
};

class SlcanOpen final : public OpenCan {
 public:
  SlcanOpen(const std::string& device, const Clock& clock, std::uint32_t bitrate)
      : device_(device), port_(device), bus_(port_, clock), bitrate_(bitrate) {
    if (bus_.open(bitrate) != Status::kOk) throw std::invalid_argument("bit rate");
  }
  ~SlcanOpen() override {
    (void)bus_.close();
    bus_.service();
  }
  CanBus& bus() override { return bus_; }
  void service() override { bus_.service(); }
  std::string describe() const override { return "slcan:" + device_ + " @ " + std::to_string(bitrate_) + " bit/s"; }
  std::string capture_interface() const override { return "slcan0"; }

 private:
  std::string device_;
  TtySerialPort port_;
  slcan::SlcanBus bus_;
  std::uint32_t bitrate_;
};

class SimOpen final : public OpenCan {
 public:
  explicit SimOpen(const Clock& clock) : network_(clock) {}
  CanBus& bus() override { return network_.endpoint(0); }
  can_sim::SimCanNetwork* network() override { return &network_; }
  std::string describe() const override { return "sim"; }
  std::string capture_interface() const override { return "sim0"; }

 private:
  can_sim::SimCanNetwork network_;
};

const char* kForms = "use socketcan:IFACE, slcan:DEVICE or sim";

}  // namespace

CanSpec parse_can_spec(const std::string& text) {
  CanSpec s;
  s.text = text;
  if (text == "sim") {
    s.kind = CanSpec::Kind::kSim;
    return s;
  }
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string target = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind == "socketcan") {
    s.kind = CanSpec::Kind::kSocketCan;
  } else if (kind == "slcan") {
    s.kind = CanSpec::Kind::kSlcan;
  } else {
    throw CommandError(host::kExitUsage, "--can: unknown bus '" + text + "': " + kForms);
  }
  if (target.empty()) throw CommandError(host::kExitUsage, "--can " + text + ": missing the " +
                                                               (s.kind == CanSpec::Kind::kSlcan ? "device" : "interface") +
                                                               " after ':' (" + kForms + ")");
  s.target = target;
  return s;
}

std::unique_ptr<OpenCan> open_can(const CanSpec& spec, const Clock& clock, std::uint32_t bitrate) {
  switch (spec.kind) {
    case CanSpec::Kind::kSim: return std::make_unique<SimOpen>(clock);
    case CanSpec::Kind::kSocketCan:
      try {
        return std::make_unique<SocketCanOpen>(spec.target);
      } catch (const socketcan::SocketCanError& e) {
        throw CommandError(host::kExitIoError, std::string("--can ") + spec.text + ": " + e.what());
      }
    case CanSpec::Kind::kSlcan:
      if (slcan::bitrate_code(bitrate) < 0) {
        throw CommandError(host::kExitUsage, "--can " + spec.text + ": SLCAN cannot set " + std::to_string(bitrate) +
                                                 " bit/s (S0..S8: 10k 20k 50k 100k 125k 250k 500k 800k 1M)");
      }
      try {
        return std::make_unique<SlcanOpen>(spec.target, clock, bitrate);
      } catch (const std::exception& e) {
        throw CommandError(host::kExitIoError, std::string("--can ") + spec.text + ": " + e.what());
      }
  }
  throw CommandError(host::kExitUsage, "--can: unknown bus");
}

}  // namespace ftskill::canio
