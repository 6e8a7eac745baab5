// drivers/null_storage/null_storage.hpp — the Storage of a board that has no non-volatile memory
// (the QEMU smoke image: QEMU's netduinoplus2 has no flash controller). It holds nothing:
//   size() 0, block_size() 1, program_unit() 1 (a valid empty geometry);
//   read(), erase(), program() return kNotSupported for every argument and touch nothing.
// The Application then finds no stored image at boot (it starts from its built-in knowledge base)
// and every save it tries is refused.
// Thread model: any. Cost: O(1), no state.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/storage.hpp"

namespace ftskill::null_storage {

class NullStorage final : public Storage {
 public:
  std::size_t size() const override { return 0; }
  std::size_t block_size() const override { return 1; }
  std::size_t program_unit() const override { return 1; }
  Status read(std::size_t, std::uint8_t*, std::size_t) const override { return Status::kNotSupported; }
  Status erase(std::size_t) override { return Status::kNotSupported; }
  Status program(std::size_t, const std::uint8_t*, std::size_t) override { return Status::kNotSupported; }
};

}  // namespace ftskill::null_storage
