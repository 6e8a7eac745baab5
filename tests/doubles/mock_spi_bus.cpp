#include "doubles/mock_spi_bus.hpp"

#include <vector>

#include "CppUTestExt/MockSupport.h"

namespace ftskill::test {

Status MockSpiBus::transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) {
  std::vector<std::uint8_t> zeros;
  if (tx == nullptr) {
    zeros.assign(len, 0);
    tx = zeros.data();
  }
  std::vector<std::uint8_t> sink;
  if (rx == nullptr) {
    sink.assign(len, 0);
    rx = sink.data();
  }
  MockActualCall& call = mock("spi").actualCall("transfer").withMemoryBufferParameter("tx", tx, len).withOutputParameter("rx", rx);
  return static_cast<Status>(call.returnIntValueOrDefault(static_cast<int>(Status::kOk)));
}

}  // namespace ftskill::test
