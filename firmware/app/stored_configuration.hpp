// firmware/app/stored_configuration.hpp — the board's configuration from its flash: the composition
// root reads the configuration record (firmware/config, kind persist::kKindConfiguration of the
// record store) before it builds the Application, and boots with the development defaults only
// when there is none (and says so: FT_HEARTBEAT's configuration byte, FT_STATUS bit 13).
//
//   static ApplicationConfig config;
//   const ConfigurationBoot c = load_stored_configuration(storage, config);   // before Application
//   static Application app(..., storage, config);
//
// A record that does not check (CRC, version, a field out of range) is refused and never used,
// not even in part: the board boots with what `config` held, and ConfigurationBoot says why.
// Cost: one record-store mount (reads the active slot once, O(slot)), one parse (O(fields) + a
// 6 x 6 rank check); config::kImageSize bytes of stack. No allocation.
#pragma once

#include "app/application.hpp"
#include "config/board_config.hpp"
#include "platform/status.hpp"
#include "platform/storage.hpp"

namespace ftskill {

struct ConfigurationBoot {
  bool stored = false;             // a record was found and applied
  config::BoardConfig record;      // the applied record, or the defaults: what the root itself
                                   // configures from it (the CAN bit rate)
  Status store = Status::kEmpty;   // the store's answer (kEmpty: no record; kCorrupt: it no longer checks)
  config::ImageResult image{};     // why a record that was found was refused
};

// Applies the stored record onto `out` (ft, nnc.controller, nnc.knowledge_acquisition, link;
// configuration = kConfigured and configuration_crc = the record's own CRC-32, its last four bytes); without a usable record
// `out` is left as it was.
ConfigurationBoot load_stored_configuration(Storage& storage, ApplicationConfig& out);

// Applies a record onto `out` (what load_stored_configuration does once it has one). c must be
// valid (config::validate).
void apply_configuration(const config::BoardConfig& c, ApplicationConfig& out);

// Writes c as the configuration record of storage's record store (a production tool, the tests;
// the image transfer writes the same record). kInvalidArgument when c does not validate; the
// store's error otherwise. Not while an Application uses the same storage.
[[nodiscard]] Status write_configuration_record(Storage& storage, const config::BoardConfig& c);

}  // namespace ftskill
