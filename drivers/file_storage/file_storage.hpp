// drivers/file_storage/file_storage.hpp — platform Storage backed by a file, with the same
// semantics as NOR flash (HOST_ONLY): the host port keeps the knowledge base and the ARTMAP
// weights across runs exactly as the board keeps them in flash, so firmware/persist behaves
// the same on both.
//
//   erase(block)   writes 0xFF over the block
//   program()      new = old & data (bits only clear); offsets and lengths must be multiples
//                  of program_unit (kInvalidArgument), within the file (kOutOfRange)
//   read()         kOutOfRange past the end
// open() creates a missing file filled with 0xFF; an existing file must have exactly the
// configured size (kInvalidArgument otherwise: it is someone else's file or another geometry).
// OS errors are kIoError; each program()/erase() is flushed to the OS (fdatasync when
// durable = true, the default). Cost: one pread + pwrite of the affected bytes a call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "platform/storage.hpp"

namespace ftskill {

class FileStorage final : public Storage {
 public:
  FileStorage(std::size_t blocks, std::size_t block_size, std::size_t program_unit, bool durable = true);
  ~FileStorage();
  FileStorage(const FileStorage&) = delete;
  FileStorage& operator=(const FileStorage&) = delete;

  Status open(const std::string& path);
  void close();
  bool is_open() const { return fd_ >= 0; }

  std::size_t size() const override { return blocks_ * block_size_; }
  std::size_t block_size() const override { return block_size_; }
  std::size_t program_unit() const override { return program_unit_; }
  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override;
  Status erase(std::size_t block) override;
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override;

 private:
  Status sync() const;
  std::size_t blocks_;
  std::size_t block_size_;
  std::size_t program_unit_;
  bool durable_;
  int fd_ = -1;
};

}  // namespace ftskill
