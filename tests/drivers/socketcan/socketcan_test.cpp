// SocketCAN. This machine's kernel has no AF_CAN (docs/platform-facts.md, "Linux CAN on this machine"), so what runs here is
// the failure path: it must say the kernel lacks AF_CAN and name the alternatives. On a kernel
// with AF_CAN the same tests check the "no such interface" path instead, and, when a vcan0 exists,
// a frame goes out and comes back through a second socket.
#include <cerrno>
#include <string>

#include "socketcan/socketcan.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::socketcan;

namespace {
std::string open_error(const std::string& iface) {
  try {
    SocketCanBus bus(iface);
  } catch (const SocketCanError& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_GROUP(SocketCan){};

TEST(SocketCan, WithoutAfCanTheErrorSaysSoAndNamesTheAlternatives) {
  const std::string m = explain_socket_failure(EAFNOSUPPORT);
  CHECK_TRUE(contains(m, "no AF_CAN"));
  CHECK_TRUE(contains(m, "--can slcan:"));
  CHECK_TRUE(contains(m, "--can sim"));
  CHECK_TRUE(contains(m, "modprobe can_raw"));
  CHECK_TRUE(contains(m, "Address family not supported"));
}

TEST(SocketCan, OpeningFailsWithTheMessageThatFitsThisKernel) {
  const std::string m = open_error("ftskillnone0");
  CHECK_FALSE(m.empty());
  if (kernel_has_af_can()) {
    CHECK_TRUE(contains(m, "no such CAN interface"));
    CHECK_TRUE(contains(m, "ftskillnone0"));
  } else {
    CHECK_TRUE(contains(m, "no AF_CAN"));
    CHECK_TRUE(contains(m, "--can sim"));
  }
}

TEST(SocketCan, RefusesAnInterfaceNameTheKernelCannotHold) {
  CHECK_TRUE(contains(open_error(""), "must be 1.."));
  CHECK_TRUE(contains(open_error("a_name_far_too_long_for_ifnamsiz"), "must be 1.."));
}

TEST(SocketCan, LoopsAFrameThroughVcanWhenTheKernelHasOne) {
  if (!kernel_has_af_can() || !open_error("vcan0").empty()) return;  // nothing to test here
  SocketCanBus a("vcan0");
  SocketCanBus b("vcan0");
  CanFrame f;
  f.id = 0x101;
  f.dlc = 2;
  f.data[0] = 0xC3;
  CHECK_TRUE(a.send(f) == CanSendResult::kSent);
  CanRxFrame rx;
  for (int i = 0; i < 1000 && !b.receive(rx); ++i) {
  }
  CHECK_TRUE(rx.frame == f);
  CHECK(rx.timestamp_us > 0);
}
