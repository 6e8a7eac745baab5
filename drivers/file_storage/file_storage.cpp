#include "file_storage/file_storage.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <vector>

namespace ftskill {

namespace {
bool pread_all(int fd, std::uint8_t* out, std::size_t len, std::size_t offset) {
  while (len > 0) {
    const ssize_t n = ::pread(fd, out, len, static_cast<off_t>(offset));
    if (n <= 0) return false;
    out += n;
    len -= static_cast<std::size_t>(n);
    offset += static_cast<std::size_t>(n);
  }
  return true;
}
bool pwrite_all(int fd, const std::uint8_t* data, std::size_t len, std::size_t offset) {
  while (len > 0) {
    const ssize_t n = ::pwrite(fd, data, len, static_cast<off_t>(offset));
    if (n <= 0) return false;
    data += n;
    len -= static_cast<std::size_t>(n);
    offset += static_cast<std::size_t>(n);
  }
  return true;
}
}  // namespace

FileStorage::FileStorage(std::size_t blocks, std::size_t block_size, std::size_t program_unit, bool durable)
    : blocks_(blocks), block_size_(block_size), program_unit_(program_unit == 0 ? 1 : program_unit), durable_(durable) {}

FileStorage::~FileStorage() { close(); }

void FileStorage::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status FileStorage::open(const std::string& path) {
  close();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::kIoError;
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return Status::kIoError;
  }
  if (st.st_size == 0) {
    const std::vector<std::uint8_t> erased(block_size_, kErasedByte);
    for (std::size_t b = 0; b < blocks_; ++b) {
      if (!pwrite_all(fd, erased.data(), erased.size(), b * block_size_)) {
        ::close(fd);
        return Status::kIoError;
      }
    }
  } else if (static_cast<std::size_t>(st.st_size) != size()) {
    ::close(fd);
    return Status::kInvalidArgument;
  }
  fd_ = fd;
  return sync();
}

Status FileStorage::sync() const {
  if (durable_ && ::fdatasync(fd_) != 0) return Status::kIoError;
  return Status::kOk;
}

Status FileStorage::read(std::size_t offset, std::uint8_t* out, std::size_t len) const {
  if (fd_ < 0) return Status::kIoError;
  if (offset > size() || len > size() - offset) return Status::kOutOfRange;
  return pread_all(fd_, out, len, offset) ? Status::kOk : Status::kIoError;
}

Status FileStorage::erase(std::size_t block) {
  if (fd_ < 0) return Status::kIoError;
  if (block >= blocks_) return Status::kOutOfRange;
  const std::vector<std::uint8_t> erased(block_size_, kErasedByte);
  if (!pwrite_all(fd_, erased.data(), erased.size(), block * block_size_)) return Status::kIoError;
  return sync();
}

Status FileStorage::program(std::size_t offset, const std::uint8_t* data, std::size_t len) {
  if (fd_ < 0) return Status::kIoError;
  if (offset % program_unit_ != 0 || len % program_unit_ != 0) return Status::kInvalidArgument;
  if (offset > size() || len > size() - offset) return Status::kOutOfRange;
  std::vector<std::uint8_t> cells(len);
  if (!pread_all(fd_, cells.data(), len, offset)) return Status::kIoError;
  for (std::size_t i = 0; i < len; ++i) cells[i] &= data[i];  // flash: bits only clear
  if (!pwrite_all(fd_, cells.data(), len, offset)) return Status::kIoError;
  return sync();
}

}  // namespace ftskill
