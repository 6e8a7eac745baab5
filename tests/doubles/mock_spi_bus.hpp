// tests/doubles/mock_spi_bus.hpp — a scripted SpiBus on CppUMock.
//
// Script each transfer the driver must make, in order:
//   mock("spi").expectOneCall("transfer")
//       .withMemoryBufferParameter("tx", expected_tx, n)        // what the driver must clock out
//       .withOutputParameterReturning("rx", reply, n)           // what the device answers
//       .andReturnValue(static_cast<int>(Status::kOk));
// then run the driver and mock("spi").checkExpectations(). A transfer with a null tx is checked
// against n zero bytes. An unscripted transfer fails the test.
#pragma once

#include "platform/spi_bus.hpp"

namespace ftskill::test {

class MockSpiBus final : public SpiBus {
 public:
  Status transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) override;
};

}  // namespace ftskill::test
