# ports/linux/ft_config: the TOML configuration of the F/T pipeline (ft_config.hpp), for `ftskill ft`,
# `ftskill run` and the host tools. A file-format reader of the host, not a device driver.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
add_library(ftskill_ft_config STATIC ft_config.cpp)
target_include_directories(ftskill_ft_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_ft_config PUBLIC fw_ft drv_ft_replay PRIVATE PkgConfig::TOMLPLUSPLUS ftskill_warnings)
