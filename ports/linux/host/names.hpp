// ports/linux/host/names.hpp — a code's name (the DBC's, proto::to_string; or a board cause's,
// ftskill::to_string) where a name must be one word: as a JSON key each space becomes '_'
// ("heartbeat lost" -> "heartbeat_lost", so scripts can use it as an identifier), as a token in a
// console line or a JSON value each space becomes '-' ("error recovery" -> "error-recovery", as the
// board's console report writes it: TextWriter::token). Host only.
#pragma once

#include <string>

namespace ftskill::host {

inline std::string spelled_with(const char* name, char space) {
  std::string s(name);
  for (char& c : s) {
    if (c == ' ') c = space;
  }
  return s;
}
inline std::string json_key(const char* name) { return spelled_with(name, '_'); }
inline std::string token(const char* name) { return spelled_with(name, '-'); }

}  // namespace ftskill::host
