// ports/linux/ft_config/ft_config.hpp — the F/T pipeline's configuration (firmware/ft FtConfig)
// from a TOML file, for `ftskill ft`, `ftskill run` and the host tools. Host only (a file format
// reader, not a driver of a device).
//
// Every key is optional (FtConfig's defaults apply); an unknown key, a value of the wrong type or
// shape, or a syntax error throws ConfigError "NAME:LINE:COLUMN: what" at the offending key or
// value. Range checks are the pipeline's own (FtPipeline::configure() names the stage); the
// loader only checks what it must to fill the struct (array lengths, integer ranges, names).
//
//   sample_rate_hz = 1000.0
//   [calibration]            # either a full sheet ...
//   channels = 6
//   matrix = [[...], ...]    # 6 rows (fx fy fz mx my mz) of `channels` values, N or N·m per count
//   offsets = [...]          # `channels` counts
//   counts_per_force = 1e6   # ... or a diagonal one (Net F/T): counts per N and per N·m
//   counts_per_torque = 1e6
//   [filter]      cutoff_hz = 100.0 or [6 values], 0 = that axis unfiltered
//   [tare]        window_samples, at_startup, stillness_force_n, stillness_torque_nm,
//                 contact_force_n, contact_torque_nm, drift_action = "off" | "warn" | "retare",
//                 drift_window_samples, drift_force_n, drift_torque_nm
//   [tool_frame]  rotation = [[3], [3], [3]] (columns = tool axes in the sensor frame), origin_m = [3]
//   [tool_load]   mass_kg, com_m = [3], gravity_dir = [3], gravity_from_robot
//   [limits]      force_n = 40.0 or [3], torque_nm = 2.0 or [3], rail_low, rail_high
//   [normalisation] full_scale_force_n = 40.0 or [3], full_scale_torque_nm = 2.0 or [3], merit_scale = 100
//   [health]      count_min, count_max, max_abs_force_n, max_abs_torque_nm, stuck_window,
//                 stuck_noise, device_status_fault_mask
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "ft/pipeline.hpp"
#include "ft_replay/file_error.hpp"

namespace ftskill::host {

// "NAME:LINE:COLUMN: what", the same error type as the trace reader's (drivers/ft_replay/file_error.hpp).
using ConfigError = ft_replay::FileError;

// Parse TOML text; `name` prefixes messages. Starts from `base` (defaults unless given).
ft::FtConfig parse_ft_config(const std::string& text, const std::string& name, const ft::FtConfig& base = ft::FtConfig{});
// Read a file; an unreadable file is ConfigError at 0:0.
ft::FtConfig read_ft_config_file(const std::string& path, const ft::FtConfig& base = ft::FtConfig{});

}  // namespace ftskill::host
