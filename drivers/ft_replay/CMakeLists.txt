# drivers/ft_replay: recorded F/T traces (CSV) and the TOML configuration of the F/T pipeline,
# for `ftskill ft` and the host tools. Host only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
ftskill_driver(ft_replay HOST_ONLY SOURCES ft_replay.cpp ft_config.cpp DEPENDS fw_ft PkgConfig::TOMLPLUSPLUS)
