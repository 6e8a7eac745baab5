// ports/linux/host/json_key.hpp — a code's name as a JSON key: the DBC's name (proto::to_string,
// the one spelling of each code) with '_' for each space ("heartbeat lost" -> "heartbeat_lost"),
// so that scripts can use it as an identifier. Host only.
#pragma once

#include <string>

namespace ftskill::host {

inline std::string json_key(const char* name) {
  std::string key(name);
  for (char& c : key) {
    if (c == ' ') c = '_';
  }
  return key;
}

}  // namespace ftskill::host
