// drivers/ft_replay/file_error.hpp — the one error of the host-side file readers (traces and
// configuration): "NAME:LINE:COLUMN: what", 1-based, 0:0 for a file that cannot be opened.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace ftskill::ft_replay {

class FileError : public std::runtime_error {
 public:
  FileError(const std::string& where, std::size_t line, std::size_t column, const std::string& what)
      : std::runtime_error(where + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what),
        line_(line), column_(column) {}
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

 private:
  std::size_t line_;
  std::size_t column_;
};

}  // namespace ftskill::ft_replay
