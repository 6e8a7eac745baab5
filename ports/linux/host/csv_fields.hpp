// ports/linux/host/csv_fields.hpp — the CSV field splitting the ftskill subcommands share.
#pragma once

#include <string>
#include <vector>

namespace ftskill::host {

// s without leading and trailing spaces, tabs and carriage returns.
std::string trim(const std::string& s);
// The comma-separated fields of one line, each trimmed; a trailing comma gives an empty last field.
std::vector<std::string> split_csv(const std::string& line);

}  // namespace ftskill::host
