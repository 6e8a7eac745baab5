# drivers/: device drivers against the platform interfaces; one folder a driver, each declared
# with ftskill_driver() (cmake/ftskill.cmake). HOST_ONLY drivers are skipped on the board.
ftskill_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
